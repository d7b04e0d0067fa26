"""The buoyant water model: its forces, its equilibrium and what it does to a scene."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wam import calibrate
from wam.calibrate import cradled_scene
from wam.sim.baxter import POSES
from wam.sim.humanoid import PRESETS, make_params
from wam.sim.motion import Drift, MotionParams
from wam.sim.scene import SCENARIOS, Scene
from wam.sim.transport_moves import arm_load, cradle_result, lift, release
from wam.sim.transport_scene import TransportScene
from wam.sim.water import GRAVITY, WATER_MODES, WaterParams, check_water, waterplane_area


def buoyant_scene(scenario: str = "horizontal", body: str = "standard",
                  motion: str = "still") -> Scene:
    scene = Scene(make_params(body), scenario, MotionParams(name=motion), water="buoyant")
    scene.reset(POSES["spawn"], np.zeros(2), 0.0)
    return scene


def test_water_modes_are_checked() -> None:
    for mode in WATER_MODES:
        check_water(mode)
    with pytest.raises(ValueError, match=r"env.water='sea' is not known; allowed: anchor, buoyant"):
        check_water("sea")
    with pytest.raises(ValueError, match="env.water"):
        Scene(PRESETS["standard"], water="sea")


def test_waterplane_area_lying_is_the_filled_rectangle_upright_the_torso_ellipse() -> None:
    p, w = PRESETS["standard"], WaterParams()
    assert waterplane_area(p, "horizontal", w) == pytest.approx(0.75 * 1.75 * 0.32)
    assert waterplane_area(p, "upright", w) == pytest.approx(math.pi / 4 * 0.32 * 0.22)
    # the orders of magnitude: ≈ 5 kN/m lying, far less upright
    assert 3000 < 1000 * GRAVITY * waterplane_area(p, "horizontal", w) < 6000
    assert 1000 * GRAVITY * waterplane_area(p, "upright", w) < 1000


@settings(max_examples=40, deadline=None)
@given(rise=st.floats(-0.5, 0.5))
def test_buoyancy_is_the_displaced_volume(rise: float) -> None:
    b = buoyant_scene().buoyancy
    assert b is not None
    weight = b.mass * GRAVITY
    f = b.buoyancy(rise)
    assert 0.0 <= f <= (1 + WaterParams().reserve) * weight + 1e-9
    if rise >= b.s_eq:       # out of the water: nothing carries the person
        assert f == 0.0
    elif rise <= b.s_eq - b.depth:   # fully submerged: the most the water can carry
        assert f == pytest.approx((1 + WaterParams().reserve) * weight)
    else:                    # in between: ρ g A per metre of rise, the weight at rest
        assert f == pytest.approx(weight - b.k_heave * rise)
    assert b.buoyancy(0.0) == pytest.approx(weight)


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_a_still_body_floats_at_its_placement(scenario: str) -> None:
    scene = buoyant_scene(scenario)
    start = scene.humanoid_pose()[0]
    scene.controller.hold(3.0)
    pos, rot = scene.humanoid_pose()
    np.testing.assert_allclose(pos, start, atol=0.01)
    assert scene.model.body_gravcomp[scene.humanoid_body] == 0.0  # it has its weight
    assert not np.any(scene.model.eq_active0)                      # and no weld


def test_the_body_bobs_with_the_waves() -> None:
    scene = buoyant_scene(motion="waves")
    rises = []
    for _ in range(40):
        scene.controller.hold(0.1)
        rises.append(scene.humanoid_pose()[0][2] - scene.anchor_motion.base_pos[2])
    assert max(rises) > 0.1 and min(rises) < -0.1    # ±12.5 cm waves, followed


def test_out_of_the_water_the_body_falls_freely() -> None:
    scene = buoyant_scene()
    d, b = scene.data, scene.buoyancy
    assert b is not None
    d.qpos[scene.h_qpos + 2] += b.s_eq + 0.3       # lifted clear of the surface
    mujoco.mj_forward(scene.model, d)
    scene.controller.hold(0.1)
    vz = d.qvel[scene.h_qvel + 2]
    assert vz == pytest.approx(-GRAVITY * 0.1, rel=0.15)   # only the drag's few percent


def test_pushing_the_body_under_costs_only_the_reserve() -> None:
    scene = buoyant_scene()
    b = scene.buoyancy
    assert b is not None
    assert b.buoyancy(-0.2) - b.buoyancy(0.0) == pytest.approx(
        WaterParams().reserve * b.mass * GRAVITY)


@pytest.mark.parametrize("water", WATER_MODES)
def test_a_drift_carries_the_person_in_both_modes(water: str) -> None:
    scene = Scene(PRESETS["standard"], "upright", MotionParams(name="still"), water=water)
    scene.reset(POSES["spawn"], np.zeros(2), 0.0)
    start = scene.humanoid_pose()[0]
    scene.drift(Drift(step=0, dx=0.12, dy=-0.05, duration=1.0))
    scene.controller.hold(4.0)
    moved = scene.humanoid_pose()[0] - start
    np.testing.assert_allclose(moved[:2], [0.12, -0.05], atol=0.02)


def test_without_the_tether_nothing_pulls_the_person_back() -> None:
    scene = buoyant_scene()
    scene.tethered = False
    d = scene.data
    d.qvel[scene.h_qvel] = 0.3          # pushed away from the robot
    scene.controller.hold(2.0)
    x_free = scene.humanoid_pose()[0][0]
    scene = buoyant_scene()
    scene.data.qvel[scene.h_qvel] = 0.3
    scene.controller.hold(2.0)
    x_tethered = scene.humanoid_pose()[0][0]
    assert x_free - scene.anchor_motion.base_pos[0] > 0.1
    assert x_tethered < x_free - 0.03


def test_the_attitude_returns_to_the_scenario_pose() -> None:
    scene = buoyant_scene()
    d = scene.data
    d.qvel[scene.h_qvel + 3] = 1.0       # a roll kick
    scene.controller.hold(6.0)
    _, rot = scene.humanoid_pose()
    q = np.empty(4)
    mujoco.mju_mat2Quat(q, rot.flatten())
    err = np.empty(3)
    mujoco.mju_subQuat(err, q, scene.anchor_motion.quat)
    assert np.linalg.norm(err) < 0.05


def test_a_cradle_lift_raises_the_person_out_of_the_water() -> None:
    scene = cradled_scene()
    assert scene.weld is None
    before = arm_load(scene)
    release(scene, freeze_arms=True)
    assert not scene.tethered and scene.in_water
    trace = lift(scene, height=0.15)
    result = cradle_result(trace)
    share, torque = arm_load(scene)
    assert result.robot_displacement == pytest.approx(0.15, abs=0.01)
    assert result.humanoid_displacement > 0.03       # the arms took it up with them
    assert share > before[0] + 0.2                   # and carry more of the weight than before
    assert 0.0 <= share <= 1.0 and 0.0 <= torque <= 1.0 + 1e-6


def test_a_cradle_lift_needs_buoyant_water() -> None:
    with pytest.raises(ValueError, match="needs env.water=buoyant"):
        TransportScene(PRESETS["standard"], "horizontal", water="anchor", task="cradle")


def test_a_lift_onto_the_seat_takes_the_person_out_of_buoyant_water() -> None:
    scene = TransportScene(PRESETS["standard"], "upright", MotionParams(name="still"),
                           water="buoyant", task="lift")
    scene.reset(POSES["spawn"], np.zeros(2), 0.0)
    release(scene)
    assert not scene.in_water
    scene.controller.hold(0.2)
    assert not np.any(scene.data.xfrc_applied[scene.humanoid_body])
    scene.reset(POSES["spawn"], np.zeros(2), 0.0)     # a new episode is in the water again
    assert scene.in_water and scene.tethered
    assert scene.model.body_gravcomp[scene.humanoid_body] == 0.0


def test_the_cradle_lift_profile(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(calibrate, "PRESETS", {"stout": PRESETS["stout"]})
    monkeypatch.setattr(calibrate, "LIFT_HEIGHTS", (0.15,))
    profile = calibrate.cradle_lift_profile()
    row = profile["stout"]
    assert set(row) == {"arm_share_before", "0.15"}
    assert row["arm_share_before"] < 0.1               # floating: the water carries the person
    lift_row = row["0.15"]
    assert lift_row["rise"] > 0.05 and lift_row["arm_share"] > 0.3
    assert lift_row["held"] == (lift_row["rise"] >= 0.10)
    assert 0.0 <= lift_row["torque_share"] <= 1.0 + 1e-6
