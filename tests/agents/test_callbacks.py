"""The curriculum schedule of the training callback (``wam.agents.callbacks``)."""

from __future__ import annotations

import json
import time
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import pytest

from wam.agents.callbacks import TrainingMonitor, curriculum_difficulty
from wam.agents.logs import EPISODE_FIELDS, episode_fields


class FakeVecEnv:
    """Records the ``env_method`` calls a callback makes."""

    num_envs = 2

    def __init__(self) -> None:
        self.calls: list[tuple[str, tuple[Any, ...]]] = []

    def env_method(self, name: str, *args: Any) -> list[None]:
        """Record the call.

        Args:
            name: the method.
            *args: its arguments.

        Returns:
            One ``None`` per env.
        """
        self.calls.append((name, args))
        return [None] * self.num_envs


@pytest.mark.parametrize(("episodes", "expected"), [
    (0, 0.0), (25, 0.25), (50, 0.5), (99, 0.99), (100, 1.0), (150, 1.0), (200, 1.0)])
def test_difficulty_rises_linearly_over_the_curriculum(episodes: int, expected: float) -> None:
    """``curriculum=0.5`` of 200 episodes: 0 → 1 over the first 100, then 1."""
    assert curriculum_difficulty(episodes, 200, 0.5) == pytest.approx(expected)


def test_no_curriculum_is_full_difficulty() -> None:
    assert curriculum_difficulty(0, 200, 0.0) == 1.0


def monitor(tmp_path: Path, curriculum: float, start: int = 0) -> TrainingMonitor:
    """A monitor of a 200-episode run on a fake VecEnv, without the SB3 model around it (no
    checkpoint falls due)."""
    m = TrainingMonitor(tmp_path, 200, start, 10_000, 10, None, 0.0, lambda: False, False,
                        curriculum)
    venv = FakeVecEnv()
    m.model = SimpleNamespace(num_timesteps=0, get_env=lambda: venv)  # type: ignore[assignment]
    return m


def test_each_rollout_sets_the_difficulty_of_its_episode_count(tmp_path: Path) -> None:
    m = monitor(tmp_path, 0.5)
    venv: Any = m.training_env
    seen = []
    for episodes in (0, 20, 20, 60, 100, 140):
        m.episodes = episodes
        m._on_rollout_start()
        seen.append(m.difficulty)
    assert seen == pytest.approx([0.0, 0.2, 0.2, 0.6, 1.0, 1.0])
    # called only when the difficulty changes, with the difficulty only
    assert venv.calls == [("set_difficulty", (d,)) for d in (0.0, 0.2, 0.6, 1.0)]


def test_a_resumed_run_continues_the_schedule(tmp_path: Path) -> None:
    m = monitor(tmp_path, 0.5, start=80)
    m._on_rollout_start()
    assert m.training_env.calls == [("set_difficulty", (0.8,))]  # type: ignore[attr-defined]


def test_without_a_curriculum_the_envs_are_left_alone(tmp_path: Path) -> None:
    m = monitor(tmp_path, 0.0)
    for episodes in (0, 100):
        m.episodes = episodes
        m._on_rollout_start()
    assert m.training_env.calls == []  # type: ignore[attr-defined]


def test_episodes_csv_gets_a_difficulty_column_with_a_curriculum_only() -> None:
    assert episode_fields() == EPISODE_FIELDS and "difficulty" not in EPISODE_FIELDS
    assert episode_fields(True) == [*EPISODE_FIELDS, "difficulty"]
    assert episode_fields(False, True) == [*EPISODE_FIELDS, "noise_sigma"]
    assert episode_fields(True, True) == [*EPISODE_FIELDS, "noise_sigma", "difficulty"]


def test_checkpoints_keep_the_episodes_the_run_was_resumed_at(tmp_path: Path) -> None:
    from wam.agents.callbacks import save_checkpoint

    class Model:
        num_timesteps = 320

        def save(self, path: Path) -> None:
            Path(path).write_bytes(b"weights")

    save_checkpoint(Model(), tmp_path, 32, 1.5)
    state = json.loads((tmp_path / "state.json").read_text())
    assert state == {"episodes": 32, "timesteps": 320, "wall_time": 1.5,
                     "checkpoint": "episode_000032.zip", "resumed_at": []}
    m = TrainingMonitor(tmp_path, 200, 48, 16, 10, None, 0.0, lambda: False, False, 0.0,
                        [16, 48])
    m.model = Model()  # type: ignore[assignment]
    m.t0 = time.perf_counter()  # set when training starts
    m.rollout_start_episodes = 64
    m.checkpoint()
    state = json.loads((tmp_path / "checkpoints" / "state.json").read_text())
    assert state["episodes"] == 64 and state["resumed_at"] == [16, 48]
