"""Transport after the hold: does the robot really hold the person, or only wrap its arms?

The paper shows transport only in pictures. Here it is measured. ``TransportScene`` is the
holding scene with a mobile robot: the torso body ``base`` (with the pedestal, which moves with
it) gets a slide joint along x (``base_slide_x``, driven by the position actuator
``base_drive``) and one along z (``base_slide_z``, actuator ``base_lift``). After the hold,
``release`` switches the anchor weld off so the humanoid is a free dynamic body, and

- ``retreat`` (task ``drag``) slides the robot backwards while the arms keep their joint
  targets: a held person is dragged through the water, a merely touched one stays behind;
- ``lift`` (task ``lift``) puts the person, at rest, on a static seat under its thighs,
  gives it its weight and raises the robot's torso: a held person comes off the seat.

Physical model choices (all constants below):

- Water drag is linear damping on the humanoid's free joint: ``DRAG_DAMPING`` = 30 N·s/m
  (a linearisation of quadratic drag ½·ρ·C_d·A·v² with ρ = 1000 kg/m³, C_d·A ≈ 0.2 m², at the
  retreat's typical 0.3 m/s) and ``DRAG_ROT_DAMPING`` = 7.5 N·m·s/rad about each axis (the
  same drag spread along a 1.75 m body: c·L²/12 ≈ 7.7). It is part of the model from the
  start, so it also acts (≤ 6 N at the waves' 0.2 m/s) during the hold, which the soft weld
  dominates.
- In the water the humanoid keeps its gravity compensation: a floating person is neutrally
  buoyant, so once released it neither sinks nor rises by itself; only the arms and the drag
  act on it. There is no hydrostatic restoring force either, so an upward push of the arms
  lifts it freely.
- The base carries its own weight (gravcomp) so the actuators only feel the load; the stiff
  drives keep it within a few millimetres during the hold, so the hold is the training one
  (final Γ_U within ±0.03 of the rigid-base scene for the same policy and seed). The pedestal
  moves with the base and does not touch the floor (a mobile base; wheels are not modelled).
- The lift is the paper's "the holding action can safely help it to stand up": a person being
  helped up from sitting carries part of its own weight on its legs. That share,
  ``lift_self_support`` (default ``LIFT_SELF_SUPPORT`` = 0.5), acts as an upward force at the
  humanoid's centre of mass (the rigid body has no working legs; at seat-off the feet are under
  the centre of mass, so the leg force gives no moment); the arms must carry the rest.
  ``lift_self_support=0`` is a limp person of full weight: Baxter's effort limits (s1 100 N·m,
  e1 50 N·m) cannot carry that at the lever of a hold under the shoulders, the shoulder joints
  saturate and the arms bend under the load while the person stays seated. ``lift_gravcomp`` is
  a separate probe of the load the arms can carry (compensated on top of the self-support).
- The seated person is at rest and in air: at release the lift zeroes the humanoid's velocity
  (the waves' bobbing during the hold is not carried onto the seat) and switches the water drag
  off. The seat's top is put at the thighs' lowest point (``SEAT_PRESS`` above it) wherever that
  is: the floor does not touch the humanoid, and the hold's wave trough can take the thighs
  below the floor plane. The lift's trace starts at the release, seated.
- The hold-keeping controller keeps, in a lift, a share ``LIFT_SQUEEZE`` of the hold's
  pressing, so friction survives the release (``release(..., squeeze=...)``).

A transport counts as held when the person came along (``drag_result``, ``lift_result``) and
is still between the arms (``between_arms``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np

from wam.sim.baxter import TORSO_BODY, TORSO_HEIGHT
from wam.sim.controller import ControllerParams
from wam.sim.humanoid import HumanoidParams
from wam.sim.motion import MotionParams
from wam.sim.scene import EpisodeCondition, Placement, Scene

TASKS = ("drag", "lift")
CSV_COLUMNS = ("task", "body", "episode", "final_linking", "gamma_success", "robot_displacement",
               "humanoid_displacement", "ratio", "held", "self_support")
"""Columns of a run's ``eval/transport.csv`` (written by ``python -m wam.transport``, read by
the report); ``self_support`` is the lift's ``lift_self_support`` (empty for drag), so rows of
a lift say what load the arms carried."""

DRAG_DAMPING = 30.0
"""Translational water drag on the released humanoid, N·s/m (linear)."""
DRAG_ROT_DAMPING = 7.5
"""Rotational water drag, N·m·s/rad."""

DRIVE_KP = 2.0e5
"""Stiffness of ``base_drive``, N/m: the base gives ≤ 1 cm under the ≤ 1.5 kN a hold exerts."""
DRIVE_FORCE = 2000.0
LIFT_KP = 5.0e5
"""Stiffness of ``base_lift``, N/m: ≤ 2 mm sag under a 95 kg person."""
LIFT_FORCE = 3000.0
DRIVE_MASS = 245.0
"""Mass the drives are critically damped for, kg: robot (~75 kg with arms) plus a heavy load."""

LIFT_SELF_SUPPORT = 0.5
"""Default share of its own weight the lifted person carries on its legs. On the Functional
Independence Measure a transfer with *moderate assistance* is one where the patient supplies
50–74 % of the effort and the helper the rest; 0.5 is that level's lower bound (the most help a
"moderate" lift asks for). For scale, robotic sit-to-stand handles in healthy adults carry up to
60 % of body weight (Ackermann, Sloot & Mombaur 2026, J NeuroEng Rehabil,
doi:10.1186/s12984-025-01849-9), i.e. the legs still carry ≥ 40 %."""

LIFT_SQUEEZE = 0.25
"""Default ``squeeze`` of the hold-keeping controller in a lift: the arms keep a quarter of the
hold's pressing (targets a quarter of the way from the measured angles back to the policy's
targets inside the body), so friction and the contact normal force survive the release. Frozen
arms (0) press with nothing and let the weighted person slide down through them; the policy's
full targets (1) push the person up and out of the arms. 0.25 was chosen on held-out holds
(episode seeds 500–509 of each body, not those ``wam.transport`` evaluates) at the default
self-support: 90 %, 100 %, 30 % of the Γ-successful ones held (slim, standard, stout), against
60 %, 22 %, 0 % with frozen arms and 90 %, 100 %, 40 % at 0.4 (at 0.5 and more a lighter load
is pushed out of the arms). A floating person (drag) needs no squeeze: it has no weight for
friction to carry."""

SEAT_HALF = (0.18, 0.30, 0.05)
"""Half sizes (x, y, z) of the seat box, m: wide enough for both thighs of every preset."""
SEAT_PRESS = 0.001
"""How far the seat's top is put above the thighs' lowest point at release, m: the person
starts seated (in contact; an exact touch is a contact or not by rounding), the 1 mm is within
the seated contact's own penetration under load."""
SEAT_PARK = (0.0, 5.0, -1.0)
"""Where the seat waits (out of the way) until a lift puts it under the humanoid."""

HUMANOID_THIGHS = ("humanoid_left_thigh", "humanoid_right_thigh")
SAMPLE_EVERY = 5
"""Physics steps between two samples of a transport trace (0.02 s)."""


def check_lift_shares(lift_gravcomp: float, lift_self_support: float) -> None:
    """Raise ``ValueError`` unless both weight shares and their sum lie in [0, 1]."""
    for name, value in (("lift_gravcomp", lift_gravcomp),
                        ("lift_self_support", lift_self_support)):
        if not 0.0 <= value <= 1.0:
            raise ValueError(f"{name}={value!r} out of range; allowed [0, 1]")
    if lift_gravcomp + lift_self_support > 1.0 + 1e-9:
        raise ValueError(f"lift_self_support + lift_gravcomp = "
                         f"{lift_self_support + lift_gravcomp:g} exceeds 1 (the whole weight)")


def _critical(kp: float, mass: float) -> float:
    """Velocity gain giving critical damping of ``mass`` on a spring ``kp``."""
    return 2.0 * float(np.sqrt(kp * mass))


class TransportScene(Scene):
    """The holding scene with a mobile (x) and lifting (z) robot base, water drag and a seat.

    Args:
        task: ``drag`` (floating person, neutrally buoyant) or ``lift`` (person on a seat
            under normal gravity once released); the other arguments are those of ``Scene``.
        lift_self_support: share of its weight the person carries on its own legs in a lift
            (see ``LIFT_SELF_SUPPORT``); 0 is a limp person of full weight.
        lift_gravcomp: share of the humanoid's weight compensated on top of that (a probe of
            what Baxter can carry); ``lift_self_support + lift_gravcomp`` must not exceed 1.
    """

    def __init__(
        self,
        humanoid: HumanoidParams,
        scenario: str = "upright",
        motion: MotionParams | None = None,
        controller: ControllerParams | None = None,
        placement: Placement | None = None,
        weld_solref: tuple[float, float] = (0.08, 1.0),
        task: str = "drag",
        lift_gravcomp: float = 0.0,
        lift_self_support: float = LIFT_SELF_SUPPORT,
    ) -> None:
        if task not in TASKS:
            raise ValueError(f"task={task!r} is not known; allowed: {', '.join(TASKS)}")
        check_lift_shares(lift_gravcomp, lift_self_support)
        self.task, self.lift_gravcomp = task, float(lift_gravcomp)
        self.lift_self_support = float(lift_self_support)
        super().__init__(humanoid, scenario, motion, controller, placement, weld_solref)
        m = self.model
        self.slide_x = m.jnt_qposadr[m.joint("base_slide_x").id]
        self.slide_z = m.jnt_qposadr[m.joint("base_slide_z").id]
        self.drive_act = m.actuator("base_drive").id
        self.lift_act = m.actuator("base_lift").id
        self.weld = m.equality("anchor_weld").id
        self.base_body = m.body(TORSO_BODY).id
        self.seat_mocap = m.body_mocapid[m.body("seat").id]
        self.seat_geoms = np.array([m.geom("seat").id, m.geom("floor").id])
        self.torso_geom = m.geom("humanoid_torso").id
        self.thigh_geoms = np.array([m.geom(g).id for g in HUMANOID_THIGHS])
        self.water_damping = m.dof_damping[self.h_qvel:self.h_qvel + 6].copy()

    @classmethod
    def like(cls, scene: Scene, task: str = "drag", lift_gravcomp: float = 0.0,
             lift_self_support: float = LIFT_SELF_SUPPORT) -> TransportScene:
        """A transport scene with the body, scenario, motion, controller and placement of
        ``scene`` (to swap into an environment built with a plain ``Scene``)."""
        return cls(scene.humanoid, scene.scenario, scene.motion_params, scene.controller.params,
                   scene.placement, task=task, lift_gravcomp=lift_gravcomp,
                   lift_self_support=lift_self_support)

    @property
    def lift_weight_share(self) -> float:
        """Share of the person's weight the arms must carry in a lift."""
        return 1.0 - self.lift_self_support - self.lift_gravcomp

    def _compile(self, humanoid: HumanoidParams,
                 weld_solref: tuple[float, float]) -> mujoco.MjModel:
        spec = self.build_spec(humanoid, weld_solref)
        self._add_transport(spec)
        model = spec.compile()
        free = model.jnt_dofadr[model.joint("humanoid_free").id]
        model.dof_damping[free:free + 3] = DRAG_DAMPING
        model.dof_damping[free + 3:free + 6] = DRAG_ROT_DAMPING
        return model

    @staticmethod
    def _add_transport(spec: mujoco.MjSpec) -> None:
        """Slide joints and drives on the base, the pedestal moved onto it, the seat."""
        base = spec.body(TORSO_BODY)
        base.gravcomp = 1.0
        for name in ("pedestal", "pedestal_column"):
            geom = spec.geom(name)
            pos = np.array(geom.pos) - np.array([0.0, 0.0, TORSO_HEIGHT])
            size, material = list(geom.size), geom.material
            spec.delete(geom)
            base.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_BOX, pos=pos.tolist(), size=size,
                          material=material, mass=0.0)
        for joint, axis, act, kp, force in (
            ("base_slide_x", [1, 0, 0], "base_drive", DRIVE_KP, DRIVE_FORCE),
            ("base_slide_z", [0, 0, 1], "base_lift", LIFT_KP, LIFT_FORCE),
        ):
            base.add_joint(name=joint, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=axis, range=[-2, 2])
            actuator = spec.add_actuator(name=act, target=joint, trntype=mujoco.mjtTrn.mjTRN_JOINT)
            actuator.set_to_position(kp=kp, kv=_critical(kp, DRIVE_MASS))
            actuator.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
            actuator.forcerange = [-force, force]
        # A mobile base: rolling on the floor is not modelled, so the pedestal does not touch it.
        spec.add_exclude(bodyname1="world", bodyname2=TORSO_BODY)
        seat = spec.worldbody.add_body(name="seat", mocap=True, pos=list(SEAT_PARK))
        seat.add_geom(name="seat", type=mujoco.mjtGeom.mjGEOM_BOX, size=list(SEAT_HALF),
                      rgba=[0.35, 0.45, 0.55, 1.0], friction=[0.8, 0.02, 0.001])

    def reset(self, arm_qpos: np.ndarray, offset_xy: np.ndarray, phase: float,
              condition: EpisodeCondition | None = None) -> None:
        """As ``Scene.reset``, and undo a previous transport (weightless humanoid in water,
        seat away)."""
        self.model.body_gravcomp[self.humanoid_body] = 1.0
        self.model.dof_damping[self.h_qvel:self.h_qvel + 6] = self.water_damping
        super().reset(arm_qpos, offset_xy, phase, condition)

    # --- reading --------------------------------------------------------------------------
    def base_position(self) -> np.ndarray:
        """World position of the robot's torso origin."""
        return self.data.xpos[self.base_body].copy()

    def torso_position(self) -> np.ndarray:
        """World position of the centre of the humanoid's torso box."""
        return self.data.geom_xpos[self.torso_geom].copy()

    def seat_contacts(self) -> int:
        """Number of contacts between the humanoid and its support (seat or floor)."""
        d = self.data
        human, seat = set(self.humanoid_geoms.tolist()), set(self.seat_geoms.tolist())
        n = 0
        for i in range(d.ncon):
            g1, g2 = int(d.contact[i].geom1), int(d.contact[i].geom2)
            if (g1 in human and g2 in seat) or (g2 in human and g1 in seat):
                n += 1
        return n

    def thigh_bottom(self) -> np.ndarray:
        """The point midway between the two thighs' lowest ends, its z at the lower one."""
        d, m = self.data, self.model
        lows = []
        for g in self.thigh_geoms:
            axis = d.geom_xmat[g].reshape(3, 3)[:, 2]
            half, radius = m.geom_size[g][1], m.geom_size[g][0]
            ends = d.geom_xpos[g] + np.outer([-half, half], axis)
            low = ends[np.argmin(ends[:, 2])].copy()
            low[2] -= radius
            lows.append(low)
        lows_arr = np.array(lows)
        return np.array([lows_arr[:, 0].mean(), lows_arr[:, 1].mean(), lows_arr[:, 2].min()])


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
    """Switch the anchor weld off: the humanoid becomes a free dynamic body.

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
    d.eq_active[scene.weld] = 0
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


__all__ = ["TransportScene", "TransportTrace", "TransportResult", "TASKS", "release", "retreat",
           "lift", "settle", "between_arms", "drag_result", "lift_result", "min_jerk",
           "check_lift_shares", "DRAG_DAMPING", "LIFT_SELF_SUPPORT", "LIFT_SQUEEZE"]
