"""Tests of ``wam.envs.policy_io``: the observation and action rule shared by env and deploy."""

from __future__ import annotations

import numpy as np
import pytest

from wam.envs import representation
from wam.envs.holding import HoldingEnv
from wam.envs.policy_io import (
    ACTIONS,
    SHAPES,
    PolicyIO,
    check_policy_settings,
    observation_shapes,
)
from wam.sim.baxter import POSES
from wam.sim.scene import Scene


def _rep(scene: Scene, shift: float = 0.0) -> representation.Representation:
    """The upright representation of ``scene`` with the humanoid's curves moved ``shift`` m."""
    human = {k: v + np.array([shift, 0.3 * shift, -shift])
             for k, v in scene.humanoid_curves().items()}
    return representation.upright(scene.robot_curves(), human)


@pytest.fixture(scope="module")
def scene() -> Scene:
    from wam.sim.humanoid import PRESETS

    scene = Scene(PRESETS["standard"])
    scene.reset(POSES["spawn"], np.zeros(2), 0.0)
    return scene


@pytest.mark.parametrize(("args", "message"), [
    (("upright", "xyz", 0.5, "step"), "obs='xyz' is not known; allowed: wl, w, pos"),
    (("sideways", "wl", 0.5, "step"), "scenario='sideways' is not known"),
    (("upright", "wl", 0.0, "step"), "action_scale=0.0 out of range"),
    (("upright", "wl", 0.5, "always"), "laplacian_graph='always' is not known"),
    (("upright", "wl", 0.5, "step", "relative"),
     "^action='relative' is not known; allowed: delta, absolute$"),
])
def test_bad_settings_name_the_key(args: tuple, message: str) -> None:
    with pytest.raises(ValueError, match=message) as info:
        check_policy_settings(*args)
    assert "\n" not in str(info.value)
    with pytest.raises(ValueError, match=message):
        PolicyIO(*args)


@pytest.mark.parametrize("scenario", list(SHAPES))
@pytest.mark.parametrize("obs", list(representation.OBS_MODES))
def test_shapes_are_the_env_observation_space(scenario: str, obs: str) -> None:
    shapes = observation_shapes(scenario, obs)
    assert list(shapes) == list(representation.OBS_MODES[obs])
    env = HoldingEnv(scenario=scenario, obs=obs)
    assert {k: tuple(s.shape) for k, s in env.observation_space.spaces.items()} == shapes


def test_targets_rule() -> None:
    io = PolicyIO("upright", "wl", 0.25)
    q = np.linspace(-0.5, 0.5, 14)
    lower, upper = np.full(14, -0.6), np.full(14, 0.6)
    action = np.linspace(-3.0, 3.0, 14).astype(np.float32)
    expected = np.clip(q + 0.25 * np.clip(action.astype(float), -1, 1), lower, upper)
    np.testing.assert_array_equal(io.targets(q, action, lower, upper), expected)
    np.testing.assert_array_equal(io.targets(q, action.reshape(1, 14), lower, upper), expected)
    assert io.targets(q, np.full(14, np.inf), lower, upper)[0] == pytest.approx(-0.25)
    with pytest.raises(ValueError, match="action must be finite"):
        io.targets(q, np.full(14, np.nan), lower, upper)
    assert io.action == "delta" and io.q0 is None  # delta never keeps a reference posture


def test_delta_targets_follow_the_measured_angles() -> None:
    """Delta: the same action from another ``q`` is the same change from that ``q``."""
    io = PolicyIO("upright", "wl", 0.5, action="delta")
    lower, upper = np.full(14, -2.0), np.full(14, 2.0)
    a = np.full(14, 0.5)
    first = io.targets(np.zeros(14), a, lower, upper)
    later = io.targets(np.full(14, 0.3), a, lower, upper)
    np.testing.assert_array_equal(first, np.full(14, 0.25))
    np.testing.assert_array_equal(later, np.full(14, 0.3) + 0.25)


def test_absolute_targets_rule() -> None:
    """Absolute: ``clip(q0 + clip(a, -1, 1)·(upper − lower)/2, lower, upper)``, ``q0`` the
    ``q`` of the episode's first call; a later ``q`` does not move it; ``reset`` forgets it."""
    assert ACTIONS == ("delta", "absolute")
    io = PolicyIO("upright", "wl", 0.25, action="absolute")
    lower = np.linspace(-1.0, -0.2, 14)
    upper = np.linspace(0.4, 2.0, 14)
    half = (upper - lower) / 2
    q0 = np.linspace(-0.1, 0.3, 14)
    assert io.q0 is None
    zero = io.targets(q0, np.zeros(14), lower, upper)
    np.testing.assert_array_equal(zero, q0)  # a zero action holds the start posture
    np.testing.assert_array_equal(io.q0, q0)
    a = np.linspace(-0.6, 0.6, 14)
    expected = np.clip(q0 + a * half, lower, upper)
    moved_q = q0 + 0.4
    np.testing.assert_array_equal(io.targets(moved_q, a, lower, upper), expected)
    np.testing.assert_array_equal(io.q0, q0)  # a later q is not the reference
    q0[:] = 9.0  # the caller's array may change: the reference is a copy
    np.testing.assert_array_equal(io.targets(moved_q, a, lower, upper), expected)
    # ±1 (and beyond, clipped) span the joint range from the reference, within the limits
    big = np.where(np.arange(14) % 2 == 0, 5.0, -np.inf)
    ref = np.linspace(-0.1, 0.3, 14)
    np.testing.assert_array_equal(io.targets(moved_q, big, lower, upper),
                                  np.clip(ref + np.where(big > 0, 1.0, -1.0) * half,
                                          lower, upper))
    with pytest.raises(ValueError, match="action must be finite"):
        io.targets(moved_q, np.full(14, np.nan), lower, upper)
    np.testing.assert_array_equal(io.q0, ref)
    io.reset()
    assert io.q0 is None
    np.testing.assert_array_equal(io.targets(moved_q, np.zeros(14), lower, upper), moved_q)
    np.testing.assert_array_equal(io.q0, moved_q)
    io.reset()  # from mid-range, ±1 reach the limits; from near a limit, the target is clipped
    mid = (lower + upper) / 2
    np.testing.assert_allclose(io.targets(mid, np.ones(14), lower, upper), upper, atol=1e-12)
    np.testing.assert_allclose(io.targets(mid, -np.ones(14), lower, upper), lower, atol=1e-12)
    io.reset()
    np.testing.assert_array_equal(io.targets(upper - 0.1, np.ones(14), lower, upper), upper)
    np.testing.assert_array_equal(io.targets(upper - 0.1, np.full(14, 0.05), lower, upper),
                                  np.minimum(upper - 0.1 + 0.05 * half, upper))


def test_absolute_reference_is_not_fixed_by_a_rejected_action() -> None:
    """A NaN action on the episode's first call raises and leaves no reference posture."""
    io = PolicyIO("upright", "wl", 0.5, action="absolute")
    lower, upper = np.full(14, -1.0), np.full(14, 1.0)
    with pytest.raises(ValueError, match="action must be finite"):
        io.targets(np.full(14, 0.5), np.full(14, np.nan), lower, upper)
    assert io.q0 is None
    np.testing.assert_array_equal(io.targets(np.zeros(14), np.zeros(14), lower, upper),
                                  np.zeros(14))


def test_step_graph_is_never_kept(scene: Scene) -> None:
    io = PolicyIO("upright", "wl", 0.5, "step")
    rep = _rep(scene)
    obs = io.observe(rep)
    assert io.graph is None
    np.testing.assert_array_equal(obs["laplacian"], rep.laplacian().astype(np.float32))


def test_episode_graph_is_the_first_one_until_reset(scene: Scene) -> None:
    io = PolicyIO("upright", "wl", 0.5, "episode")
    first, later = _rep(scene), _rep(scene, 0.05)
    io.observe(first)
    graph = io.graph
    assert graph is not None
    np.testing.assert_array_equal(graph, first.graph())
    obs = io.observe(later)
    assert io.graph is graph
    np.testing.assert_array_equal(obs["laplacian"], later.laplacian(graph).astype(np.float32))
    io.reset()
    assert io.graph is None
    io.observe(later)
    np.testing.assert_array_equal(io.graph, later.graph())


def test_observation_does_not_keep_the_graph(scene: Scene) -> None:
    io = PolicyIO("upright", "w", 0.5, "episode")
    obs, graph = io.observation(_rep(scene), None)
    assert io.graph is None and graph is not None and list(obs) == ["writhe"]
    assert obs["writhe"].dtype == np.float32
    given = np.array([[0, 1]])
    assert io.observation(_rep(scene), given)[1] is given
