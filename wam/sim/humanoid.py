"""Parametric humanoid: body dimensions, its collision geometry and its skeleton curves.

The body is one rigid free body (torso, shoulders, head, upper arms, forearms, legs) built from
boxes, capsules and spheres. Its frame has the origin midway between the shoulder joints, +x
pointing out of the chest, +y to the humanoid's left and +z up the spine. The skeleton curves of
the paper live in this frame and are mapped to the world with the body's pose.

The upper arms hang away from the torso (``arm_abduction``), as for a person floating in water,
so that a robot arm fits between upper arm and torso — that is where the paper's good holds
(Γ_U ≈ 2) come from.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import mujoco
import numpy as np

CURVE_SEGMENTS = 10
CURVE_NAMES = ("h_arm", "h_c", "h_r", "h_l")


@dataclass(frozen=True)
class HumanoidParams:
    """Dimensions of a humanoid, metres, radians and kilograms."""

    height: float = 1.75
    shoulder_width: float = 0.40
    torso_width: float = 0.32
    torso_depth: float = 0.22
    upper_arm_length: float = 0.30
    forearm_length: float = 0.27
    arm_radius: float = 0.045
    arm_abduction: float = 1.25
    mass: float = 70.0

    @property
    def torso_length(self) -> float:
        """Shoulder-to-hip distance, a fixed fraction of the height."""
        return 0.30 * self.height

    def validate(self) -> None:
        """Raise ``ValueError`` naming the first parameter outside its allowed range."""
        bounds = {
            "height": (1.0, 2.5),
            "shoulder_width": (0.2, 0.8),
            "torso_width": (0.15, 0.7),
            "torso_depth": (0.1, 0.6),
            "upper_arm_length": (0.15, 0.5),
            "forearm_length": (0.1, 0.5),
            "arm_radius": (0.02, 0.1),
            "arm_abduction": (0.0, 1.4),
            "mass": (10.0, 250.0),
        }
        for name, (lo, hi) in bounds.items():
            value = getattr(self, name)
            if not (lo <= value <= hi):
                raise ValueError(f"body.{name}={value!r} is out of range; allowed [{lo}, {hi}]")
        if self.torso_width > self.shoulder_width + 0.15:
            raise ValueError(
                f"body.torso_width={self.torso_width} exceeds body.shoulder_width + 0.15 "
                f"({self.shoulder_width + 0.15:.2f}); widen the shoulders or narrow the torso"
            )


PRESETS: dict[str, HumanoidParams] = {
    "standard": HumanoidParams(),
    "slim": HumanoidParams(
        height=1.90, shoulder_width=0.38, torso_width=0.27, torso_depth=0.18,
        upper_arm_length=0.33, forearm_length=0.29, arm_radius=0.04, mass=65.0,
    ),
    "stout": HumanoidParams(
        height=1.60, shoulder_width=0.46, torso_width=0.40, torso_depth=0.30,
        upper_arm_length=0.28, forearm_length=0.25, arm_radius=0.055, mass=95.0,
    ),
}


def make_params(preset: str = "standard", **overrides: float) -> HumanoidParams:
    """A preset with single parameters overridden, validated."""
    if preset not in PRESETS:
        raise ValueError(f"body={preset!r} is not a preset; allowed: {', '.join(PRESETS)}")
    fields = {f.name for f in dataclasses.fields(HumanoidParams)}
    unknown = sorted(set(overrides) - fields)
    if unknown:
        allowed = ", ".join(sorted(fields))
        raise ValueError(f"unknown body parameter {unknown[0]!r}; allowed: {allowed}")
    params = dataclasses.replace(PRESETS[preset], **overrides)
    params.validate()
    return params


def resample_polyline(vertices: np.ndarray, n_segments: int = CURVE_SEGMENTS) -> np.ndarray:
    """Points at equal arc length along a polyline: ``(n_segments + 1, 3)``."""
    vertices = np.asarray(vertices, dtype=float)
    seg = np.linalg.norm(np.diff(vertices, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    t = np.linspace(0.0, s[-1], n_segments + 1)
    return np.stack([np.interp(t, s, vertices[:, k]) for k in range(3)], axis=1)


def _elbow(p: HumanoidParams, side: float) -> np.ndarray:
    """Elbow position; ``side`` is +1 for the left, -1 for the right arm."""
    a = p.arm_abduction
    return np.array(
        [0.0, side * (p.shoulder_width / 2 + p.upper_arm_length * math.sin(a)),
         -p.upper_arm_length * math.cos(a)]
    )


def _wrist(p: HumanoidParams, side: float) -> np.ndarray:
    """Wrist position: the forearm continues the upper arm, bent a little forward."""
    a = p.arm_abduction
    upper = np.array([0.0, side * math.sin(a), -math.cos(a)])
    direction = 0.8 * upper + np.array([0.45, 0.0, -0.2])
    return _elbow(p, side) + p.forearm_length * direction / np.linalg.norm(direction)


KEYPOINTS = ("neck", "left_shoulder", "right_shoulder", "left_elbow", "right_elbow",
             "left_hip", "right_hip")
ABOVE_SHOULDERS = 0.10
BELOW_HIPS = 0.05
SIDE_BEND = 0.15


def body_keypoints(p: HumanoidParams) -> dict[str, np.ndarray]:
    """The skeleton keypoints of a body in its own frame (the set ``wam.deploy`` accepts).

    ``neck`` sits 0.10 m above the shoulder line; the hips 2 cm inside the torso's sides, so
    the side curves stay inside the collision geometry and arms cannot pass through them.
    """
    half_sw, side_y, L = p.shoulder_width / 2, p.torso_width / 2 - 0.02, p.torso_length
    return {
        "neck": np.array([0.0, 0.0, ABOVE_SHOULDERS]),
        "left_shoulder": np.array([0.0, half_sw, 0.0]),
        "right_shoulder": np.array([0.0, -half_sw, 0.0]),
        "left_elbow": _elbow(p, 1.0),
        "right_elbow": _elbow(p, -1.0),
        "left_hip": np.array([0.0, side_y, -L]),
        "right_hip": np.array([0.0, -side_y, -L]),
    }


def curves_from_keypoints(kp: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The paper's four humanoid curves, ``(11, 3)`` each, from skeleton keypoints.

    ``h_arm`` runs left elbow → left shoulder → right shoulder → right elbow; ``h_c`` from the
    neck down the torso centre to 5 cm below the hips; ``h_r``/``h_l`` from above each shoulder
    through it and down that side of the torso (slightly longer than the torso). Works in any
    frame: only differences of keypoints and the spine direction are used.
    """
    ls, rs, lh, rh = kp["left_shoulder"], kp["right_shoulder"], kp["left_hip"], kp["right_hip"]
    mid_shoulder, mid_hip = (ls + rs) / 2, (lh + rh) / 2
    up = kp["neck"] - mid_shoulder
    spine = mid_shoulder - mid_hip
    length = float(np.linalg.norm(spine))
    u = spine / max(length, 1e-9)

    def side(shoulder: np.ndarray, hip: np.ndarray) -> np.ndarray:
        return resample_polyline(np.stack([
            shoulder + up, shoulder, hip + (length - SIDE_BEND) * u, hip - BELOW_HIPS * u]))

    return {
        "h_arm": resample_polyline(np.stack([kp["left_elbow"], ls, rs, kp["right_elbow"]])),
        "h_c": resample_polyline(np.stack([kp["neck"], mid_hip - BELOW_HIPS * u])),
        "h_r": side(rs, rh),
        "h_l": side(ls, lh),
    }


def skeleton_curves(p: HumanoidParams) -> dict[str, np.ndarray]:
    """The four humanoid curves of a body in its own frame (see ``curves_from_keypoints``)."""
    return curves_from_keypoints(body_keypoints(p))


def add_humanoid(spec: mujoco.MjSpec, p: HumanoidParams, name: str = "humanoid") -> mujoco.MjsBody:
    """Add the humanoid as a free body (gravity-compensated: it floats) to ``spec``.

    Returns the body; the caller places it and connects it to its motion (weld to a mocap).
    """
    body = spec.worldbody.add_body(name=name, gravcomp=1.0)
    body.add_freejoint(name=f"{name}_free")
    L = p.torso_length
    rgba_skin = [0.93, 0.75, 0.60, 1.0]
    rgba_suit = [0.95, 0.55, 0.10, 1.0]
    capsule, box, sphere = (
        mujoco.mjtGeom.mjGEOM_CAPSULE, mujoco.mjtGeom.mjGEOM_BOX, mujoco.mjtGeom.mjGEOM_SPHERE,
    )
    volumes = []

    def geom(kind: str, gtype: mujoco.mjtGeom, rgba: list[float], **kw: object) -> None:
        g = body.add_geom(name=f"{name}_{kind}", type=gtype, rgba=rgba, **kw)
        g.condim = 3
        g.friction = [0.8, 0.02, 0.001]
        volumes.append(g)

    chest_top = -0.04
    r_side = p.torso_depth / 2
    inner = p.torso_width / 2 - r_side
    geom("torso", box, rgba_suit,
         size=[r_side, max(inner, 0.01), (L + chest_top) / 2],
         pos=[0.0, 0.0, (chest_top - L) / 2])
    for side, sign in (("left", 1.0), ("right", -1.0)):
        geom(f"{side}_flank", capsule, rgba_suit, size=[r_side, 0, 0],
             fromto=[0, sign * inner, chest_top - r_side, 0, sign * inner, -L + r_side])
    half_sw = p.shoulder_width / 2
    geom("shoulders", capsule, rgba_suit, size=[0.06, 0, 0],
         fromto=[0, -half_sw + 0.03, -0.03, 0, half_sw - 0.03, -0.03])
    geom("neck", capsule, rgba_skin, size=[0.05, 0, 0], fromto=[0, 0, 0, 0, 0, 0.12])
    geom("head", sphere, rgba_skin, size=[0.11, 0, 0], pos=[0.01, 0.0, 0.24])
    for side, sign in (("left", 1.0), ("right", -1.0)):
        shoulder = [0.0, sign * half_sw, 0.0]
        elbow, wrist = _elbow(p, sign), _wrist(p, sign)
        geom(f"{side}_upper_arm", capsule, rgba_suit, size=[p.arm_radius, 0, 0],
             fromto=[*shoulder, *elbow])
        geom(f"{side}_forearm", capsule, rgba_skin, size=[p.arm_radius * 0.85, 0, 0],
             fromto=[*elbow, *wrist])
        hip = [0.0, sign * p.torso_width / 4, -L]
        knee = [0.05, sign * p.torso_width / 4, -L - 0.25 * p.height]
        geom(f"{side}_thigh", capsule, rgba_suit, size=[0.07 * p.height / 1.75, 0, 0],
             fromto=[*hip, *knee])
    body.mass = p.mass
    body.explicitinertial = True
    body.ipos = [0.0, 0.0, -L / 2]
    body.inertia = [p.mass * (L**2 + p.torso_width**2) / 12] * 3
    for curve, points in skeleton_curves(p).items():
        for i, point in enumerate(points):
            body.add_site(name=f"{name}_{curve}_{i}", pos=point, size=[0.012, 0, 0],
                          rgba=[0.1, 0.3, 0.9, 1.0], group=3)
    return body
