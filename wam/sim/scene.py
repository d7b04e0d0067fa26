"""Scene assembly: Baxter + a parametric humanoid held by the water at a moving anchor.

The humanoid is a free body. With ``water="anchor"`` it is gravity-compensated and held by a soft
weld to a mocap anchor that bobs with the waves, so the arms can push it a little; with
``water="buoyant"`` it has its weight and floats at the anchor (the wave's surface) by buoyancy,
drag and a weak tether (``wam.sim.water``), so arms under it can carry and lift it. ``Scene``
owns the MuJoCo model and data and exposes what the environment needs: reset the placement, run
the joint controller, read the skeleton curves. It knows nothing of reinforcement learning.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import mujoco
import numpy as np

from wam.sim.baxter import ARM_JOINTS, BAXTER_XML, CURVE_SITES, VELOCITY_LIMITS
from wam.sim.controller import ControllerParams, JointController, SettleReport
from wam.sim.humanoid import (
    CURVE_NAMES,
    CURVE_SEGMENTS,
    HumanoidParams,
    add_humanoid,
    body_keypoints,
    skeleton_curves,
)
from wam.sim.motion import AnchorMotion, Drift, MotionParams
from wam.sim.water import Buoyancy, WaterParams, check_water, waterplane_area

SCENARIOS = ("upright", "horizontal")
LYING_ARM_ABDUCTION = 0.10
"""A lying body rests its arms close along its sides (the floating pose's spread arms would reach
into the robot, and arms held away from the flanks block the robot's arms from passing under the
body near its sides); ``arm_abduction`` of the body parameters is the upright, floating pose."""


@dataclass(frozen=True)
class Placement:
    """Where the humanoid's shoulder centre sits, in the world frame (robot base on the floor).

    ``x``/``y`` are the centre of the randomisation square of side ``square``; ``z`` the height
    of the shoulder centre (upright) or of the body axis (horizontal).
    """

    x: float = 0.55
    y: float = 0.0
    z: float = 1.20
    square: float = 0.40


@dataclass(frozen=True)
class EpisodeCondition:
    """What a randomised episode changes on top of the scene (defaults: nothing).

    Attributes:
        motion: this episode's motion (amplitude, period) instead of the scene's.
        dz: shift of the shoulder height (upright) or body axis (horizontal), metres.
        yaw: rotation of the person about the vertical, rad.
        tilt: ``(roll, pitch)`` of the person, rad, whatever the motion; ``None``: the motion's.
    """

    motion: MotionParams | None = None
    dz: float = 0.0
    yaw: float = 0.0
    tilt: tuple[float, float] | None = None


DEFAULT_PLACEMENTS = {
    "upright": Placement(x=0.65, y=0.0, z=1.15),
    "horizontal": Placement(x=0.55, y=-0.28, z=1.12, square=0.12),
}
"""Upright: see ``wam.envs.scripted``. Horizontal: from a kinematic search over the body-axis
position (x 0.52–0.72, y −0.30–−0.14, z 0.85–1.25 m) for the largest Γ_H of a non-penetrating hold
from below on all three bodies (``wam.envs.scripted.CRADLE_RIGHT``): the body lies 0.39 m
(standard) in front of the torso with its axis 0.21 m below the shoulder pitch joints (s1), so the
elbows pass in front of its near side and the forearms reach under it past its far side; Γ_H
falls by about 0.15 per 3 cm farther away. y puts the shoulders over the right forearm and the
hips over the left one. The square (0.12 m) is the largest at which the arms hanging in the start
pose stay clear of every body's lying arms at all four corners."""


def _humanoid_base_quat(scenario: str) -> np.ndarray:
    """Upright: the humanoid faces +x (back to the robot). Horizontal: lying face up across the
    robot, head towards the robot's right (-y), so the right arm meets the upper body."""
    if scenario == "upright":
        return np.array([1.0, 0.0, 0.0, 0.0])
    return _lying_quat()


def _lying_quat() -> np.ndarray:
    """Rotation taking body x (chest) → world +z, body z (head) → world −y, hence body y
    (the humanoid's left) → world −x, towards the robot."""
    rot = np.array([[0.0, -1.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]])
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, rot.flatten())
    return quat


class Scene:
    """A compiled Baxter + humanoid scene with its controller.

    Args:
        humanoid: body dimensions.
        scenario: ``upright`` or ``horizontal``.
        motion: anchor motion parameters.
        controller: low-level joint controller parameters.
        placement: centre and size of the placement square (defaults per scenario).
        weld_solref: MuJoCo ``solref`` of the anchor weld (time constant, damping ratio): how
            softly the humanoid is held (``water="anchor"``).
        water: ``anchor`` (gravity-compensated, softly welded to the wave) or ``buoyant`` (its
            weight, buoyancy, drag and a weak tether; ``wam.sim.water``).
        water_params: the buoyant model's constants.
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
        water_params: WaterParams | None = None,
    ) -> None:
        check_water(water)
        self.water = water
        if scenario not in SCENARIOS:
            raise ValueError(f"scenario={scenario!r} is not known; allowed: {', '.join(SCENARIOS)}")
        humanoid.validate()
        if scenario == "horizontal":
            humanoid = dataclasses.replace(humanoid, arm_abduction=LYING_ARM_ABDUCTION)
        self.humanoid = humanoid
        self.scenario = scenario
        self.motion_params = motion or MotionParams()
        self.motion_params.validate()
        self.placement = placement or DEFAULT_PLACEMENTS[scenario]
        self.model = self._compile(humanoid, weld_solref)
        self.data = mujoco.MjData(self.model)
        m = self.model
        self.qpos_idx = np.array([m.jnt_qposadr[m.joint(j).id] for j in ARM_JOINTS])
        self.qvel_idx = np.array([m.jnt_dofadr[m.joint(j).id] for j in ARM_JOINTS])
        self.act_idx = np.array([m.actuator(j).id for j in ARM_JOINTS])
        self.lower = m.jnt_range[[m.joint(j).id for j in ARM_JOINTS], 0].copy()
        self.upper = m.jnt_range[[m.joint(j).id for j in ARM_JOINTS], 1].copy()
        self.robot_site_ids = {
            side: np.array([m.site(s).id for s in names]) for side, names in CURVE_SITES.items()
        }
        self.humanoid_body = m.body("humanoid").id
        self.anchor_mocap = m.body_mocapid[m.body("anchor").id]
        free = m.joint("humanoid_free")
        self.h_qpos, self.h_qvel = m.jnt_qposadr[free.id], m.jnt_dofadr[free.id]
        self.body_keypoints = body_keypoints(humanoid)
        curves = skeleton_curves(humanoid)
        self.body_curves = np.stack([curves[name] for name in CURVE_NAMES])
        self.robot_geoms = self._geoms_of_prefixes(("right_", "left_"))
        self.humanoid_geoms = self._geoms_of_prefixes(("humanoid_",))
        self.controller = JointController(
            m, self.data, self.qpos_idx, self.qvel_idx, self.act_idx,
            self.lower, self.upper, VELOCITY_LIMITS, controller or ControllerParams(),
            on_substep=self._drive_anchor,
        )
        self.anchor_motion: AnchorMotion | None = None
        self.buoyancy = None if water == "anchor" else Buoyancy(
            m, self.humanoid_body, waterplane_area(humanoid, scenario, water_params or
                                                   WaterParams()), water_params)
        self.tethered = True
        """Buoyant: whether the weak tether holds the person in the placement region (a
        transport lets go of it, as the anchor mode switches its weld off)."""
        self.in_water = True
        """Buoyant: whether the water acts on the person at all (a person lifted onto a seat
        is out of it)."""

    def _compile(self, humanoid: HumanoidParams,
                 weld_solref: tuple[float, float]) -> mujoco.MjModel:
        return self.build_spec(humanoid, weld_solref).compile()

    def build_spec(self, humanoid: HumanoidParams,
                   weld_solref: tuple[float, float]) -> mujoco.MjSpec:
        """The scene's MjSpec before compilation; subclasses extend it (e.g. transport)."""
        spec = mujoco.MjSpec.from_file(str(BAXTER_XML))
        for key in list(spec.keys):
            spec.delete(key)
        anchor = spec.worldbody.add_body(name="anchor", mocap=True)
        anchor.add_site(name="anchor_site", size=[0.02, 0, 0], rgba=[0.2, 0.8, 0.9, 0.4], group=4)
        person = add_humanoid(spec, humanoid)
        spec.add_exclude(bodyname1="world", bodyname2="humanoid")
        if self.water == "buoyant":
            person.gravcomp = 0.0
            return spec
        weld = spec.add_equality(name="anchor_weld", type=mujoco.mjtEq.mjEQ_WELD,
                                 name1="anchor", name2="humanoid")
        weld.objtype = mujoco.mjtObj.mjOBJ_BODY
        weld.solref = list(weld_solref)
        weld.data[:11] = [0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1]
        return spec

    def _geoms_of_prefixes(self, prefixes: tuple[str, ...]) -> np.ndarray:
        names = [mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_GEOM, i) or ""
                 for i in range(self.model.ngeom)]
        return np.array([i for i, n in enumerate(names) if n.startswith(prefixes)], dtype=int)

    # --- episode set-up -------------------------------------------------------------------
    def reset(self, arm_qpos: np.ndarray, offset_xy: np.ndarray, phase: float,
              condition: EpisodeCondition | None = None) -> None:
        """Put the arms at ``arm_qpos`` (at rest) and the humanoid at the square's centre plus
        ``offset_xy`` with wave phase ``phase``; zero time and velocities. ``condition``
        changes this episode's motion, height, yaw and tilt (``None``: the scene's own)."""
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        self.tethered = self.in_water = True
        p = self.placement
        c = condition or EpisodeCondition()
        base = np.array([p.x + offset_xy[0], p.y + offset_xy[1], p.z + c.dz])
        self.anchor_motion = AnchorMotion(c.motion or self.motion_params, base,
                                          _humanoid_base_quat(self.scenario), phase,
                                          yaw=c.yaw, tilt=c.tilt)
        d.qpos[self.qpos_idx] = arm_qpos
        d.ctrl[self.act_idx] = arm_qpos
        pos = self.anchor_motion.position(0.0)
        d.qpos[self.h_qpos:self.h_qpos + 3] = pos
        d.qpos[self.h_qpos + 3:self.h_qpos + 7] = self.anchor_motion.quat
        d.mocap_pos[self.anchor_mocap] = pos
        d.mocap_quat[self.anchor_mocap] = self.anchor_motion.quat
        mujoco.mj_forward(m, d)

    def drift(self, drift: Drift) -> SettleReport:
        """A current carries the person now: the drift sets in and the scene runs for its
        duration with the arms keeping their joint references (``wam.sim.motion.Drift``)."""
        assert self.anchor_motion is not None
        self.anchor_motion.start_drift(drift, self.data.time)
        report = self.controller.hold(drift.duration)
        mujoco.mj_forward(self.model, self.data)
        return report

    def _drive_anchor(self) -> None:
        """Move the mocap anchor to where the waves put it now; in buoyant water, apply the
        water's wrench for the next control check."""
        assert self.anchor_motion is not None
        d, motion = self.data, self.anchor_motion
        rest = motion.position(d.time)
        d.mocap_pos[self.anchor_mocap] = rest
        if self.buoyancy is not None and not self.in_water:
            d.xfrc_applied[self.humanoid_body] = 0.0
        elif self.buoyancy is not None:
            pos = d.xpos[self.humanoid_body]
            if not self.tethered:
                rest = np.array([pos[0], pos[1], rest[2]])
            d.xfrc_applied[self.humanoid_body] = self.buoyancy.wrench(
                d, rest, motion.velocity(d.time), motion.quat, pos)

    # --- stepping and reading -------------------------------------------------------------
    def move_arms(self, target: np.ndarray) -> SettleReport:
        """Run the joint controller towards ``target`` (clipped to the joint ranges)."""
        report = self.controller.move_to(target)
        mujoco.mj_forward(self.model, self.data)
        return report

    def arm_qpos(self) -> np.ndarray:
        """The 14 arm joint angles, right s0..w2 then left s0..w2."""
        return self.data.qpos[self.qpos_idx].copy()

    def robot_curves(self) -> dict[str, np.ndarray]:
        """Robot skeleton curves ``r_r``, ``r_l``: 8 frame origins each, ``(8, 3)``."""
        return {
            "r_r": self.data.site_xpos[self.robot_site_ids["right"]].copy(),
            "r_l": self.data.site_xpos[self.robot_site_ids["left"]].copy(),
        }

    def humanoid_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """World position and rotation matrix of the humanoid body frame."""
        b = self.humanoid_body
        return self.data.xpos[b].copy(), self.data.xmat[b].reshape(3, 3).copy()

    def humanoid_keypoints(self) -> dict[str, np.ndarray]:
        """The humanoid's skeleton keypoints in the world frame (what a perception system
        would report)."""
        pos, rot = self.humanoid_pose()
        return {k: v @ rot.T + pos for k, v in self.body_keypoints.items()}

    def humanoid_curves(self) -> dict[str, np.ndarray]:
        """Humanoid skeleton curves in the world, ``(11, 3)`` each, keyed by curve name."""
        pos, rot = self.humanoid_pose()
        world = self.body_curves @ rot.T + pos
        return dict(zip(CURVE_NAMES, world, strict=True))

    def contact_summary(self) -> dict[str, float]:
        """Number of robot–humanoid contacts and their total normal force (N)."""
        d = self.data
        n, total = 0, 0.0
        force = np.zeros(6)
        robot, human = set(self.robot_geoms.tolist()), set(self.humanoid_geoms.tolist())
        for i in range(d.ncon):
            c = d.contact[i]
            g1, g2 = int(c.geom1), int(c.geom2)
            if (g1 in robot and g2 in human) or (g2 in robot and g1 in human):
                mujoco.mj_contactForce(self.model, d, i, force)
                n += 1
                total += abs(force[0])
        return {"contacts": float(n), "contact_force": total}

    def is_finite(self) -> bool:
        """False when the simulation has blown up (NaN/Inf or absurd velocities)."""
        d = self.data
        return bool(np.isfinite(d.qpos).all() and np.isfinite(d.qvel).all()
                    and np.abs(d.qvel).max(initial=0.0) < 1e3)


__all__ = ["Scene", "Placement", "EpisodeCondition", "SCENARIOS", "DEFAULT_PLACEMENTS",
           "CURVE_SEGMENTS"]
