"""How the humanoid's anchor moves: waves (vertical sinusoid), still, floating (fixed, tilted)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

MOTIONS = ("waves", "still", "floating")


@dataclass(frozen=True)
class MotionParams:
    """Anchor motion. ``amplitude`` is half the peak-to-peak bob (paper: 25 cm peak to peak)."""

    name: str = "waves"
    amplitude: float = 0.125
    period: float = 4.0
    tilt_pitch: float = -0.45
    tilt_roll: float = 0.15

    def validate(self) -> None:
        """Raise ``ValueError`` naming the bad value and what is allowed."""
        if self.name not in MOTIONS:
            raise ValueError(f"motion={self.name!r} is not known; allowed: {', '.join(MOTIONS)}")
        if not 0.0 <= self.amplitude <= 0.5:
            raise ValueError(f"motion.amplitude={self.amplitude} out of range; allowed [0, 0.5] m")
        if not self.period > 0.0:
            raise ValueError(f"motion.period={self.period} must be > 0 s")


def euler_to_quat(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Quaternion (w, x, y, z) of the rotation R = Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return np.array([
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    ])


class AnchorMotion:
    """Position and orientation of the humanoid's anchor over simulated time."""

    def __init__(self, params: MotionParams, base_pos: np.ndarray, base_quat: np.ndarray,
                 phase: float) -> None:
        self.params = params
        self.base_pos = np.asarray(base_pos, dtype=float)
        self.phase = float(phase)
        if params.name == "floating":
            tilt = euler_to_quat(params.tilt_roll, params.tilt_pitch, 0.0)
            self.quat = _quat_mul(np.asarray(base_quat, dtype=float), tilt)
        else:
            self.quat = np.asarray(base_quat, dtype=float)

    def position(self, t: float) -> np.ndarray:
        """Anchor position at time ``t``: bobbing vertically only in ``waves`` mode."""
        if self.params.name != "waves":
            return self.base_pos.copy()
        dz = self.params.amplitude * math.sin(2 * math.pi * t / self.params.period + self.phase)
        return self.base_pos + np.array([0.0, 0.0, dz])


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product of quaternions (w, x, y, z)."""
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array([
        w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
        w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
        w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
        w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
    ])
