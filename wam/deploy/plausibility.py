"""Plausibility gate: a skeleton that cannot be the trained-for person never reaches the policy.

A lost track (all keypoints identical), a collinear or mirrored skeleton, millimetres read as
metres, a person 100 m away or behind the robot, hips above the neck: the policy would still
answer each with a full-size step. ``check_skeleton`` refuses them with one line
``implausible skeleton: ...`` (a ``ValueError``) before any observation is built.

Every threshold is in ``LIMITS`` (base frame, metres; see ``wam.deploy.controller`` for the
frame). The ranges cover adult human proportions and every body the simulator can build
(``wam.sim.humanoid.HumanoidParams.validate``: upper arm 0.15-0.5 m, shoulder width 0.2-0.8 m,
torso 0.30 x height for heights 1.0-2.5 m, hips 2 cm inside the torso's sides) with a few cm of
margin. The workspace box contains the placements the policies were trained on
(``wam.sim.scene.DEFAULT_PLACEMENTS``: shoulder centre at x 0.48-0.83, |y| <= 0.32,
z 0.07-0.34 m in the base frame, bobbing included) with a margin, and lies within Baxter's reach
(about 1.04 m from each shoulder). The orientation limits allow 60 degrees of lean from the
trained posture (the floating humanoid is tilted 26 degrees): upright, the person stands with
their back to the robot (torso normal along +x, spine up); horizontal, they lie face up (normal
up, spine roughly level).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

LIMITS: dict[str, tuple[float, float]] = {
    "shoulder_width": (0.18, 0.85),   # left_shoulder - right_shoulder
    "hip_width": (0.08, 0.70),        # left_hip - right_hip
    "torso_length": (0.25, 0.80),     # shoulders' midpoint - hips' midpoint
    "upper_arm": (0.13, 0.52),        # shoulder - elbow, each side
    "neck_offset": (-0.05, 0.30),     # neck beyond the shoulders' midpoint, along the spine
    "neck_distance": (0.0, 0.30),     # |neck - shoulders' midpoint|
    "spine_shoulder_cos": (0.0, 0.5),  # |cos| of shoulder line vs spine: ~perpendicular
    "hip_shoulder_cos": (0.5, 1.0),   # cos of hip line vs shoulder line: same direction
    "x": (0.20, 1.20),                # shoulders' midpoint in the base frame (m)
    "y": (-0.70, 0.70),
    "z": (-0.50, 0.90),
    "facing_cos": (0.5, 1.0),         # torso normal vs the trained facing direction
    "upright_spine_cos": (0.5, 1.0),  # spine vs +z, upright scenario
    "horizontal_spine_sin": (-0.71, 0.71),  # spine's z-component, horizontal scenario
}
"""Allowed ``[low, high]`` of every quantity the gate checks (metres or cosines)."""

FACING = {"upright": np.array([1.0, 0.0, 0.0]), "horizontal": np.array([0.0, 0.0, 1.0])}
"""Trained direction of the torso normal ``(left - right shoulder) x (hips -> shoulders)``:
upright, the person's back is to the robot; horizontal, they lie face up."""


class ImplausibleSkeleton(ValueError):
    """A skeleton outside ``LIMITS`` (the message starts with ``implausible skeleton:``)."""


def _unit(v: np.ndarray) -> np.ndarray:
    return v / max(float(np.linalg.norm(v)), 1e-300)


def _cos(a: np.ndarray, b: np.ndarray) -> float:
    """Cosine of two unit vectors, clipped to [-1, 1] (rounding)."""
    return float(np.clip(a @ b, -1.0, 1.0))


def _within(name: str, value: float, what: str, hint: str = "") -> None:
    lo, hi = LIMITS[name]
    if not lo <= value <= hi:
        raise ImplausibleSkeleton(f"implausible skeleton: {what} {value:.4g} outside "
                                  f"[{lo:g}, {hi:g}] (LIMITS[{name!r}]){hint}")


def check_skeleton(keypoints: Mapping[str, np.ndarray], scenario: str) -> None:
    """Raise ``ImplausibleSkeleton`` naming the first check of ``LIMITS`` the skeleton fails.

    Args:
        keypoints: the seven ``wam.sim.humanoid.KEYPOINTS`` as ``(3,)`` arrays, base frame,
            metres (as returned by ``parse_skeleton``).
        scenario: ``upright`` or ``horizontal`` (the expected posture).

    Raises:
        ImplausibleSkeleton: the first failed check, with its value and allowed range.
    """
    kp = {k: np.asarray(v, dtype=float) for k, v in keypoints.items()}
    ls, rs, lh, rh = kp["left_shoulder"], kp["right_shoulder"], kp["left_hip"], kp["right_hip"]
    mid_shoulder, mid_hip = (ls + rs) / 2, (lh + rh) / 2
    across, hips, spine = ls - rs, lh - rh, mid_shoulder - mid_hip
    width = float(np.linalg.norm(across))
    hint = ""
    if width < LIMITS["shoulder_width"][0]:
        hint = " (coincident keypoints: a lost track? or not metres)"
    elif width > 50 * LIMITS["shoulder_width"][1]:
        hint = " (millimetres? the keypoints must be in metres)"
    _within("shoulder_width", width, "shoulder width (m)", hint)
    _within("hip_width", float(np.linalg.norm(hips)), "hip width (m)")
    _within("torso_length", float(np.linalg.norm(spine)),
            "torso length, shoulders' to hips' midpoint (m)")
    for side, shoulder in (("left", ls), ("right", rs)):
        _within("upper_arm", float(np.linalg.norm(kp[f"{side}_elbow"] - shoulder)),
                f"{side} upper arm, shoulder to elbow (m)")
    u, a = _unit(spine), _unit(across)
    _within("spine_shoulder_cos", abs(_cos(a, u)),
            "|cos| of the shoulder line and the spine (not a torso: collinear keypoints?)")
    _within("hip_shoulder_cos", _cos(a, _unit(hips)),
            "cos of the hip line and the shoulder line (left and right hips swapped?)")
    neck = kp["neck"] - mid_shoulder
    _within("neck_offset", float(neck @ u),
            "neck beyond the shoulders, along the spine away from the hips (m)")
    _within("neck_distance", float(np.linalg.norm(neck)), "neck to shoulders' midpoint (m)")
    for i, axis in enumerate("xyz"):
        _within(axis, float(mid_shoulder[i]),
                f"shoulders' midpoint {axis} in the base frame (m; the person must be in front "
                f"of the robot, within reach)")
    if scenario == "upright":
        _within("upright_spine_cos", _cos(u, np.array([0.0, 0.0, 1.0])),
                "cos of the spine and the vertical (upright: hips below the neck)")
    else:
        _within("horizontal_spine_sin", float(u[2]),
                "vertical component of the spine direction (horizontal: lying)")
    _within("facing_cos", _cos(_unit(np.cross(across, spine)), FACING[scenario]),
            f"cos of the torso normal and the trained facing direction ({scenario}: "
            f"{'back to the robot' if scenario == 'upright' else 'face up'}; left and right "
            f"swapped?)")
