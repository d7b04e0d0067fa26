"""A scripted reference hold (no learning): the calibration yardstick of the scene.

The hold pose was found by a search over mirrored joint angles maximising the kinematic Γ_U of
the standard body at the centre of the placement square (x = 0.65 m) without any penetration
(Γ_U = 2.14).
The script opens the arms wide (s0 turned outward) while rolling the forearms into place, then
closes them around the chest under the humanoid's raised arms. It issues ordinary actions, so it
is bound by the same action scale and controller as a learned policy.
"""

from __future__ import annotations

import numpy as np

from wam.sim.baxter import mirror_arm

HOLD_RIGHT = np.array([0.499, 0.788, 2.146, 0.667, 0.286, 1.681, 0.231])
OPEN_S0 = 0.3


def hold_pose() -> np.ndarray:
    """The 14 joint angles of the reference hold (right arm, then the mirrored left arm)."""
    return np.concatenate([HOLD_RIGHT, mirror_arm(HOLD_RIGHT)])


def open_pose() -> np.ndarray:
    """The hold pose with both arms turned ``OPEN_S0`` rad outward about s0."""
    right = HOLD_RIGHT.copy()
    right[0] -= OPEN_S0
    return np.concatenate([right, mirror_arm(right)])


class ScriptedHold:
    """Open-loop policy: move towards the open pose for ``open_steps`` steps, then the hold."""

    def __init__(self, action_scale: float, open_steps: int = 6) -> None:
        self.action_scale = action_scale
        self.open_steps = open_steps
        self.t = 0

    def reset(self) -> None:
        """Start a new episode."""
        self.t = 0

    def __call__(self, joint_angles: np.ndarray) -> np.ndarray:
        """Action in [-1, 1]^14 for the current joint angles: a step along the straight line in
        joint space towards the current waypoint, as long as the action scale allows."""
        target = open_pose() if self.t < self.open_steps else hold_pose()
        self.t += 1
        action = (target - joint_angles) / self.action_scale
        return action / max(1.0, float(np.abs(action).max()))
