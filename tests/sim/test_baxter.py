"""Tests of the home-written Baxter MJCF against the Baxter fact sheet.

Reference numbers below are copied from ``baxter_kinematics.md`` (the section is
cited next to each table); the tests never read that file.
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import mujoco
import numpy as np
import pytest

from wam.sim import baxter
from wam.sim.baxter import (
    ARM_JOINTS,
    BAXTER_XML,
    CURVE_SITES,
    EFFORT_LIMITS,
    JOINT_LOWER,
    JOINT_UPPER,
    POSES,
    VELOCITY_LIMITS,
)

# baxter_kinematics.md §2a: joint ranges (same for both arms), order s0..w2.
RANGES = np.array(
    [
        [-1.70168, 1.70168],
        [-2.147, 1.047],
        [-3.05418, 3.05418],
        [-0.05, 2.618],
        [-3.059, 3.059],
        [-1.5708, 2.094],
        [-3.059, 3.059],
    ]
)
# baxter_kinematics.md §2a: efforts of the URDF HEAD (U) and velocities (U).
EFFORTS = np.array([50.0, 100.0, 50.0, 50.0, 15.0, 15.0, 15.0])
VELOCITIES = np.array([1.5, 1.5, 1.5, 1.5, 4.0, 4.0, 4.0])
# Task brief: position gains s0..w2.
KP = np.array([1000.0, 3000.0, 1000.0, 1500.0, 300.0, 300.0, 100.0])

# baxter_kinematics.md §7: curve points at q = 0, right arm, torso frame.
CURVE_ZERO_RIGHT = np.array(
    [
        [0.06403, -0.25903, 0.12963],
        [0.11282, -0.30782, 0.39998],
        [0.18494, -0.37994, 0.39998],
        [0.37050, -0.56550, 0.33098],
        [0.44375, -0.63875, 0.33098],
        [0.63516, -0.83017, 0.32098],
        [0.71717, -0.91217, 0.32098],
        [0.79746, -0.99246, 0.32098],
    ]
)
# baxter_kinematics.md §7: segment lengths.
SEGMENTS = np.array([0.27902, 0.102, 0.27134, 0.10359, 0.27088, 0.11598, 0.11355])

# baxter_kinematics.md §4: reference poses, (right, left), order s0..w2.
UNTUCK_RIGHT = [0.08, -1.0, 1.19, 1.94, -0.67, 1.03, 0.50]
UNTUCK_LEFT = [-0.08, -1.0, -1.19, 1.94, 0.67, 1.03, -0.50]
SPAWN_RIGHT = [-0.272659, 1.04701, -0.00123203, 0.49262, -0.0806423, -0.0620532, 0.0265941]
SPAWN_LEFT = [0.192483, 1.047, 0.000806359, 0.491094, -0.178079, -0.0610333, -0.0124707]
# baxter_kinematics.md §4: hand-flange positions, torso frame, (right, left).
FLANGE = {
    "zero": ([0.79746, -0.99246, 0.32098], [0.79746, 0.99246, 0.32098]),
    "untuck": ([0.57123, -0.18079, 0.27115], [0.57123, 0.18079, 0.27115]),
    "spawn": ([0.16919, -0.44602, -0.55305], [0.18345, 0.43804, -0.55303]),
}
# baxter_kinematics.md §3: arms straight ahead, flanges at (1.1013, -/+0.259, 0.321).
FLANGE_AHEAD = ([1.1013, -0.259, 0.321], [1.1013, 0.259, 0.321])

FK_TOL = 1e-4


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    """The compiled stand-alone Baxter model."""
    return baxter.load_model()


def _sites_torso(model: mujoco.MjModel, q: np.ndarray, side: str) -> np.ndarray:
    """Curve-site positions (8, 3) of one arm in the torso frame at joint pose q."""
    data = mujoco.MjData(model)
    data.qpos[baxter.qpos_indices(model)] = q
    mujoco.mj_kinematics(model, data)
    torso = data.body(baxter.TORSO_BODY)
    rel = np.array([data.site(name).xpos for name in CURVE_SITES[side]]) - torso.xpos
    return rel @ torso.xmat.reshape(3, 3)


def test_loads_with_named_hinges(model: mujoco.MjModel) -> None:
    assert BAXTER_XML.is_file()
    assert model.njnt == 14 and model.nq == 14 and model.nu == 14
    names = tuple(model.joint(i).name for i in range(model.njnt))
    assert names == ARM_JOINTS
    assert ARM_JOINTS[0] == "right_s0" and ARM_JOINTS[7] == "left_s0"
    assert np.all(model.jnt_type == mujoco.mjtJoint.mjJNT_HINGE)
    np.testing.assert_array_equal(baxter.qpos_indices(model), np.arange(14))
    np.testing.assert_array_equal(baxter.dof_indices(model), np.arange(14))


def test_joint_ranges_in_radians(model: mujoco.MjModel) -> None:
    lower, upper = baxter.joint_limits(model)
    for arm in range(2):
        sl = slice(7 * arm, 7 * arm + 7)
        np.testing.assert_allclose(lower[sl], RANGES[:, 0], atol=1e-9)
        np.testing.assert_allclose(upper[sl], RANGES[:, 1], atol=1e-9)
    assert np.all(model.jnt_limited == 1)
    np.testing.assert_allclose(JOINT_LOWER, lower, atol=1e-12)
    np.testing.assert_allclose(JOINT_UPPER, upper, atol=1e-12)
    assert upper[ARM_JOINTS.index("right_s1")] == pytest.approx(1.047)


def test_joint_dynamics_and_gravcomp(model: mujoco.MjModel) -> None:
    np.testing.assert_allclose(model.dof_damping, 0.7)
    np.testing.assert_allclose(model.dof_armature, 0.01)
    assert model.opt.timestep == pytest.approx(0.004)
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    for side in baxter.SIDES:
        for link in baxter.ARM_LINKS:
            assert model.body_gravcomp[model.body(f"{side}_{link}").id] == 1.0
    # baxter_kinematics.md §2c: link masses (their sum is 19.71082 kg per arm).
    assert model.body("right_upper_shoulder").mass[0] == pytest.approx(5.70044)
    arm_mass = sum(model.body(f"right_{link}").mass[0] for link in baxter.ARM_LINKS)
    assert arm_mass == pytest.approx(19.71082, abs=1e-4)


def test_actuators(model: mujoco.MjModel) -> None:
    ids = baxter.actuator_ids(model)
    np.testing.assert_array_equal(ids, np.arange(14))
    for name in ARM_JOINTS:
        act = model.actuator(name)
        assert act.trntype[0] == mujoco.mjtTrn.mjTRN_JOINT
        assert model.joint(act.trnid[0]).name == name
    kp = np.tile(KP, 2)
    np.testing.assert_allclose(model.actuator_gainprm[:, 0], kp)
    np.testing.assert_allclose(model.actuator_biasprm[:, 1], -kp)
    assert np.all(model.actuator_biasprm[:, 2] < 0), "dampratio should give kv > 0"
    np.testing.assert_allclose(model.actuator_forcerange[:, 1], np.tile(EFFORTS, 2))
    np.testing.assert_allclose(model.actuator_forcerange[:, 0], -np.tile(EFFORTS, 2))
    assert np.all(model.actuator_forcelimited == 1)
    np.testing.assert_allclose(model.actuator_ctrlrange, np.tile(RANGES, (2, 1)))
    assert np.all(model.actuator_ctrllimited == 1)
    np.testing.assert_allclose(EFFORT_LIMITS, model.actuator_forcerange[:, 1])
    np.testing.assert_allclose(VELOCITY_LIMITS, np.tile(VELOCITIES, 2))
    np.testing.assert_allclose(baxter.POSITION_GAINS, kp)


def test_fk_zero_pose_curve_sites(model: mujoco.MjModel) -> None:
    right = _sites_torso(model, np.zeros(14), "right")
    left = _sites_torso(model, np.zeros(14), "left")
    assert np.abs(right - CURVE_ZERO_RIGHT).max() <= FK_TOL
    assert np.abs(left - CURVE_ZERO_RIGHT * [1.0, -1.0, 1.0]).max() <= FK_TOL
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    np.testing.assert_allclose(data.body("base").xpos, [0.0, 0.0, 0.93])


def test_segment_lengths(model: mujoco.MjModel) -> None:
    rng = np.random.default_rng(0)
    for q in (np.zeros(14), rng.uniform(JOINT_LOWER, JOINT_UPPER)):
        for side in baxter.SIDES:
            pts = _sites_torso(model, q, side)
            lengths = np.linalg.norm(np.diff(pts, axis=0), axis=1)
            np.testing.assert_allclose(lengths, SEGMENTS, atol=FK_TOL)
    assert SEGMENTS.sum() == pytest.approx(1.2564, abs=1e-4)


@pytest.mark.parametrize("pose", ["zero", "untuck", "spawn"])
def test_fk_hand_flange(model: mujoco.MjModel, pose: str) -> None:
    q = POSES[pose]
    for side, expected in zip(baxter.SIDES, FLANGE[pose], strict=True):
        flange = _sites_torso(model, q, side)[7]
        assert np.abs(flange - expected).max() <= FK_TOL, (side, flange, expected)


def test_fk_arms_ahead(model: mujoco.MjModel) -> None:
    for side, expected in zip(baxter.SIDES, FLANGE_AHEAD, strict=True):
        flange = _sites_torso(model, POSES["ahead"], side)[7]
        assert np.abs(flange - expected).max() <= 6e-4


def test_hand_frame_points_out_of_flange(model: mujoco.MjModel) -> None:
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    for side, sign in (("right", -1.0), ("left", 1.0)):
        hand = data.body(f"{side}_hand").xmat.reshape(3, 3)
        along_arm = np.array([np.cos(0.7854), sign * np.sin(0.7854), 0.0])
        np.testing.assert_allclose(hand[:, 2], along_arm, atol=1e-6)
        np.testing.assert_allclose(hand[:, 0], [0.0, 0.0, -1.0], atol=1e-6)


def test_poses_match_fact_sheet() -> None:
    np.testing.assert_allclose(POSES["untuck"], np.r_[UNTUCK_RIGHT, UNTUCK_LEFT])
    spawn = np.clip(np.r_[SPAWN_RIGHT, SPAWN_LEFT], JOINT_LOWER, JOINT_UPPER)
    np.testing.assert_allclose(POSES["spawn"], spawn)
    np.testing.assert_allclose(POSES["ahead"], np.r_[0.7854, [0.0] * 6, -0.7854, [0.0] * 6])
    np.testing.assert_allclose(POSES["zero"], 0.0)
    for q in POSES.values():
        assert q.shape == (14,)
        assert np.all(q >= JOINT_LOWER) and np.all(q <= JOINT_UPPER)


@pytest.mark.parametrize("key", ["spawn", "untuck"])
def test_keyframes(model: mujoco.MjModel, key: str) -> None:
    np.testing.assert_allclose(model.key(key).qpos, POSES[key])
    np.testing.assert_allclose(model.key(key).ctrl, POSES[key])


def test_mirror_rule(model: mujoco.MjModel) -> None:
    rng = np.random.default_rng(1)
    for _ in range(25):
        right = rng.uniform(JOINT_LOWER[:7], JOINT_UPPER[:7])
        q = np.r_[right, baxter.mirror_arm(right)]
        assert np.all(q >= JOINT_LOWER) and np.all(q <= JOINT_UPPER)
        r = _sites_torso(model, q, "right")
        left = _sites_torso(model, q, "left")
        assert np.abs(left - r * [1.0, -1.0, 1.0]).max() <= 1e-9
    np.testing.assert_allclose(POSES["untuck"][7:], baxter.mirror_arm(POSES["untuck"][:7]))


def _robot_contacts(model: mujoco.MjModel, data: mujoco.MjData) -> list[tuple[str, str]]:
    """Contacts between robot geoms (floor contacts excluded)."""
    floor = model.geom("floor").id
    return [
        (model.geom(c.geom1).name, model.geom(c.geom2).name)
        for c in data.contact[: data.ncon]
        if floor not in (c.geom1, c.geom2)
    ]


@pytest.mark.parametrize("pose", ["zero", "untuck", "spawn", "ahead"])
def test_no_self_contact(model: mujoco.MjModel, pose: str) -> None:
    data = mujoco.MjData(model)
    data.qpos[:] = POSES[pose]
    mujoco.mj_forward(model, data)
    assert _robot_contacts(model, data) == []


def test_self_contact_detected_when_arms_cross(model: mujoco.MjModel) -> None:
    """Left-right arm collisions stay on: both arms swung inwards overlap."""
    data = mujoco.MjData(model)
    data.qpos[:] = np.r_[1.7, [0.0] * 6, -1.7, [0.0] * 6]
    mujoco.mj_forward(model, data)
    pairs = _robot_contacts(model, data)
    sides = [{a.split("_")[0], b.split("_")[0]} for a, b in pairs]
    assert {"right", "left"} in sides, pairs


def _simulate(
    model: mujoco.MjModel, target: np.ndarray, seconds: float
) -> tuple[mujoco.MjData, float]:
    """From the spawn keyframe, hold ctrl = target; return (data, max |q - target|)."""
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("spawn").id)
    data.ctrl[:] = target
    worst = 0.0
    for _ in range(round(seconds / model.opt.timestep)):
        mujoco.mj_step(model, data)
        worst = max(worst, float(np.abs(data.qpos - target).max()))
    return data, worst


def test_step_response_spawn_to_untuck(model: mujoco.MjModel) -> None:
    data, _ = _simulate(model, POSES["untuck"], 2.0)
    assert np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))
    assert np.abs(data.qpos - POSES["untuck"]).max() <= 0.03
    assert np.abs(data.qvel).max() < 0.1


def test_gravity_compensated_hold(model: mujoco.MjModel) -> None:
    data, worst = _simulate(model, POSES["spawn"], 2.0)
    assert np.all(np.isfinite(data.qpos))
    assert worst <= 0.02


_RENDER_SCRIPT = textwrap.dedent(
    """
    import os, sys
    os.environ["MUJOCO_GL"] = "egl"
    import mujoco
    import numpy as np
    xml, key, png = sys.argv[1:4]
    try:
        model = mujoco.MjModel.from_xml_path(xml)
        renderer = mujoco.Renderer(model, 240, 320)
    except Exception as exc:
        print(f"NO_GL: {type(exc).__name__}: {exc}")
        sys.exit(77)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(key).id)
    mujoco.mj_forward(model, data)
    renderer.update_scene(data, camera="front")
    img = renderer.render()
    renderer.close()
    assert img.shape == (240, 320, 3), img.shape
    assert (img != img[0, 0]).any(axis=-1).any(), "image is one colour"
    assert img.reshape(-1, 3).std(axis=0).max() > 5.0, "image has almost no contrast"
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("SAVED: none (no matplotlib)")
    else:
        plt.imsave(png, img)
        print(f"SAVED: {png}")
    """
)


def test_render_front_camera() -> None:
    env = dict(os.environ, MUJOCO_GL="egl")
    png = Path("/tmp/baxter_front.png")
    proc = subprocess.run(
        [sys.executable, "-c", _RENDER_SCRIPT, str(BAXTER_XML), "untuck", str(png)],
        capture_output=True,
        text=True,
        env=env,
        timeout=60,
    )
    if proc.returncode == 77:
        pytest.skip(f"no OpenGL (EGL) rendering available: {proc.stdout.strip()}")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "SAVED:" in proc.stdout
