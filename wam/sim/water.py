"""How the water holds the person: a soft weld to the wave (``anchor``) or buoyancy (``buoyant``).

``anchor`` (the paper reproduction's model): the person is gravity-compensated and welded softly
(MuJoCo weld, time constant 0.08 s) to a mocap anchor that follows the waves, so the water can
push with any force it takes to keep the person on the wave. A hold from below cannot follow: a
rising body lifts off the arms, a sinking one pushes them down as hard as the weld needs.

``buoyant``: the person has their weight and floats. Each control check (every
``substeps_per_check`` physics steps, 20 ms) a wrench is applied at the body's centre of mass:

- **Buoyancy** from the displaced volume of a prism of water-plane area ``A`` and height ``H``
  (``area`` below): submerged depth ``s = clip(s_eq + z_surface − z, 0, H)``, force
  ``ρ g A s``. ``s_eq = m / (ρ A)`` is the equilibrium depth, where buoyancy carries the weight;
  ``H = (1 + reserve) s_eq`` makes the fully submerged body ``reserve`` more buoyant than its
  weight (a person floating with air in the lungs; below the surface the force stops growing,
  above it falls by ``ρ g A`` per metre — ≈ 5 kN/m lying, ≈ 0.6 kN/m upright — and is zero
  out of the water, where whatever holds the person carries their whole weight).
- **Drag**, linear in the velocity relative to the water (the wave's vertical motion and the
  drift's current): heave damping at ``heave_damping`` of critical for the linearised buoyancy,
  horizontal drag and a weak **tether** (a spring of natural period ``tether_period``) that keep
  the person in the placement region, as a swimmer treading water or a lifeguard's line would.
- Drag and attitude torques scale with the submerged share ``s / H`` (none out of the water).
- **Attitude**: a restoring torque towards the scenario's pose (upright, or lying face up) with
  natural periods ``roll_period`` (roll/pitch: the metacentric stability of a floating body) and
  ``yaw_period`` (yaw: weak), damped at ``rotation_damping`` of critical.

The wave is the moving surface: ``z_surface`` is the anchor's height (``wam.sim.motion``), so a
still body rests at the placement height, and the drift moves the tether point and the water.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from wam.sim.humanoid import HumanoidParams

WATER_MODES = ("anchor", "buoyant")
GRAVITY = 9.81
"""m/s²."""


@dataclass(frozen=True)
class WaterParams:
    """Constants of the buoyant model (SI units).

    Attributes:
        density: water, kg/m³ (fresh water 1000; sea water 1025).
        reserve: buoyancy of the fully submerged body beyond its weight, fraction (a human body
            with inflated lungs is ≈ 2 % lighter than the water it displaces).
        lying_area_fill: fraction of the height × torso-width rectangle that a lying body's
            water-plane covers (legs, neck and head are narrower than the torso).
        heave_damping: vertical drag as a fraction of critical damping of the linearised
            buoyancy spring (a floating body's heave is underdamped).
        tether_period: natural period of the horizontal tether, s (weak: the arms can push the
            person around; the person stays in the placement region).
        horizontal_damping: horizontal drag as a fraction of critical damping of the tether.
        roll_period: natural period of roll and pitch about the scenario pose, s.
        yaw_period: natural period of yaw, s.
        rotation_damping: rotational drag as a fraction of critical.

    Sources: ``density`` is fresh water (998 kg/m³ at 20 °C, rounded); ``reserve`` the human
    body's mean density with inflated lungs, ≈ 0.98 of the water's (why a relaxed swimmer floats
    with the face just out); the lying water-plane follows from the humanoid's own dimensions.
    The periods and damping ratios are modelling choices, not measurements: slow enough that the
    arms, not the water, dominate a hold (the tether, 0.17 kN/m, is 24× softer than a lying
    body's buoyancy spring), and damped so a released person settles within a wave period.
    """

    density: float = 1000.0
    reserve: float = 0.02
    lying_area_fill: float = 0.75
    heave_damping: float = 0.5
    tether_period: float = 4.0
    horizontal_damping: float = 0.7
    roll_period: float = 2.0
    yaw_period: float = 6.0
    rotation_damping: float = 0.7


def waterplane_area(body: HumanoidParams, scenario: str, params: WaterParams) -> float:
    """Water-plane area (m²): the torso's elliptical cross-section for an upright person, the
    filled height × torso-width rectangle for a lying one."""
    if scenario == "upright":
        return math.pi / 4 * body.torso_width * body.torso_depth
    return params.lying_area_fill * body.height * body.torso_width


def check_water(mode: str) -> None:
    """Check a water model's name.

    Raises:
        ValueError: one line naming ``mode`` and the allowed ones.
    """
    if mode not in WATER_MODES:
        raise ValueError(f"env.water={mode!r} is not known; allowed: {', '.join(WATER_MODES)}")


class Buoyancy:
    """The buoyant model's wrench on one body (see the module docstring).

    Args:
        model: the compiled scene (the body must have its weight: ``gravcomp = 0``).
        body_id: the floating person's body.
        area: water-plane area, m² (``waterplane_area``).
        params: the model's constants.

    Attributes:
        mass: the person's mass, kg; ``s_eq`` the equilibrium depth and ``depth`` the prism's
            height, m; ``k_heave`` the linearised buoyancy, N/m; ``k_tether``, ``k_roll``,
            ``k_yaw`` and the ``c_*`` the springs and dampers the periods and damping ratios
            of ``WaterParams`` give for this body.
    """

    def __init__(self, model: mujoco.MjModel, body_id: int, area: float,
                 params: WaterParams | None = None) -> None:
        p = params or WaterParams()
        self.model, self.body_id, self.params = model, body_id, p
        self.mass = float(model.body_subtreemass[body_id])
        inertia = model.body_inertia[body_id]
        self.area = float(area)
        self.k_heave = p.density * GRAVITY * self.area
        self.s_eq = self.mass / (p.density * self.area)
        self.depth = (1.0 + p.reserve) * self.s_eq
        self.c_heave = 2 * p.heave_damping * math.sqrt(self.k_heave * self.mass)
        w_tether = 2 * math.pi / p.tether_period
        self.k_tether = self.mass * w_tether ** 2
        self.c_tether = 2 * p.horizontal_damping * self.mass * w_tether
        i_rot = float(np.mean(inertia))
        w_roll, w_yaw = 2 * math.pi / p.roll_period, 2 * math.pi / p.yaw_period
        self.k_roll, self.k_yaw = i_rot * w_roll ** 2, i_rot * w_yaw ** 2
        self.c_roll = 2 * p.rotation_damping * i_rot * w_roll
        self.c_yaw = 2 * p.rotation_damping * i_rot * w_yaw
        self._vel = np.zeros(6)
        self._quat = np.zeros(4)
        self._err = np.zeros(3)

    def buoyancy(self, rise: float) -> float:
        """Buoyant force (N) when the reference point is ``rise`` metres above its rest height
        on the surface."""
        s = min(max(self.s_eq - rise, 0.0), self.depth)
        return self.params.density * GRAVITY * self.area * s

    def wrench(self, data: mujoco.MjData, rest_pos: np.ndarray, water_vel: np.ndarray,
               rest_quat: np.ndarray, origin_pos: np.ndarray) -> np.ndarray:
        """The force and torque (world frame, at the centre of mass) the water applies now.

        Args:
            data: the simulation state.
            rest_pos: where the body's frame origin rests on the water now (the anchor).
            water_vel: the water's velocity there (wave and current), m/s.
            rest_quat: the body orientation the water turns it towards (w, x, y, z).
            origin_pos: the body's frame origin now (world).
        """
        b = self.body_id
        mujoco.mj_objectVelocity(self.model, data, mujoco.mjtObj.mjOBJ_BODY, b, self._vel, 0)
        omega, lin = self._vel[:3], self._vel[3:]
        rel = lin - water_vel
        off = origin_pos - rest_pos
        lift = self.buoyancy(float(off[2]))
        wet = lift / (self.params.density * GRAVITY * self.area * self.depth)
        force = np.empty(3)
        force[:2] = -self.k_tether * off[:2] - wet * self.c_tether * rel[:2]
        force[2] = lift - wet * self.c_heave * rel[2]
        mujoco.mju_negQuat(self._quat, data.xquat[b])
        q = np.empty(4)
        mujoco.mju_mulQuat(q, rest_quat, self._quat)
        mujoco.mju_quat2Vel(self._err, q, 1.0)
        torque = np.empty(3)
        torque[:2] = wet * (self.k_roll * self._err[:2] - self.c_roll * omega[:2])
        torque[2] = wet * (self.k_yaw * self._err[2] - self.c_yaw * omega[2])
        return np.concatenate([force, torque])
