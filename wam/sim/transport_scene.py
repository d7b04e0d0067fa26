"""The transport scene: the holding scene with a mobile robot, water drag and a seat.

The paper shows transport only in pictures; here it is measured
(``wam.protocols.transport_protocol`` holds and transports with a trained policy,
``python -m wam.transport`` is its command line).
This module is the physics: in ``TransportScene`` the torso body ``base`` (with the pedestal,
which moves with it) gets a slide joint along x (``base_slide_x``, driven by the position
actuator ``base_drive``) and one along z (``base_slide_z``, actuator ``base_lift``). After the
hold, ``wam.sim.transport_moves.release`` switches the anchor weld off so the humanoid is a
free dynamic body, and

- ``retreat`` (task ``drag``) slides the robot backwards while the arms keep their joint
  targets: a held person is dragged through the water, a merely touched one stays behind;
- ``lift`` (task ``lift``) puts the person, at rest, on a static seat under its thighs,
  gives it its weight and raises the robot's torso: a held person comes off the seat;
- ``lift`` (task ``cradle``, buoyant water only) raises the robot's torso with a person
  floating on their back in the arms: the water's share of the weight falls as the person
  rises, the arms carry the rest (the paper's cradle lift).

In buoyant water (``env.water=buoyant``, ``wam.sim.water``) the release lets go of the tether
instead of a weld: the person floats free, with buoyancy and the water's own drag (no
``DRAG_DAMPING``); a lift onto the seat takes the person out of the water.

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

A transport counts as held when the person came along and is still between the arms
(``wam.sim.transport_moves``: ``drag_result``, ``lift_result``, ``between_arms``).
"""

from __future__ import annotations

import functools
from collections.abc import Callable

import mujoco
import numpy as np

from wam.sim.baxter import TORSO_BODY, TORSO_HEIGHT
from wam.sim.controller import ControllerParams
from wam.sim.humanoid import HumanoidParams
from wam.sim.motion import MotionParams
from wam.sim.scene import EpisodeCondition, Placement, Scene

TASKS = ("drag", "lift", "cradle")
"""``drag``: slide the robot back through the water; ``lift``: raise a seated person;
``cradle``: raise a person floating on their back out of buoyant water (``env.water=buoyant``)."""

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
        water: str = "anchor",
        task: str = "drag",
        lift_gravcomp: float = 0.0,
        lift_self_support: float = LIFT_SELF_SUPPORT,
    ) -> None:
        if task not in TASKS:
            raise ValueError(f"task={task!r} is not known; allowed: {', '.join(TASKS)}")
        check_lift_shares(lift_gravcomp, lift_self_support)
        if task == "cradle" and water != "buoyant":
            raise ValueError("task='cradle' lifts the person out of the water; it needs "
                             "env.water=buoyant (the run's water is anchor)")
        self.task, self.lift_gravcomp = task, float(lift_gravcomp)
        self.lift_self_support = float(lift_self_support)
        super().__init__(humanoid, scenario, motion, controller, placement, weld_solref, water)
        m = self.model
        self.slide_x = m.jnt_qposadr[m.joint("base_slide_x").id]
        self.slide_z = m.jnt_qposadr[m.joint("base_slide_z").id]
        self.drive_act = m.actuator("base_drive").id
        self.lift_act = m.actuator("base_lift").id
        self.weld = m.equality("anchor_weld").id if water == "anchor" else None
        self.base_body = m.body(TORSO_BODY).id
        self.seat_mocap = m.body_mocapid[m.body("seat").id]
        self.seat_geoms = np.array([m.geom("seat").id, m.geom("floor").id])
        self.torso_geom = m.geom("humanoid_torso").id
        self.thigh_geoms = np.array([m.geom(g).id for g in HUMANOID_THIGHS])
        self.water_damping = m.dof_damping[self.h_qvel:self.h_qvel + 6].copy()

    @classmethod
    def factory(cls, task: str = "drag", lift_gravcomp: float = 0.0,
                lift_self_support: float = LIFT_SELF_SUPPORT) -> Callable[..., TransportScene]:
        """A scene factory for ``HoldingEnv(scene_factory=...)``.

        The environment builds its scene from the body, scenario, motion, controller and
        placement (and rebuilds it when an episode draws another body); this factory makes
        that scene a transport scene with the given task and weight shares.

        Args:
            task: ``drag`` or ``lift`` (``TASKS``).
            lift_gravcomp: see the class docstring.
            lift_self_support: see the class docstring.

        Returns:
            ``TransportScene`` with these keywords bound; the arguments are checked now, so a
            bad value fails before any scene is compiled.
        """
        if task not in TASKS:
            raise ValueError(f"task={task!r} is not known; allowed: {', '.join(TASKS)}")
        check_lift_shares(lift_gravcomp, lift_self_support)
        return functools.partial(cls, task=task, lift_gravcomp=lift_gravcomp,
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
        if self.water == "anchor":  # the buoyant model has its own drag (wam.sim.water)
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
        self.model.body_gravcomp[self.humanoid_body] = 1.0 if self.water == "anchor" else 0.0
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


__all__ = ["TransportScene", "TASKS", "check_lift_shares", "DRAG_DAMPING", "DRAG_ROT_DAMPING",
           "LIFT_SELF_SUPPORT", "LIFT_SQUEEZE", "SEAT_HALF", "SEAT_PRESS", "SEAT_PARK"]
