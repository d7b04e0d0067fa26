"""The paper's low-level controller: compliant joint-position control towards J + a.

The MJCF's position actuators (force-limited by Baxter's effort limits, arms gravity-compensated)
track a reference that moves from the current joint angles to the target at no more than the
joint velocity limits. One call gets at most ``max_time`` seconds of simulated time and ends
early once the arms have settled: the reference has arrived and either every joint is slower
than ``settle_velocity``, or ``hold_time`` more seconds have passed (arms pressing on a bobbing
body never come to rest, so waiting for that would always spend the full budget).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np


@dataclass(frozen=True)
class ControllerParams:
    """Settings of the joint controller (seconds, rad/s)."""

    max_time: float = 2.0
    settle_velocity: float = 0.05
    hold_time: float = 0.3
    substeps_per_check: int = 5

    def validate(self) -> None:
        """Raise ``ValueError`` naming a bad value."""
        if not 0.0 < self.max_time <= 10.0:
            raise ValueError(f"controller.max_time={self.max_time} out of range; allowed (0, 10] s")
        if self.settle_velocity <= 0.0:
            raise ValueError(f"controller.settle_velocity={self.settle_velocity} must be > 0")
        if self.hold_time < 0.0:
            raise ValueError(f"controller.hold_time={self.hold_time} must be >= 0")
        if self.substeps_per_check < 1:
            raise ValueError(
                f"controller.substeps_per_check={self.substeps_per_check} must be >= 1")


@dataclass(frozen=True)
class SettleReport:
    """What one controller call did: simulated time used, whether it settled, stability."""

    time: float
    settled: bool
    stable: bool
    substeps: int


class JointController:
    """Drives the 14 arm joints of a scene; ``on_substep`` moves anything else (the anchor)."""

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        qpos_idx: np.ndarray,
        qvel_idx: np.ndarray,
        act_idx: np.ndarray,
        lower: np.ndarray,
        upper: np.ndarray,
        velocity_limits: np.ndarray,
        params: ControllerParams,
        on_substep: Callable[[], None] | None = None,
    ) -> None:
        params.validate()
        self.model, self.data = model, data
        self.qpos_idx, self.qvel_idx, self.act_idx = qpos_idx, qvel_idx, act_idx
        self.lower, self.upper = lower, upper
        self.velocity_limits = np.asarray(velocity_limits, dtype=float)
        self.params = params
        self.on_substep = on_substep or (lambda: None)

    def clip(self, target: np.ndarray) -> np.ndarray:
        """Target joint angles clipped to the joint ranges."""
        return np.clip(target, self.lower, self.upper)

    def move_to(self, target: np.ndarray) -> SettleReport:
        """Track ``target`` (clipped) for at most ``max_time`` simulated seconds."""
        m, d, p = self.model, self.data, self.params
        target = self.clip(np.asarray(target, dtype=float))
        start = d.qpos[self.qpos_idx].copy()
        t0 = d.time
        chunk = p.substeps_per_check
        dt = m.opt.timestep * chunk
        travel = np.abs(target - start) / self.velocity_limits
        arrival = float(travel.max(initial=0.0))
        max_steps = int(round(p.max_time / dt))
        substeps, settled = 0, False
        for _ in range(max_steps):
            elapsed = d.time - t0 + dt
            frac = 1.0 if arrival <= elapsed else elapsed / arrival
            d.ctrl[self.act_idx] = start + frac * (target - start)
            self.on_substep()
            mujoco.mj_step(m, d, nstep=chunk)
            substeps += chunk
            if not (np.isfinite(d.qacc).all() and np.abs(d.qvel).max() < 1e3):
                return SettleReport(substeps * m.opt.timestep, False, False, substeps)
            since_arrival = d.time - t0 - arrival
            if since_arrival >= 0.0:
                slow = np.abs(d.qvel[self.qvel_idx]).max() < p.settle_velocity
                if slow or since_arrival >= p.hold_time:
                    settled = True
                    break
        return SettleReport(substeps * m.opt.timestep, settled, True, substeps)

    def hold(self, duration: float) -> SettleReport:
        """Keep the current joint references for ``duration`` simulated seconds (whatever
        moves meanwhile, e.g. a drifting person, moves against the arms' compliance)."""
        m, d, p = self.model, self.data, self.params
        chunk = p.substeps_per_check
        substeps = 0
        for _ in range(int(round(duration / (m.opt.timestep * chunk)))):
            self.on_substep()
            mujoco.mj_step(m, d, nstep=chunk)
            substeps += chunk
            if not (np.isfinite(d.qacc).all() and np.abs(d.qvel).max() < 1e3):
                return SettleReport(substeps * m.opt.timestep, False, False, substeps)
        return SettleReport(substeps * m.opt.timestep, True, True, substeps)
