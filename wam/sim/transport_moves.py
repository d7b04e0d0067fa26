"""What the robot does after the hold, and how a transport is scored.

``release`` switches the anchor weld of a ``TransportScene`` off (the humanoid becomes a free
dynamic body; for a lift, it is put on the seat with its weight), ``retreat`` (task ``drag``)
slides the robot base backwards, ``lift`` raises it, each sampled into a ``TransportTrace``;
``drag_result`` and ``lift_result`` turn a trace into a ``TransportResult``: a transport counts
as held when the person came along and is still between the arms (``between_arms``). The
physical model (drag, drives, seat, self-support) is ``wam.sim.transport_scene``'s.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np

from wam.sim.transport_scene import SEAT_HALF, SEAT_PRESS, TransportScene

SAMPLE_EVERY = 5
"""Physics steps between two samples of a transport trace (0.02 s)."""


@dataclass
class TransportTrace:
    """Time series of one transport, sampled every ``SAMPLE_EVERY`` physics steps.

    ``base`` is the robot torso origin, ``torso`` the centre of the humanoid's torso box and
    ``origin`` the humanoid's body origin (its shoulder centre), world frame, ``(n, 3)`` each;
    ``seat`` the number of humanoid–seat/floor contacts.
    """

    t: np.ndarray
    base: np.ndarray
    torso: np.ndarray
    origin: np.ndarray
    seat: np.ndarray

    @property
    def base_x(self) -> np.ndarray:
        """Robot base x over time."""
        return self.base[:, 0]

    @property
    def torso_x(self) -> np.ndarray:
        """Humanoid torso x over time."""
        return self.torso[:, 0]

    @property
    def torso_z(self) -> np.ndarray:
        """Humanoid torso z over time."""
        return self.torso[:, 2]


@dataclass(frozen=True)
class TransportResult:
    """Did the person come along? Displacements along the transport direction (m)."""

    robot_displacement: float
    humanoid_displacement: float
    ratio: float
    held: bool
    seat_contact_lost: bool | None = None


def release(scene: TransportScene, freeze_arms: bool = False, squeeze: float = 0.0) -> None:
    """Switch the anchor weld off (buoyant water: the tether): the humanoid becomes a free
    dynamic body.

    ``drag``: it keeps its gravity compensation (a floating person is neutrally buoyant).
    ``lift``: it is at rest and out of the water (velocity zeroed, no drag), a static seat is
    put with its top at the thighs' lowest point (``SEAT_PRESS`` above it), and the arms get
    the share ``lift_weight_share`` of its weight (the rest is its legs' and the
    ``lift_gravcomp`` probe's).
    The arms keep their joint targets, which a pressing hold has not reached; with
    ``freeze_arms`` the targets become the measured joint angles instead (hold where they are),
    moved the fraction ``squeeze`` of the way back to the old targets: the arms keep that share
    of the hold's pressing (see ``LIFT_SQUEEZE``).
    """
    if not 0.0 <= squeeze <= 1.0:
        raise ValueError(f"squeeze={squeeze!r} out of range; allowed [0, 1]")
    m, d = scene.model, scene.data
    if scene.weld is not None:
        d.eq_active[scene.weld] = 0
    scene.tethered = False
    if freeze_arms:
        q = d.qpos[scene.qpos_idx]
        d.ctrl[scene.act_idx] = q + squeeze * (d.ctrl[scene.act_idx] - q)
    if scene.task == "lift":
        d.qvel[scene.h_qvel:scene.h_qvel + 6] = 0.0
        m.dof_damping[scene.h_qvel:scene.h_qvel + 6] = 0.0
        bottom = scene.thigh_bottom()
        top = float(bottom[2]) + SEAT_PRESS
        d.mocap_pos[scene.seat_mocap] = [bottom[0], bottom[1], top - SEAT_HALF[2]]
        m.body_gravcomp[scene.humanoid_body] = scene.lift_self_support + scene.lift_gravcomp
        scene.in_water = False
    mujoco.mj_forward(m, d)


def min_jerk(tau: np.ndarray | float) -> np.ndarray | float:
    """Smooth 0 → 1 profile with zero velocity and acceleration at both ends."""
    tau = np.clip(tau, 0.0, 1.0)
    return tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)


def _drive(scene: TransportScene, actuator: int, qpos: int, delta: float, duration: float,
           hold: float, callback: Callable[[TransportScene], None] | None,
           delay: float = 0.0) -> TransportTrace:
    """Wait ``delay`` s, then move one base joint by ``delta`` along a minimum-jerk profile and
    hold ``hold`` s; arms keep their ctrl. Samples the trace (from the call, i.e. including the
    wait) and calls ``callback`` at every sample."""
    m, d = scene.model, scene.data
    start, t0 = float(d.qpos[qpos]), d.time
    n_steps = int(round((delay + duration + hold) / m.opt.timestep))
    rows: list[tuple[float, np.ndarray, np.ndarray, np.ndarray, int]] = []

    def sample() -> None:
        rows.append((d.time - t0, scene.base_position(), scene.torso_position(),
                     scene.humanoid_pose()[0], scene.seat_contacts()))
        if callback is not None:
            callback(scene)

    sample()
    for step in range(1, n_steps + 1):
        d.ctrl[actuator] = start + delta * float(min_jerk((d.time - t0 - delay) / duration))
        scene.controller.on_substep()
        mujoco.mj_step(m, d)
        if step % SAMPLE_EVERY == 0 or step == n_steps:
            sample()
    return TransportTrace(*(np.array([r[i] for r in rows]) for i in range(5)))


def retreat(scene: TransportScene, distance: float = 1.0, duration: float = 3.0,
            hold: float = 1.0,
            callback: Callable[[TransportScene], None] | None = None) -> TransportTrace:
    """Slide the robot ``distance`` m backwards (−x) in ``duration`` s, then hold ``hold`` s,
    the arms keeping their last joint targets; returns the trace."""
    return _drive(scene, scene.drive_act, scene.slide_x, -distance, duration, hold, callback)


def settle(scene: TransportScene, seconds: float) -> None:
    """Let the scene run ``seconds`` with every ctrl unchanged (e.g. a released person
    settling on the seat)."""
    for _ in range(int(round(seconds / scene.model.opt.timestep))):
        scene.controller.on_substep()
        mujoco.mj_step(scene.model, scene.data)


def lift(scene: TransportScene, height: float = 0.15, duration: float = 2.0, hold: float = 1.0,
         settle_time: float = 0.5,
         callback: Callable[[TransportScene], None] | None = None) -> TransportTrace:
    """Let the released person settle on the seat for ``settle_time`` s, then raise the robot
    torso ``height`` m in ``duration`` s and hold ``hold`` s; the arms keep their targets.
    Returns the trace from the release (seated on the seat that ``release`` put under it), so
    a person the arms carry off the seat already while settling still counts as lifted."""
    return _drive(scene, scene.lift_act, scene.slide_z, height, duration, hold, callback,
                  delay=settle_time)


def arm_load(scene: TransportScene) -> tuple[float, float]:
    """What the arms bear now in buoyant water: the share of the person's weight the water does
    not carry (``1 − buoyancy / weight``; the arms carry it, or the person is accelerating;
    down to ``−reserve`` for a person pushed under), and
    the largest arm actuator force as a share of its effort limit (1: a joint is saturated,
    Baxter's torque limits stop the lift there)."""
    assert scene.buoyancy is not None and scene.anchor_motion is not None
    b = scene.buoyancy
    rise = float(scene.humanoid_pose()[0][2] - scene.anchor_motion.position(scene.data.time)[2])
    share = 1.0 - b.buoyancy(rise) / (b.mass * 9.81)
    act = scene.act_idx
    limit = scene.model.actuator_forcerange[act, 1]
    torque = float(np.max(np.abs(scene.data.actuator_force[act]) / limit))
    return share, torque


def cradle_result(trace: TransportTrace, min_rise: float = 0.10,
                  tolerance: float = 0.2) -> TransportResult:
    """Score a cradle lift out of the water: held when the torso rose ``min_rise`` m and the
    humanoid is still between the arms (``between_arms`` over the lift)."""
    robot = float(trace.base[-1, 2] - trace.base[0, 2])
    human = float(trace.torso_z[-1] - trace.torso_z[0])
    ratio = human / robot if abs(robot) > 1e-6 else float("nan")
    return TransportResult(robot, human, ratio, bool(human >= min_rise
                                                      and between_arms(trace, tolerance)))


def between_arms(trace: TransportTrace, tolerance: float = 0.2) -> bool:
    """True when the humanoid is still between the arms at the end: relative to the robot base
    its origin (shoulder centre, where the arms hold it) is at most ``tolerance`` m further out
    (+x) than at the start (not left behind; closer is fine, the robot's torso bounds it) and
    moved at most ``tolerance`` m sideways and up or down (not slipped or squeezed out)."""
    rel = trace.origin - trace.base
    shift = rel[-1] - rel[0]
    return bool(shift[0] <= tolerance and abs(shift[1]) <= tolerance
                and abs(shift[2]) <= tolerance)


def drag_result(trace: TransportTrace, min_ratio: float = 0.8,
                tolerance: float = 0.2) -> TransportResult:
    """Score a retreat: held when the torso moved back at least ``min_ratio`` as far as the
    robot and stayed between the arms (see ``between_arms``)."""
    robot = float(trace.base_x[0] - trace.base_x[-1])
    human = float(trace.torso_x[0] - trace.torso_x[-1])
    ratio = human / robot if abs(robot) > 1e-6 else float("nan")
    held = bool(ratio >= min_ratio and between_arms(trace, tolerance))
    return TransportResult(robot, human, ratio, held)


def lift_result(trace: TransportTrace, min_rise: float = 0.10,
                tolerance: float = 0.2) -> TransportResult:
    """Score a lift: held when the torso rose ``min_rise`` m, the seat contact of the start
    (the release, see ``lift``) is lost at the end and the humanoid is still between the arms."""
    robot = float(trace.base[-1, 2] - trace.base[0, 2])
    human = float(trace.torso_z[-1] - trace.torso_z[0])
    ratio = human / robot if abs(robot) > 1e-6 else float("nan")
    lost = bool(trace.seat[0] > 0 and trace.seat[-1] == 0)
    held = bool(human >= min_rise and lost and between_arms(trace, tolerance))
    return TransportResult(robot, human, ratio, held, lost)


__all__ = ["TransportTrace", "TransportResult", "release", "retreat", "lift", "settle",
           "between_arms", "drag_result", "lift_result", "cradle_result", "arm_load",
           "min_jerk", "SAMPLE_EVERY"]
