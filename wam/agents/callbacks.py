"""Training-time bookkeeping: per-episode log, online evaluation, checkpoints, progress, stop.

Rows are appended to ``episodes.csv`` and ``online_eval.csv`` as they happen (flushed), so an
interrupted run keeps its history; checkpoints are taken right after a policy update, when the
weights and the episode count belong together. With a curriculum (``domain.curriculum``) the
training envs' difficulty is set from the episode count at the start of every rollout
(``curriculum_difficulty``), so it depends on the config and seed only and a resumed run
continues the same schedule.
"""

from __future__ import annotations

import csv
import time
from collections import deque
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback
from tqdm import tqdm

from wam.agents.logs import EVAL_FIELDS, episode_fields
from wam.files import atomic_path, atomic_write_json


def save_checkpoint(model: object, ckpt_dir: Path, episodes: int, wall_time: float,
                    resumed_at: Sequence[int] = ()) -> Path:
    """Write ``episode_<N>.zip`` and ``state.json`` atomically; return the zip path.
    ``resumed_at``: the episodes at which the run was resumed so far (kept in ``state.json``,
    so that a later resume and the summary know them)."""
    ckpt_dir.mkdir(parents=True, exist_ok=True)
    path = ckpt_dir / f"episode_{episodes:06d}.zip"
    with atomic_path(path) as tmp:
        model.save(tmp)  # type: ignore[attr-defined]
    state = {"episodes": episodes, "timesteps": int(model.num_timesteps),  # type: ignore[attr-defined]
             "wall_time": wall_time, "checkpoint": path.name,
             "resumed_at": [int(e) for e in resumed_at]}
    atomic_write_json(ckpt_dir / "state.json", state)
    return path


def curriculum_difficulty(episodes: int, total_episodes: int, curriculum: float) -> float:
    """The difficulty of the training domain after ``episodes`` episodes of a curriculum.

    Args:
        episodes: training episodes done.
        total_episodes: the run's budget (``train.episodes``).
        curriculum: the fraction of the budget over which the difficulty rises linearly from 0
            to 1 (``domain.curriculum``); 0: no curriculum (difficulty 1 throughout).

    Returns:
        ``min(1, episodes / (curriculum · total_episodes))``, 1 without a curriculum.
    """
    if curriculum <= 0.0:
        return 1.0
    return min(1.0, episodes / (curriculum * total_episodes))


class TrainingMonitor(BaseCallback):
    """Logs episodes, runs the online evaluation and checkpoints a RecurrentPPO run.

    Args:
        run_dir: the run directory (CSV files and ``checkpoints/`` go there).
        total_episodes: the run's budget.
        start_episode: episodes already done (after a resume).
        checkpoint_every: checkpoint period in episodes.
        eval_every: online-evaluation period in episodes (0 disables it).
        online_eval: callable returning (mean final Γ, success rate, n) for the current model.
        wall_offset: wall time already spent before a resume (s).
        should_stop: polled every step; True stops training after a checkpoint.
        progress: show a progress bar.
        curriculum: ``domain.curriculum`` (0: none; the envs' difficulty is left alone).
        noise: the domain draws the perception noise per episode (``domain.noise``; logged).
        resumed_at: the episodes at which the run was resumed, this start included (written
            into every checkpoint's ``state.json``).
    """

    def __init__(self, run_dir: Path, total_episodes: int, start_episode: int,
                 checkpoint_every: int, eval_every: int,
                 online_eval: Callable[[], tuple[float, float, int]] | None,
                 wall_offset: float, should_stop: Callable[[], bool], progress: bool,
                 curriculum: float = 0.0, resumed_at: Sequence[int] = (),
                 noise: bool = False) -> None:
        super().__init__()
        self.resumed_at = list(resumed_at)
        self.run_dir = run_dir
        self.total_episodes = total_episodes
        self.episodes = start_episode
        self.checkpoint_every, self.eval_every = checkpoint_every, eval_every
        self.online_eval = online_eval
        self.wall_offset = wall_offset
        self.should_stop = should_stop
        self.show_progress = progress
        self.next_checkpoint = (start_episode // checkpoint_every + 1) * checkpoint_every
        self.next_eval = (start_episode // max(eval_every, 1) + 1) * max(eval_every, 1)
        self.recent: deque[tuple[float, bool]] = deque(maxlen=32)
        self.stopped_early = False
        self.rollout_start_episodes = start_episode
        self.rollout_start_timesteps = 0
        self.curriculum = curriculum
        self.noise = noise
        self.difficulty: float | None = None

    # --- lifecycle ---------------------------------------------------------------------------
    def _on_training_start(self) -> None:
        self.t0 = time.perf_counter()
        n = self.training_env.num_envs
        self.ep_reward, self.ep_len = np.zeros(n), np.zeros(n, dtype=int)
        self.episodes_file = self._open("episodes.csv",
                                        episode_fields(self.curriculum > 0.0, self.noise))
        self.eval_file = self._open("online_eval.csv", EVAL_FIELDS)
        self.bar = tqdm(total=self.total_episodes, initial=self.episodes, unit="ep",
                        disable=not self.show_progress, dynamic_ncols=True)
        if self.episodes == 0 and self.online_eval is not None and self.eval_every > 0:
            self._evaluate()

    def _open(self, name: str, fields: list[str]) -> tuple:
        path = self.run_dir / name
        new = not path.exists()
        f = path.open("a", newline="", buffering=1)
        writer = csv.DictWriter(f, fieldnames=fields)
        if new:
            writer.writeheader()
        return f, writer

    def wall_time(self) -> float:
        """Seconds of training so far, across resumes."""
        return self.wall_offset + time.perf_counter() - self.t0

    def _on_step(self) -> bool:
        dones, infos = self.locals["dones"], self.locals["infos"]
        # as the learner's rollout buffer stores them (float32), whatever the env layout gives
        # (subprocess envs hand float64 on, in-process ones float32): the log is the same
        self.ep_reward += np.asarray(self.locals["rewards"], dtype=np.float32)
        self.ep_len += 1
        for i in np.flatnonzero(dones):
            self.episodes += 1
            info = infos[i]
            linking, success = float(info.get("linking", 0.0)), bool(info.get("success", False))
            self.episodes_file[1].writerow({
                "episode": self.episodes, "timesteps": self.num_timesteps,
                "reward_mean": self.ep_reward[i] / max(self.ep_len[i], 1),
                "reward_sum": self.ep_reward[i], "final_linking": linking,
                "success": int(success), "wall_time": round(self.wall_time(), 3),
                **{k: round(v, 6) for k, v in info.get("domain", {}).items()},
            })
            self.recent.append((linking, success))
            self.ep_reward[i], self.ep_len[i] = 0.0, 0
            self.bar.update(1)
        if len(dones) and dones.any() and self.recent:
            g = np.mean([r[0] for r in self.recent])
            s = np.mean([r[1] for r in self.recent])
            self.bar.set_postfix_str(f"Γ={g:.2f} success={s:.0%}")
            self.logger.record("wam/final_linking", float(g))
            self.logger.record("wam/success", float(s))
        if self.should_stop():
            self.stopped_early = True
            return False
        return True

    def _on_rollout_start(self) -> None:
        self.rollout_start_episodes = self.episodes
        self.rollout_start_timesteps = self.model.num_timesteps
        if self.curriculum > 0.0:
            d = curriculum_difficulty(self.episodes, self.total_episodes, self.curriculum)
            if d != self.difficulty:
                self.training_env.env_method("set_difficulty", d)
                self.difficulty = d
        if self.eval_every > 0 and self.online_eval is not None and self.episodes >= self.next_eval:
            self._evaluate()
            while self.next_eval <= self.episodes:
                self.next_eval += self.eval_every
        if self.episodes >= self.next_checkpoint:
            self.checkpoint()
            while self.next_checkpoint <= self.episodes:
                self.next_checkpoint += self.checkpoint_every

    def _evaluate(self) -> None:
        assert self.online_eval is not None
        linking, success_rate, n = self.online_eval()
        self.eval_file[1].writerow({"episode": self.episodes, "linking": linking,
                                    "success_rate": success_rate, "n": n})
        self.logger.record("wam/online_eval_linking", linking)

    def checkpoint(self) -> Path:
        """Save the model with the episode and step counts its weights belong to: those at the
        start of the current rollout (no update has happened since; an interrupted rollout's
        steps are dropped and redone after a resume)."""
        self.model.num_timesteps = self.rollout_start_timesteps
        return save_checkpoint(self.model, self.run_dir / "checkpoints",
                               self.rollout_start_episodes, self.wall_time(), self.resumed_at)

    def _on_training_end(self) -> None:
        self.bar.close()
        for f, _ in (self.episodes_file, self.eval_file):
            f.close()
