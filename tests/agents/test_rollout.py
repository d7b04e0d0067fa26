"""Tests of the deterministic rollouts and their controls (``wam.agents.rollout``)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from stable_baselines3.common.vec_env import DummyVecEnv

from wam.agents.rollout import run_episodes
from wam.envs.holding import HoldingEnv


class RecordingModel:
    """Stands in for a policy: records what it is fed, acts from the writhe sum (so what it is
    fed changes what happens)."""

    def __init__(self) -> None:
        self.fed: list[dict[str, np.ndarray]] = []

    def predict(self, obs: dict[str, np.ndarray], state: Any = None,
                episode_start: Any = None, deterministic: bool = True) -> tuple[np.ndarray, Any]:
        self.fed.append({k: v.copy() for k, v in obs.items()})
        n = len(obs["writhe"])
        act = np.tanh(100 * obs["writhe"].reshape(n, -1).sum(1, keepdims=True)) * np.ones((n, 14))
        return act.astype(np.float32), state


def venv(n: int) -> DummyVecEnv:
    return DummyVecEnv([lambda: HoldingEnv(obs="w", max_steps=3)] * n)


def test_closed_records_what_the_env_produced() -> None:
    model = RecordingModel()
    records = run_episodes(model, venv(2), 100, 2)
    assert [r.seed for r in records] == [100, 101]
    assert all(len(r.observations) == 4 and len(r.linking) == 4 for r in records)
    for t in range(3):
        for i in range(2):
            np.testing.assert_array_equal(model.fed[t]["writhe"][i],
                                          records[i].observations[t]["writhe"])
    np.testing.assert_array_equal(records[0].observations[-1]["writhe"],
                                  records[0].final_obs["writhe"])


def test_open_feeds_the_first_observation_every_step() -> None:
    closed = run_episodes(RecordingModel(), venv(2), 100, 2)
    model = RecordingModel()
    records = run_episodes(model, venv(2), 100, 2, feed="open")
    for t in range(3):
        np.testing.assert_array_equal(model.fed[t]["writhe"], model.fed[0]["writhe"])
    np.testing.assert_array_equal(records[0].first_obs["writhe"], closed[0].first_obs["writhe"])
    # the env itself still moves: the observations it produced change after the first step
    assert not np.array_equal(records[0].observations[2]["writhe"],
                              records[0].observations[0]["writhe"])


def test_shuffled_feeds_another_episodes_observations() -> None:
    closed = run_episodes(RecordingModel(), venv(3), 100, 3)
    replay = [r.observations for r in closed]
    model = RecordingModel()
    run_episodes(model, venv(3), 100, 3, feed="shuffled", replay=replay)
    for t in range(3):
        for i in range(3):
            np.testing.assert_array_equal(model.fed[t]["writhe"][i],
                                          replay[(i + 1) % 3][t]["writhe"])


def test_bad_feed_is_refused() -> None:
    with pytest.raises(ValueError, match="feed='blind' is not known"):
        run_episodes(RecordingModel(), venv(1), 0, 1, feed="blind")
    with pytest.raises(ValueError, match="needs the closed-loop observations"):
        run_episodes(RecordingModel(), venv(1), 0, 1, feed="shuffled")


@pytest.mark.parametrize("feed", ["closed", "shuffled"])
def test_fresh_episodes_are_the_same_in_subprocesses_and_in_process(feed: str) -> None:
    """``vec_env`` lays the envs out: subprocess and in-process envs give the same episodes
    (Γ, success and every observation), fed the policy's own or another episode's views."""
    from wam.agents.factory import fresh_episodes

    kwargs = {"obs": "wl", "max_steps": 3}
    replay = [r.observations for r in fresh_episodes(RecordingModel(), kwargs, 2, 40, 3,
                                                     kind="dummy")]
    got = {kind: fresh_episodes(RecordingModel(), kwargs, 2, 40, 3, feed, replay, kind)
           for kind in ("subproc", "dummy")}
    for a, b in zip(got["subproc"], got["dummy"], strict=True):
        assert (a.seed, a.linking, a.success) == (b.seed, b.linking, b.success)
        for x, y in zip(a.observations, b.observations, strict=True):
            assert x.keys() == y.keys()
            for key in x:
                np.testing.assert_array_equal(x[key], y[key])
    assert len({r.linking[-1] for r in got["dummy"]}) == 3  # the episodes differ


def test_an_unknown_env_layout_is_named() -> None:
    from wam.agents.factory import make_vec_env

    with pytest.raises(ValueError, match=r"^vec_env='threads' is not known; allowed: subproc"):
        make_vec_env({"obs": "w"}, 2, 0, "threads")


def test_fresh_draws_are_the_episodes_draws() -> None:
    """What ``fresh_draws`` replays is what ``fresh_episodes``' episodes recorded at their end,
    episode by episode (three episodes, two envs: seeded in chunks); other seeds draw others."""
    from wam.agents.factory import fresh_draws, fresh_episodes

    kwargs = {"obs": "w", "max_steps": 2}
    records = fresh_episodes(RecordingModel(), kwargs, 2, 70, 3, kind="dummy")
    draws = fresh_draws(kwargs, 70, 3)
    assert draws == [r.final_info["domain"] for r in records]
    assert len({d["offset_x"] for d in draws}) == 3
    assert fresh_draws(kwargs, 71, 2) == draws[1:]          # seed first_seed + k
    assert fresh_draws(kwargs, 90, 1)[0]["offset_x"] != draws[0]["offset_x"]
