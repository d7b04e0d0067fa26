"""Rethink Baxter capsule model: asset path, joint conventions and reference poses.

The MJCF (``assets/baxter.xml``) was written for this project from the published
numbers restated in the project's Baxter fact sheet (``baxter_kinematics.md``).
Joint order everywhere is right s0..w2, then left s0..w2 (14 joints), which is also
the model's qpos / qvel / ctrl order.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

BAXTER_XML: Path = Path(__file__).resolve().parent / "assets" / "baxter.xml"

SIDES: tuple[str, ...] = ("right", "left")
ARM_JOINT_SUFFIXES: tuple[str, ...] = ("s0", "s1", "e0", "e1", "w0", "w1", "w2")
ARM_LINKS: tuple[str, ...] = (
    "upper_shoulder",
    "lower_shoulder",
    "upper_elbow",
    "lower_elbow",
    "upper_forearm",
    "lower_forearm",
    "wrist",
    "hand",
)
ARM_JOINTS: tuple[str, ...] = tuple(f"{s}_{j}" for s in SIDES for j in ARM_JOINT_SUFFIXES)

TORSO_BODY: str = "base"
TORSO_HEIGHT: float = 0.93
"""World z of the torso origin (robot standing on its pedestal, as in Gazebo)."""

MIRROR_SIGNS: np.ndarray = np.array([-1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0])
"""Left-arm pose = MIRROR_SIGNS * right-arm pose mirrors it across the torso x-z plane."""


def _frozen(values: np.ndarray) -> np.ndarray:
    """Return a read-only float copy of ``values``."""
    out = np.array(values, dtype=float)
    out.setflags(write=False)
    return out


def _both_arms(per_arm: list[float]) -> np.ndarray:
    """Repeat one arm's per-joint values for both arms (14,)."""
    return _frozen(np.tile(np.asarray(per_arm, dtype=float), 2))


JOINT_LOWER: np.ndarray = _both_arms([-1.70168, -2.147, -3.05418, -0.05, -3.059, -1.5708, -3.059])
JOINT_UPPER: np.ndarray = _both_arms([1.70168, 1.047, 3.05418, 2.618, 3.059, 2.094, 3.059])
EFFORT_LIMITS: np.ndarray = _both_arms([50.0, 100.0, 50.0, 50.0, 15.0, 15.0, 15.0])
VELOCITY_LIMITS: np.ndarray = _both_arms([1.5, 1.5, 1.5, 1.5, 4.0, 4.0, 4.0])
POSITION_GAINS: np.ndarray = _both_arms([1000.0, 3000.0, 1000.0, 1500.0, 300.0, 300.0, 100.0])

CURVE_SITES: dict[str, tuple[str, ...]] = {
    side: tuple(f"{side}_curve{i}" for i in range(8)) for side in SIDES
}
"""Per arm, the 8 skeleton-curve points: s0, s1, e0, e1, w0, w1, w2 anchors, hand flange."""


def mirror_arm(right: np.ndarray) -> np.ndarray:
    """Left-arm joint vector (7,) that mirrors the given right-arm vector (7,)."""
    return MIRROR_SIGNS * np.asarray(right, dtype=float)


def _pose(right: list[float], left: list[float] | None = None) -> np.ndarray:
    """Full 14-joint pose; the left arm mirrors the right one unless given."""
    r = np.asarray(right, dtype=float)
    l_ = mirror_arm(r) if left is None else np.asarray(left, dtype=float)
    return _frozen(np.concatenate([r, l_]))


POSES: dict[str, np.ndarray] = {
    "zero": _pose([0.0] * 7),
    "untuck": _pose([0.08, -1.0, 1.19, 1.94, -0.67, 1.03, 0.50]),
    # Gazebo spawn pose (arms hanging). The published right s1 = 1.04701 is clipped to
    # the joint's upper limit 1.047 so that the pose and its ctrl are within range.
    "spawn": _pose(
        [-0.272659, 1.047, -0.00123203, 0.49262, -0.0806423, -0.0620532, 0.0265941],
        [0.192483, 1.047, 0.000806359, 0.491094, -0.178079, -0.0610333, -0.0124707],
    ),
    "ahead": _pose([0.7854, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
}


def load_model() -> mujoco.MjModel:
    """Compile the stand-alone Baxter model."""
    return mujoco.MjModel.from_xml_path(str(BAXTER_XML))


def _joint_ids(model: mujoco.MjModel) -> np.ndarray:
    """Joint ids of ARM_JOINTS in order."""
    return np.array([model.joint(name).id for name in ARM_JOINTS])


def joint_limits(model: mujoco.MjModel) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) joint ranges (14,) of ARM_JOINTS as compiled in ``model``."""
    rng = model.jnt_range[_joint_ids(model)]
    return rng[:, 0].copy(), rng[:, 1].copy()


def qpos_indices(model: mujoco.MjModel) -> np.ndarray:
    """qpos addresses (14,) of ARM_JOINTS in ``model``."""
    return model.jnt_qposadr[_joint_ids(model)].copy()


def dof_indices(model: mujoco.MjModel) -> np.ndarray:
    """qvel / dof addresses (14,) of ARM_JOINTS in ``model``."""
    return model.jnt_dofadr[_joint_ids(model)].copy()


def actuator_ids(model: mujoco.MjModel) -> np.ndarray:
    """Actuator ids (14,) of the position actuators, named like ARM_JOINTS."""
    return np.array([model.actuator(name).id for name in ARM_JOINTS])
