"""``wam.deploy``: the controller reproduces the training pipeline and rejects bad inputs."""

from __future__ import annotations

import io
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest
from omegaconf import OmegaConf
from sb3_contrib import RecurrentPPO

from wam.agents.factory import env_kwargs
from wam.config import validate
from wam.deploy import BASE_OFFSET, HoldingController, estimate_neck
from wam.deploy.__main__ import main, serve
from wam.envs.holding import HoldingEnv
from wam.sim.baxter import ARM_JOINTS, TORSO_HEIGHT
from wam.sim.controller import SettleReport
from wam.sim.humanoid import KEYPOINTS

TRAIN = ["train=smoke", "train.episodes=4", "train.eval_episodes=0",
         "train.final_eval_episodes=2", "algo.vec_env=dummy", "algo.n_envs=2",
         "algo.batch_size=40"]
RUNS = {"wl": "t/upright-standard-wl-sigma0.0", "w": "t/upright-standard-w-sigma0.0",
        "pos": "t/upright-standard-pos-sigma0.0", "horizontal": "t/horizontal-standard-w-sigma0.0",
        "wl-episode-graph": "e/upright-standard-wl-sigma0.0",
        "wl-absolute": "a/upright-standard-wl-sigma0.0"}
"""The readable part of each run's config folder (the rest is its config's hash)."""


@pytest.fixture(scope="session")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """Tiny trained runs (four training processes in parallel): upright wl/w/pos, horizontal
    w, upright wl with the episode-long Laplacian graph, and upright wl with absolute
    actions."""
    root = tmp_path_factory.mktemp("runs")
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    commands = [
        ["-m", f"runs_root={root}", "experiment=t", *TRAIN, "obs=wl,w,pos"],
        [f"runs_root={root}", "experiment=t", *TRAIN, "scenario=horizontal", "obs=w"],
        [f"runs_root={root}", "experiment=e", *TRAIN, "env.laplacian_graph=episode"],
        [f"runs_root={root}", "experiment=a", *TRAIN, "env.action=absolute"],
    ]
    procs = [subprocess.Popen([sys.executable, "-m", "wam.run", *cmd],
                              cwd=root, env=env, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True) for cmd in commands]
    for proc in procs:
        out, _ = proc.communicate(timeout=300)
        assert proc.returncode == 0, out
    dirs = {k: next(root.glob(f"{name}-*/seed=0")) for k, name in RUNS.items()}
    for d in dirs.values():
        assert (d / "final_model.zip").is_file() and (d / "config.yaml").is_file()
    return dirs


@pytest.fixture(scope="session")
def controller(runs: dict[str, Path]) -> HoldingController:
    return HoldingController.load(runs["wl"])


def _sim_inputs(env: HoldingEnv) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """What a real system would measure: joint angles and keypoints in the base frame."""
    scene = env.unwrapped.scene
    skeleton = {k: v - np.array([0.0, 0.0, TORSO_HEIGHT])
                for k, v in scene.humanoid_keypoints().items()}
    return scene.arm_qpos(), skeleton


def _fresh_kinematics(env: HoldingEnv) -> None:
    """Make the env observe the kinematics of its current qpos after each move.

    ``JointController.move_to`` ends on ``mj_step``, so ``site_xpos`` lags ``qpos`` by one
    physics step (~1e-4 m) and ``scene.robot_curves()`` is not exactly FK of
    ``scene.arm_qpos()``. ``mj_forward`` fixes the read-out without changing the dynamics.
    """
    scene = env.unwrapped.scene
    move = scene.move_arms

    def move_and_forward(target: np.ndarray) -> SettleReport:
        report = move(target)
        mujoco.mj_forward(scene.model, scene.data)
        return report

    scene.move_arms = move_and_forward


@pytest.fixture
def inputs() -> tuple[dict[str, float], dict[str, list[float]]]:
    """A valid request: mid-range joint angles (no target clipping) and a simulated skeleton."""
    env = HoldingEnv()
    env.reset(seed=3)
    _, skeleton = _sim_inputs(env)
    scene = env.scene
    q = (scene.lower + scene.upper) / 2
    return dict(zip(ARM_JOINTS, q.tolist(), strict=True)), {k: v.tolist()
                                                             for k, v in skeleton.items()}


@pytest.mark.parametrize("run", list(RUNS))
def test_controller_reproduces_env_pipeline(runs: dict[str, Path], run: str) -> None:
    """Whole episodes: same observations and joint targets as HoldingEnv + model.predict
    (delta targets ``q + scale·a``; absolute ones ``q0 + a·(upper − lower)/2`` about the
    episode's first joint angles ``q0``, computed here independently of ``PolicyIO``).

    The horizontal run observes Writhe only: its Laplacian graph is ill-posed for the simulated
    humanoid (coplanar, regularly spaced curve points), so rounding-level differences between
    any two computations of the curves change Delaunay edges there.
    """
    cfg = validate(OmegaConf.load(runs[run] / "config.yaml"))
    model = RecurrentPPO.load(runs[run] / "final_model.zip", device="cpu")
    ctrl = HoldingController.load(runs[run])
    env = HoldingEnv(**env_kwargs(cfg))
    _fresh_kinematics(env)
    scene, scale = env.unwrapped.scene, float(cfg.env.action_scale)
    assert (ctrl.scenario, ctrl.obs, ctrl.action_scale, ctrl.laplacian_graph,
            ctrl.action) == (cfg.scenario.name, cfg.obs.name, scale, cfg.env.laplacian_graph,
                             cfg.env.action)
    assert env.action == ctrl.action == ("absolute" if run == "wl-absolute" else "delta")
    half = (scene.upper - scene.lower) / 2
    np.testing.assert_array_equal(ctrl.lower, scene.lower)
    np.testing.assert_array_equal(ctrl.upper, scene.upper)
    worst = 0.0
    for seed in range(3):
        obs, _ = env.reset(seed=seed)
        ctrl.reset()
        state, start = None, np.array([True])
        for t in range(10):
            action, state = model.predict(obs, state=state, episode_start=start,
                                          deterministic=True)
            start = np.array([False])
            q, skeleton = _sim_inputs(env)
            if t == 0:
                q0 = q.copy()
            a = np.clip(action, -1, 1)
            expected = np.clip(q0 + a * half if ctrl.action == "absolute" else q + scale * a,
                               scene.lower, scene.upper)
            mine = ctrl.observe(q, skeleton)
            assert sorted(mine) == sorted(obs)
            for key, value in obs.items():
                assert mine[key].dtype == np.float32 and mine[key].shape == value.shape
                np.testing.assert_allclose(mine[key], value, rtol=0, atol=1e-5, err_msg=key)
            got = ctrl.step(q.tolist(), skeleton)
            assert list(got) == list(ARM_JOINTS)
            worst = max(worst, float(np.abs(np.array(list(got.values())) - expected).max()))
            obs, _, terminated, _, _ = env.step(action)
        assert terminated
    assert worst <= 1e-5


def test_forward_kinematics_matches_scene(controller: HoldingController) -> None:
    env = HoldingEnv()
    env.reset(seed=0)
    scene, rng = env.scene, np.random.default_rng(7)
    for _ in range(20):
        q = rng.uniform(scene.lower, scene.upper)
        scene.data.qpos[scene.qpos_idx] = q
        mujoco.mj_forward(scene.model, scene.data)
        mine, sim = controller.robot_curves(q), scene.robot_curves()
        for side in ("r_r", "r_l"):
            np.testing.assert_allclose(mine[side], sim[side], rtol=0, atol=1e-9)


def test_observation_is_in_simulator_world_frame(runs: dict[str, Path]) -> None:
    """Base-frame inputs come out as the scene's world-frame points (``pos`` observation)."""
    ctrl = HoldingController.load(runs["pos"])
    assert BASE_OFFSET.tolist() == [0.0, 0.0, TORSO_HEIGHT]
    env = HoldingEnv()
    env.reset(seed=5)
    env.step(np.full(14, 0.3))
    scene = env.scene
    mujoco.mj_forward(scene.model, scene.data)
    q, skeleton = _sim_inputs(env)
    points = ctrl.observe(q, skeleton)["positions"]
    robot, human = scene.robot_curves(), scene.humanoid_curves()
    world = np.concatenate([robot["r_r"], robot["r_l"], human["h_c"], human["h_arm"]])
    np.testing.assert_allclose(points, world, rtol=0, atol=1e-6)


@pytest.mark.parametrize("edit, needle", [
    (lambda q, s: s.pop("left_elbow"), "left_elbow"),
    (lambda q, s: s.__setitem__("neck", [0.1, float("nan"), 0.3]), "neck"),
    (lambda q, s: s.__setitem__("right_hip", [0.1, float("inf"), 0.3]), "right_hip"),
    (lambda q, s: s.__setitem__("right_hip", [0.1, 0.2]), "right_hip"),
    (lambda q, s: s.__setitem__("head", [0.0, 0.0, 0.5]), "head"),
    (lambda q, s: q.pop("left_w2"), "left_w2"),
    (lambda q, s: q.__setitem__("right_j9", 0.0), "right_j9"),
    (lambda q, s: q.__setitem__("right_e1", float("nan")), "right_e1"),
    (lambda q, s: q.__setitem__("right_s1", 1.047 + 0.3), "right_s1"),
    (lambda q, s: q.__setitem__("left_e1", -0.05 - 0.06), "left_e1"),
])
def test_bad_inputs_raise_naming_the_key(controller: HoldingController, inputs, edit,
                                         needle: str) -> None:
    q, skeleton = dict(inputs[0]), dict(inputs[1])
    edit(q, skeleton)
    with pytest.raises(ValueError, match=needle) as info:
        controller.step(q, skeleton)
    message = str(info.value)
    assert "\n" not in message
    assert "allowed" in message or "required" in message


def test_joint_angle_sequences(controller: HoldingController, inputs) -> None:
    q, skeleton = inputs
    values = list(q.values())
    controller.reset()
    by_name = controller.step_array(q, skeleton)
    controller.reset()
    np.testing.assert_array_equal(controller.step_array(np.array(values), skeleton), by_name)
    for bad in (values[:13], values + [0.0], np.zeros((2, 7))):
        with pytest.raises(ValueError, match="joint_angles"):
            controller.step(bad, skeleton)
    with pytest.raises(ValueError, match="joint_angles"):
        controller.step("right_s0", skeleton)


def test_joint_tolerance(controller: HoldingController, inputs) -> None:
    q, skeleton = dict(inputs[0]), inputs[1]
    q["right_s1"] = 1.047 + 0.04
    targets = controller.step(q, skeleton, reset=True)
    assert targets["right_s1"] <= 1.047


def test_reset_clears_lstm_state(controller: HoldingController, inputs) -> None:
    q, skeleton = inputs
    controller.reset()
    first = controller.step_array(q, skeleton)
    second = controller.step_array(q, skeleton)
    assert np.abs(first - second).max() > 1e-6, "the LSTM state did not carry over"
    controller.reset()
    np.testing.assert_array_equal(controller.step_array(q, skeleton), first)
    np.testing.assert_array_equal(controller.step_array(q, skeleton, reset=True), first)
    targets = controller.step(q, skeleton)
    np.testing.assert_array_equal(list(targets.values()), second)
    assert all(lo <= t <= hi for t, lo, hi in zip(second, controller.lower, controller.upper,
                                                   strict=True))


def test_failed_step_leaves_state_untouched(controller: HoldingController, inputs) -> None:
    q, skeleton = inputs
    first = controller.step_array(q, skeleton, reset=True)
    bad = dict(skeleton)
    del bad["neck"]
    with pytest.raises(ValueError):
        controller.step(q, bad, reset=True)
    second = controller.step_array(q, skeleton)
    controller.reset()
    controller.step_array(q, skeleton)
    np.testing.assert_array_equal(controller.step_array(q, skeleton), second)
    assert not np.array_equal(first, second)


def test_load_paths(runs: dict[str, Path], tmp_path: Path) -> None:
    zip_only = tmp_path / "policy.zip"
    shutil.copy(runs["w"] / "final_model.zip", zip_only)
    with pytest.raises(FileNotFoundError, match="config"):
        HoldingController.load(zip_only)
    ctrl = HoldingController.load(zip_only, runs["w"] / "config.yaml")
    assert ctrl.obs == "w"
    shutil.copy(runs["w"] / "config.yaml", tmp_path / "config.yaml")
    assert HoldingController.load(zip_only).obs == "w"
    with pytest.raises(ValueError, match="do not fit the network"):
        HoldingController.load(zip_only, runs["pos"] / "config.yaml")
    with pytest.raises(FileNotFoundError):
        HoldingController.load(tmp_path / "missing.zip")
    with pytest.raises(FileNotFoundError, match="final_model.zip"):
        HoldingController.load(tmp_path)


def test_estimate_neck_recovers_the_simulated_neck() -> None:
    env = HoldingEnv(scenario="horizontal", motion="floating")
    env.reset(seed=2)
    kp = env.scene.humanoid_keypoints()
    neck = estimate_neck(kp["left_shoulder"], kp["right_shoulder"], kp["left_hip"],
                         kp["right_hip"])
    np.testing.assert_allclose(neck, kp["neck"], atol=1e-12)
    assert set(kp) == set(KEYPOINTS)


def test_serve_in_process(controller: HoldingController, inputs) -> None:
    q, skeleton = inputs
    good = json.dumps({"joint_angles": q, "skeleton": skeleton})
    out, err = io.StringIO(), io.StringIO()
    lines = ["[1, 2]\n", "\n", json.dumps({"joint_angles": q}) + "\n",
             json.dumps({"joint_angles": q, "skeleton": skeleton, "reset": 1}) + "\n",
             json.dumps({"joint_angles": q, "skeleton": skeleton, "speed": 1}) + "\n"]
    assert serve(controller, io.StringIO("".join(lines)), out, err) == 1
    assert out.getvalue() == ""
    errors = err.getvalue().splitlines()
    assert [e.split(":")[1].strip() for e in errors] == ["line 1", "line 3", "line 4", "line 5"]
    assert "'skeleton'" in errors[1] and "reset" in errors[2] and "'speed'" in errors[3]
    assert serve(controller, io.StringIO(good + "\n"), out, io.StringIO()) == 0
    assert list(json.loads(out.getvalue())["joint_targets"]) == list(ARM_JOINTS)


def test_cli_rejects_unknown_arguments(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as info:
        main(["--policy", "x", "--speed", "2"])
    assert info.value.code == 2
    assert main(["--policy", "/nonexistent/run"]) == 2
    assert "error:" in capsys.readouterr().err


def test_cli_json_lines(runs: dict[str, Path], inputs) -> None:
    q, skeleton = inputs
    first = json.dumps({"joint_angles": q, "skeleton": skeleton, "reset": True})
    third = json.dumps({"joint_angles": list(q.values()), "skeleton": skeleton})
    proc = subprocess.run(
        [sys.executable, "-m", "wam.deploy", "--policy", str(runs["wl"])],
        input=f"{first}\n{{not json\n{third}\n", capture_output=True, text=True, timeout=120,
        env={**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")})
    assert proc.returncode == 0, proc.stderr
    replies = [json.loads(line)["joint_targets"] for line in proc.stdout.splitlines()]
    assert len(replies) == 2
    errors = [line for line in proc.stderr.splitlines() if line.startswith("error:")]
    assert len(errors) == 1 and errors[0].startswith("error: line 2: ")
    ctrl = HoldingController.load(runs["wl"])
    assert replies[0] == ctrl.step(q, skeleton)
    assert replies[1] == ctrl.step(q, skeleton)
