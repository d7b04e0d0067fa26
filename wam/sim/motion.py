"""How the humanoid's anchor moves: waves (vertical sinusoid), still, floating (fixed, tilted),
plus an optional sideways *drift* (a current carrying the person) that starts mid-episode."""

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


@dataclass(frozen=True)
class Drift:
    """A current that carries the person sideways/forwards once, mid-episode.

    Attributes:
        step: the env step (0-based) after whose arm move the current carries the person; the
            scene then runs for ``duration`` with the arms holding, so the next observation
            shows the person displaced.
        dx: displacement along world x (away from the robot), metres.
        dy: displacement along world y, metres.
        duration: seconds over which the displacement builds up (smoothstep), > 0.
    """

    step: int
    dx: float
    dy: float
    duration: float = 1.0

    def offset(self, elapsed: float) -> np.ndarray:
        """Horizontal displacement ``elapsed`` seconds after the current set in (0 before)."""
        u = min(max(elapsed / self.duration, 0.0), 1.0)
        s = u * u * (3.0 - 2.0 * u)
        return np.array([self.dx * s, self.dy * s, 0.0])


class AnchorMotion:
    """Position and orientation of the humanoid's anchor over simulated time.

    Args:
        params: the motion (waves/still/floating) and its amplitude, period and tilt.
        base_pos: the anchor's rest position (world, metres).
        base_quat: the scenario's base orientation (w, x, y, z).
        phase: wave phase at ``t = 0`` (rad).
        yaw: extra rotation of the person about the vertical (rad), applied first.
        tilt: ``(roll, pitch)`` (rad) to apply whatever the motion; ``None``: the motion's own
            tilt for ``floating``, none otherwise (the paper's protocol).
    """

    def __init__(self, params: MotionParams, base_pos: np.ndarray, base_quat: np.ndarray,
                 phase: float, yaw: float = 0.0,
                 tilt: tuple[float, float] | None = None) -> None:
        self.params = params
        self.base_pos = np.asarray(base_pos, dtype=float)
        self.phase = float(phase)
        quat = np.asarray(base_quat, dtype=float)
        if yaw != 0.0:
            quat = _quat_mul(euler_to_quat(0.0, 0.0, yaw), quat)
        if tilt is None and params.name == "floating":
            tilt = (params.tilt_roll, params.tilt_pitch)
        if tilt is not None:
            quat = _quat_mul(quat, euler_to_quat(tilt[0], tilt[1], 0.0))
        self.quat = quat
        self.drift: Drift | None = None
        self.drift_t0 = math.inf

    def start_drift(self, drift: Drift, t: float) -> None:
        """Let ``drift`` set in at simulated time ``t``."""
        self.drift, self.drift_t0 = drift, float(t)

    def position(self, t: float) -> np.ndarray:
        """Anchor position at time ``t``: bobbing vertically only in ``waves`` mode, plus the
        drift's displacement once it has set in."""
        pos = self.base_pos.copy()
        if self.params.name == "waves":
            pos[2] += self.params.amplitude * math.sin(
                2 * math.pi * t / self.params.period + self.phase)
        if self.drift is not None and t >= self.drift_t0:
            pos += self.drift.offset(t - self.drift_t0)
        return pos

    def velocity(self, t: float, h: float = 1e-3) -> np.ndarray:
        """The anchor's velocity at time ``t`` (central difference over ``h`` seconds): the
        water's velocity for the buoyant model's drag."""
        return (self.position(t + h) - self.position(t - h)) / (2 * h)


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
