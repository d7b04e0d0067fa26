"""Tests of the holding environments (``wam/HoldUpright-v0``, ``wam/HoldHorizontal-v0``)."""

from __future__ import annotations

import re
from collections.abc import Iterator
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from wam.envs import ENV_IDS, representation
from wam.envs.holding import HoldingEnv
from wam.sim.humanoid import PRESETS
from wam.sim.motion import MOTIONS
from wam.sim.scene import DEFAULT_PLACEMENTS, SCENARIOS
from wam.sim.water import WATER_MODES

DRIFT_DOMAIN = {"name": "drift", "drift_prob": 1.0, "drift_distance": [0.10, 0.15],
                "drift_duration": 1.0, "drift_steps": [2, 6]}
OBS_KEYS = {"wl": ("writhe", "laplacian"), "w": ("writhe",), "pos": ("positions",)}
SHAPES = {"upright": ((20, 14), (38, 3)), "horizontal": ((15, 14), (49, 3))}
STEP_INFO_KEYS = {"linking", "terms", "z_l", "z_r", "success", "settle_time", "settled",
                  "contacts", "contact_force"}

Step = tuple[dict[str, np.ndarray], float, bool, bool, dict[str, Any]]


def random_actions(seed: int, n: int) -> np.ndarray:
    """``n`` uniform actions in [-1, 1]^14 from a fixed generator."""
    return np.random.default_rng(seed).uniform(-1.0, 1.0, size=(n, 14))


def run_episode(env: HoldingEnv, seed: int, actions: np.ndarray
                ) -> tuple[dict[str, np.ndarray], dict[str, Any], list[Step]]:
    """Reset with ``seed`` and play ``actions``; returns the reset obs, reset info and steps."""
    obs, info = env.reset(seed=seed)
    return obs, info, [env.step(a) for a in actions]


def assert_same(a: Any, b: Any, path: str = "") -> None:
    """Exact recursive equality of nested dicts / tuples / lists of arrays and scalars."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), path
        for k in a:
            assert_same(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, tuple | list):
        assert type(a) is type(b) and len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            assert_same(x, y, f"{path}[{i}]")
    elif isinstance(a, np.ndarray):
        assert isinstance(b, np.ndarray) and a.dtype == b.dtype, path
        np.testing.assert_array_equal(a, b, err_msg=path)
    else:
        assert a == b, f"{path}: {a!r} != {b!r}"


def true_representation(env: HoldingEnv) -> representation.Representation:
    """The representation of the scene's current (true) curves."""
    build = representation.BUILDERS[env.scenario]
    return build(env.scene.robot_curves(), env.scene.humanoid_curves())


def z_axis_tilt(env: HoldingEnv) -> float:
    """Angle (rad) between the humanoid's body z axis and the world vertical."""
    rot = env.scene.humanoid_pose()[1]
    return float(np.arccos(np.clip(rot[2, 2], -1.0, 1.0)))


@pytest.fixture(scope="module")
def opengl() -> Iterator[None]:
    """Skip rendering tests when no OpenGL context can be made."""
    try:
        renderer = mujoco.Renderer(mujoco.MjModel.from_xml_string("<mujoco/>"), 32, 32)
    except Exception as exc:  # any GL failure means "cannot render here"
        pytest.skip(f"no OpenGL available: {exc}")
    renderer.close()
    yield


# --- API conformance ---------------------------------------------------------------------------
@pytest.mark.filterwarnings("ignore:.*infinity.*:UserWarning")
@pytest.mark.parametrize("obs", list(OBS_KEYS))
@pytest.mark.parametrize("scenario", SCENARIOS)
def test_check_env(scenario: str, obs: str) -> None:
    env = gym.make(ENV_IDS[scenario], obs=obs)
    assert env.unwrapped.scenario == scenario
    check_env(env.unwrapped, skip_render_check=True)
    env.close()


@pytest.mark.parametrize("obs", list(OBS_KEYS))
@pytest.mark.parametrize("scenario", SCENARIOS)
def test_observation_space_keys_and_shapes(scenario: str, obs: str) -> None:
    env = HoldingEnv(scenario=scenario, obs=obs)
    writhe_shape, points_shape = SHAPES[scenario]
    expected = {"writhe": writhe_shape, "laplacian": points_shape, "positions": points_shape}
    space = env.observation_space
    assert set(space.spaces) == set(OBS_KEYS[obs])
    for key in OBS_KEYS[obs]:
        assert space[key].shape == expected[key] and space[key].dtype == np.float32
    assert env.action_space.shape == (14,)
    assert np.all(env.action_space.low == -1.0) and np.all(env.action_space.high == 1.0)
    first, _ = env.reset(seed=0)
    later = env.step(env.action_space.sample())[0]
    for o in (first, later):
        assert tuple(o) == OBS_KEYS[obs]
        assert all(o[k].shape == expected[k] and o[k].dtype == np.float32 for k in o)
        assert space.contains(o)


def test_step_before_reset_and_bad_action_raise() -> None:
    env = HoldingEnv()
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(14))
    env.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        env.step(np.full(14, np.nan))


# --- seeding and episodes ----------------------------------------------------------------------
@pytest.mark.parametrize("scenario", SCENARIOS)
def test_seed_determines_the_episode(scenario: str) -> None:
    actions = random_actions(3, 10)
    a, b = HoldingEnv(scenario=scenario), HoldingEnv(scenario=scenario)
    first = run_episode(a, 17, actions)
    assert_same(first, run_episode(b, 17, actions))
    run_episode(a, 5, random_actions(4, 10))
    assert_same(first, run_episode(a, 17, actions))


def test_different_seeds_give_different_placements_in_the_square() -> None:
    env = HoldingEnv()
    offsets = np.array([env.reset(seed=s)[1]["offset"] for s in range(12)])
    half = env.scene.placement.square / 2
    assert env.scene.placement.square == pytest.approx(0.40)
    assert np.all(np.abs(offsets) <= half)
    assert len({tuple(o) for o in offsets}) == len(offsets)
    assert np.ptp(offsets[:, 0]) > 0.1 and np.ptp(offsets[:, 1]) > 0.1


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_humanoid_placed_at_square_centre_plus_offset(scenario: str) -> None:
    env = HoldingEnv(scenario=scenario, motion="still")
    _, info = env.reset(seed=8)
    p = DEFAULT_PLACEMENTS[scenario]
    expected = np.array([p.x, p.y, p.z]) + np.append(info["offset"], 0.0)
    np.testing.assert_allclose(env.scene.humanoid_pose()[0], expected, atol=1e-12)


@pytest.mark.parametrize("max_steps", [10, 3])
def test_episode_ends_terminated_exactly_at_max_steps(max_steps: int) -> None:
    env = HoldingEnv(max_steps=max_steps)
    assert HoldingEnv().max_steps == 10
    for episode in range(2):
        env.reset(seed=episode)
        for t, action in enumerate(random_actions(episode, max_steps), start=1):
            _, _, terminated, truncated, info = env.step(action)
            assert truncated is False
            assert terminated is (t == max_steps), t
            assert info["step"] == t
        assert "is_success" in info and info["is_success"] == info["success"]


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_reward_follows_the_formula(scenario: str) -> None:
    env = HoldingEnv(scenario=scenario)
    for seed in (0, 1):
        _, info0, steps = run_episode(env, seed, random_actions(seed + 10, 10))
        previous = info0["linking"]
        for _, reward, _, _, info in steps:
            linking = info["linking"]
            expected = 5 * (10 * (linking - previous) + linking - 1.5) - (info["z_r"] + info["z_l"])
            assert reward == pytest.approx(expected, rel=1e-12, abs=1e-12)
            assert info["z_r"] >= 0.0 and info["z_l"] >= 0.0
            assert info["success"] == (linking > 1.5)
            previous = linking


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_step_info(scenario: str) -> None:
    env = HoldingEnv(scenario=scenario)
    _, _, steps = run_episode(env, 2, random_actions(2, 10))
    for _, _, _, _, info in steps:
        assert STEP_INFO_KEYS <= info.keys()
        assert info["unstable"] is False
        assert 0.0 < info["settle_time"] <= 2.0
        assert isinstance(info["settled"], bool)
        assert info["contacts"] >= 0.0 and info["contact_force"] >= 0.0
        assert (info["contacts"] == 0.0) == (info["contact_force"] == 0.0)
        assert info["linking"] == pytest.approx(sum(abs(v) for v in info["terms"].values()))


def test_settle_time_never_exceeds_the_controller_budget() -> None:
    env = HoldingEnv(controller={"max_time": 0.1})
    _, _, steps = run_episode(env, 0, np.sign(random_actions(0, 10)))
    assert all(not info["settled"] for *_, info in steps)
    assert max(info["settle_time"] for *_, info in steps) <= 0.1


def test_unstable_step_reports_the_usual_info() -> None:
    env = HoldingEnv()
    env.reset(seed=0)
    env.step(np.zeros(14))
    env.scene.data.qvel[env.scene.h_qvel] = 1e4
    _, reward, terminated, truncated, info = env.step(np.zeros(14))
    assert info["unstable"] is True and terminated and not truncated and reward == 0.0
    assert STEP_INFO_KEYS | {"is_success"} <= info.keys()


# --- observations and noise --------------------------------------------------------------------
@pytest.mark.parametrize("scenario", SCENARIOS)
def test_noise_free_observation_is_the_true_representation(scenario: str) -> None:
    envs = {o: HoldingEnv(scenario=scenario, obs=o) for o in ("wl", "pos")}
    actions = random_actions(6, 4)
    for mode, env in envs.items():
        obs, info = env.reset(seed=6)
        for t in range(len(actions) + 1):
            rep = true_representation(env)
            assert info["linking"] == rep.linking
            if mode == "wl":
                np.testing.assert_array_equal(obs["writhe"], rep.writhe.astype(np.float32))
                np.testing.assert_array_equal(obs["laplacian"],
                                              rep.laplacian().astype(np.float32))
            else:
                np.testing.assert_array_equal(obs["positions"], rep.points.astype(np.float32))
            if t < len(actions):
                obs, _, _, _, info = env.step(actions[t])


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_episode_graph_is_the_first_observations_graph(scenario: str) -> None:
    """``laplacian_graph="episode"``: every step's Laplacian is computed on the Delaunay graph of
    the episode's first (noisy) points; a new episode builds a new graph."""
    env = HoldingEnv(scenario=scenario, obs="wl", laplacian_graph="episode", noise_sigma=0.05)
    actions = random_actions(5, 4)
    graphs = []
    for seed in (3, 4):
        obs, _ = env.reset(seed=seed)
        graph = env.policy_io.graph
        assert graph is not None
        graphs.append({tuple(e) for e in graph.tolist()})
        for action in actions:
            env.step(action)
            assert env.policy_io.graph is graph
    assert graphs[0] != graphs[1]
    clean = HoldingEnv(scenario=scenario, obs="wl", laplacian_graph="episode")
    obs, _ = clean.reset(seed=3)
    rep = true_representation(clean)
    first = {tuple(e) for e in rep.graph().tolist()}
    np.testing.assert_array_equal(obs["laplacian"], rep.laplacian().astype(np.float32))
    for action in actions:
        obs, *_ = clean.step(action)
    rep = true_representation(clean)
    np.testing.assert_array_equal(obs["laplacian"],
                                  rep.laplacian(clean.policy_io.graph).astype(np.float32))
    assert {tuple(e) for e in clean.policy_io.graph.tolist()} == first
    assert not np.array_equal(obs["laplacian"], rep.laplacian().astype(np.float32))


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_noise_changes_observation_not_reward(scenario: str) -> None:
    actions = random_actions(7, 10)
    clean = run_episode(HoldingEnv(scenario=scenario, obs="wl"), 9, actions)
    noisy = run_episode(HoldingEnv(scenario=scenario, obs="wl", noise_sigma=0.1), 9, actions)
    assert_same(clean[1]["offset"], noisy[1]["offset"])
    observations = [(clean[0], noisy[0])] + [(c[0], n[0]) for c, n in zip(clean[2], noisy[2],
                                                                          strict=True)]
    for c, n in observations:
        assert not np.array_equal(c["writhe"], n["writhe"])
        assert not np.array_equal(c["laplacian"], n["laplacian"])
        assert np.abs(n["writhe"]).max() <= 0.5
    for c, n in zip(clean[2], noisy[2], strict=True):
        assert c[1] == n[1]
        assert c[4]["linking"] == n[4]["linking"]
        assert c[4]["terms"] == n[4]["terms"]


def test_noise_perturbs_only_humanoid_points() -> None:
    actions = random_actions(8, 3)
    clean = run_episode(HoldingEnv(obs="pos"), 4, actions)
    noisy = run_episode(HoldingEnv(obs="pos", noise_sigma=0.1), 4, actions)
    for c, n in [(clean[0], noisy[0])] + [(c[0], n[0]) for c, n in zip(clean[2], noisy[2],
                                                                         strict=True)]:
        np.testing.assert_array_equal(c["positions"][:16], n["positions"][:16])
        error = n["positions"][16:] - c["positions"][16:]
        assert 0.05 < error.std() < 0.2


def test_zero_action_keeps_linking_low() -> None:
    """Arms left hanging do not hold the standard body: Γ_U stays below 0.5."""
    env = HoldingEnv(scenario="upright", body="standard")
    linkings = []
    for seed in range(5):
        _, info, steps = run_episode(env, seed, np.zeros((10, 14)))
        linkings += [info["linking"]] + [s[4]["linking"] for s in steps]
    print(f"zero-action Γ_U: max {max(linkings):.4f}, mean {np.mean(linkings):.4f}")
    assert max(linkings) < 0.5


# --- joint ranges ------------------------------------------------------------------------------
def extreme_run(seed: int = 0, steps: int = 60) -> dict[str, float]:
    """Largest joint-range violations (rad) of the joint angles and of the commanded joint
    references after any step of full-scale random-sign actions, over bodies and scenarios."""
    worst = {"qpos": 0.0, "ctrl": 0.0}
    for scenario in SCENARIOS:
        for body in ("standard", "stout"):
            env = HoldingEnv(scenario=scenario, body=body)
            env.reset(seed=seed)
            scene = env.scene
            for action in np.sign(random_actions(seed, steps)):
                *_, terminated, _, _ = env.step(action)
                for key, value in (("qpos", scene.arm_qpos()),
                                   ("ctrl", scene.data.ctrl[scene.act_idx])):
                    over = max(float((scene.lower - value).max()),
                               float((value - scene.upper).max()))
                    worst[key] = max(worst[key], over)
                if terminated:
                    env.reset()
    return worst


@pytest.fixture(scope="module")
def extreme_violation() -> dict[str, float]:
    """The joint-range violations of ``extreme_run`` (computed once)."""
    return extreme_run()


def test_arms_stay_within_joint_ranges(extreme_violation: dict[str, float]) -> None:
    assert extreme_violation["qpos"] <= 1e-3


def test_commanded_references_stay_within_joint_ranges(
        extreme_violation: dict[str, float]) -> None:
    """Targets are clipped: the references the actuators track never leave the ranges."""
    assert extreme_violation["ctrl"] <= 0.0


# --- bodies, arguments, motions ----------------------------------------------------------------
@pytest.mark.parametrize("body,expected", [
    ("slim", PRESETS["slim"]),
    ("stout", PRESETS["stout"]),
    ({"name": "standard", "height": 1.9}, None),
])
def test_bodies_build(body: str | dict[str, Any], expected: Any) -> None:
    env = HoldingEnv(body=body)
    if expected is None:
        assert env.body.height == 1.9
        assert env.body.shoulder_width == PRESETS["standard"].shoulder_width
        assert env.body.torso_length == pytest.approx(0.30 * 1.9)
    else:
        assert env.body == expected
    assert env.scene.model.body("humanoid").mass[0] == pytest.approx(env.body.mass)
    obs, _ = env.reset(seed=0)
    obs, reward, *_ = env.step(np.zeros(14))
    assert np.isfinite(reward) and all(np.isfinite(v).all() for v in obs.values())
    h_c = env.scene.humanoid_curves()["h_c"]
    assert np.linalg.norm(h_c[0] - h_c[-1]) == pytest.approx(env.body.torso_length + 0.15)


@pytest.mark.parametrize("kwargs,value", [
    ({"obs": "foo"}, "'foo'"),
    ({"scenario": "x"}, "'x'"),
    ({"noise_sigma": -1}, "noise_sigma=-1"),
    ({"noise_sigma": float("nan")}, "noise_sigma=nan"),
    ({"body": "giant"}, "'giant'"),
    ({"body": {"name": "standard", "height": 0}}, "height=0"),
    ({"max_steps": 0}, "max_steps=0"),
    ({"motion": "dance"}, "'dance'"),
    ({"laplacian_graph": "never"}, "'never'"),
    ({"action": "relative"}, "action='relative'"),
])
def test_bad_arguments_raise_naming_the_value(kwargs: dict[str, Any], value: str) -> None:
    with pytest.raises(ValueError, match=re.escape(value)):
        HoldingEnv(**kwargs)


def anchor_heights(env: HoldingEnv, steps: int = 4) -> list[float]:
    """The anchor's height after reset and after each of ``steps`` random steps."""
    env.reset(seed=1)
    heights = [float(env.scene.data.mocap_pos[env.scene.anchor_mocap][2])]
    for action in random_actions(1, steps):
        env.step(action)
        heights.append(float(env.scene.data.mocap_pos[env.scene.anchor_mocap][2]))
    return heights


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_still_motion_keeps_anchor_height(scenario: str) -> None:
    env = HoldingEnv(scenario=scenario, motion="still")
    heights = anchor_heights(env)
    assert heights == [DEFAULT_PLACEMENTS[scenario].z] * len(heights)
    motion = env.scene.anchor_motion
    assert {float(motion.position(t)[2]) for t in np.linspace(0.0, 8.0, 50)} == {heights[0]}
    if scenario == "upright":
        assert z_axis_tilt(env) < 1e-9


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_waves_move_anchor_25cm_peak_to_peak(scenario: str) -> None:
    env = HoldingEnv(scenario=scenario, motion="waves")
    heights = anchor_heights(env)
    assert np.ptp(heights) > 0.01
    motion = env.scene.anchor_motion
    period = motion.params.period
    z = np.array([motion.position(t)[2] for t in np.linspace(0.0, period, 401)])
    base = DEFAULT_PLACEMENTS[scenario].z
    assert z.max() == pytest.approx(base + 0.125, abs=1e-4)
    assert z.min() == pytest.approx(base - 0.125, abs=1e-4)
    xy = np.array([motion.position(t)[:2] for t in np.linspace(0.0, period, 11)])
    assert np.ptp(xy, axis=0).max() == 0.0
    np.testing.assert_allclose(motion.position(0.3), motion.position(0.3 + period), atol=1e-12)


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_floating_motion_tilts_the_humanoid(scenario: str) -> None:
    tilted = HoldingEnv(scenario=scenario, motion="floating")
    level = HoldingEnv(scenario=scenario, motion="still")
    tilted.reset(seed=2)
    level.reset(seed=2)
    rot_tilted, rot_level = tilted.scene.humanoid_pose()[1], level.scene.humanoid_pose()[1]
    angle = np.arccos(np.clip((np.trace(rot_level.T @ rot_tilted) - 1) / 2, -1.0, 1.0))
    assert angle > 0.2
    if scenario == "upright":
        assert z_axis_tilt(tilted) > 0.2
        assert z_axis_tilt(level) < 1e-9
    heights = anchor_heights(tilted)
    assert np.ptp(heights) == 0.0


# --- rendering ---------------------------------------------------------------------------------
@pytest.mark.usefixtures("opengl")
@pytest.mark.parametrize("scenario", SCENARIOS)
def test_render_rgb_array_to_png(scenario: str, tmp_path: Any) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    env = HoldingEnv(scenario=scenario, render_mode="rgb_array")
    env.reset(seed=0)
    env.step(random_actions(0, 1)[0])
    image = env.render()
    env.close()
    assert image.shape == (480, 640, 3) and image.dtype == np.uint8
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 100
    path = tmp_path / f"{scenario}.png"
    plt.imsave(path, image)
    if scenario == "upright":
        plt.imsave("/tmp/env_render.png", image)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    back = plt.imread(path)
    assert back.shape[:2] == (480, 640)


# --- robustness --------------------------------------------------------------------------------
def finite_run(scenario: str, body: str, motion: str, steps: int, seed: int,
               water: str = "anchor", domain: str = "paper") -> int:
    """``steps`` random-action steps; asserts finite observations and rewards; returns the
    number of unstable steps."""
    env = HoldingEnv(scenario=scenario, body=body, motion=motion, water=water,
                     domain={"name": domain} if domain != "drift" else DRIFT_DOMAIN)
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    unstable = 0
    for t in range(steps):
        obs, reward, terminated, truncated, info = env.step(rng.uniform(-1.0, 1.0, 14))
        assert np.isfinite(reward), (t, reward)
        assert all(np.isfinite(v).all() for v in obs.values()), t
        unstable += bool(info["unstable"])
        if terminated or truncated:
            obs, _ = env.reset()
    return unstable


@pytest.mark.parametrize(("scenario", "water"), [
    pytest.param(s, w, marks=() if (s, w) == (SCENARIOS[0], WATER_MODES[0]) else pytest.mark.repeat)
    for s in SCENARIOS for w in WATER_MODES])  # the paper's scene by default, the rest: repeats
def test_random_actions_stay_finite(scenario: str, water: str) -> None:
    for body in ("standard", "slim", "stout"):
        for motion in MOTIONS:
            assert finite_run(scenario, body, motion, steps=100, seed=1, water=water) == 0, \
                (body, motion)


@pytest.mark.parametrize("water", WATER_MODES)
def test_random_actions_stay_finite_in_a_drift(water: str) -> None:
    assert finite_run("upright", "standard", "waves", steps=200, seed=3, water=water,
                      domain="drift") == 0


@pytest.mark.slow
@pytest.mark.parametrize("water", WATER_MODES)
@pytest.mark.parametrize("motion", MOTIONS)
@pytest.mark.parametrize("body", sorted(PRESETS))
@pytest.mark.parametrize("scenario", SCENARIOS)
def test_random_actions_stay_finite_long(scenario: str, body: str, motion: str,
                                         water: str) -> None:
    assert finite_run(scenario, body, motion, steps=10_000, seed=2, water=water) == 0


def _targets_of_steps(env: HoldingEnv, action: np.ndarray, steps: int) -> tuple[np.ndarray,
                                                                             np.ndarray]:
    """The start joint angles after ``reset`` and the joint targets handed to the scene at each
    of ``steps`` steps of the constant ``action``."""
    env.reset(seed=2)
    start = env.scene.arm_qpos().copy()
    targets: list[np.ndarray] = []
    move = env.scene.move_arms

    def record(target: np.ndarray) -> Any:
        targets.append(np.array(target))
        return move(target)

    env.scene.move_arms = record  # type: ignore[method-assign]
    try:
        for _ in range(steps):
            env.step(action)
    finally:
        env.scene.move_arms = move  # type: ignore[method-assign]
    return start, np.array(targets)


@pytest.mark.parametrize("action", ["delta", "absolute"])
def test_zero_action_holds_the_start_posture(action: str) -> None:
    env = HoldingEnv(action=action, motion="still")
    start, targets = _targets_of_steps(env, np.zeros(14), 3)
    np.testing.assert_array_equal(start, env.start_qpos)
    np.testing.assert_allclose(targets, np.broadcast_to(start, targets.shape), atol=1e-6)
    np.testing.assert_allclose(env.scene.arm_qpos(), start, atol=1e-3)


def test_constant_action_moves_delta_targets_on_and_keeps_absolute_ones() -> None:
    """A constant action of 0.5: delta targets move about 0.5·scale further every step (where
    the joint range allows); absolute targets stay the one posture q0 + 0.5·(upper − lower)/2."""
    a = np.full(14, 0.5)
    delta = HoldingEnv(action="delta", motion="still")
    start, moving = _targets_of_steps(delta, a, 4)
    lower, upper = delta.scene.lower, delta.scene.upper
    free = moving[-1] < upper - 1e-9
    assert free.sum() >= 10
    steps = np.diff(moving[:, free], axis=0)
    # each target is 0.5·scale beyond the joint angles reached, which miss the last target a bit
    np.testing.assert_allclose(steps, 0.5 * delta.action_scale, atol=0.02)
    absolute = HoldingEnv(action="absolute", motion="still")
    assert absolute.action == "absolute"
    start_a, fixed = _targets_of_steps(absolute, a, 4)
    np.testing.assert_array_equal(start_a, start)
    posture = np.clip(start + 0.5 * (upper - lower) / 2, lower, upper)
    for target in fixed:
        np.testing.assert_array_equal(target, posture)
    np.testing.assert_array_equal(absolute.policy_io.q0, start)
    absolute.reset(seed=3)
    assert absolute.policy_io.q0 is None  # the env's reset forgets the reference posture
