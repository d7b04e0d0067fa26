"""Deterministic episodes of a recurrent policy: Γ after every step and the final hold.

Used by the online evaluation during training, the final success rate, and ``wam.evaluate``.
Episodes run in lock-step on a VecEnv (all have the same fixed length); episode ``k`` of a call
is reset with seed ``first_seed + k``, so the numbers depend only on the policy and the seeds.
"""

from __future__ import annotations

from dataclasses import dataclass

import gymnasium as gym
import numpy as np
from sb3_contrib import RecurrentPPO
from stable_baselines3.common.vec_env import VecEnv


@dataclass
class EpisodeRecord:
    """One deterministic episode: Γ at steps 0..T, final info, first and final observations."""

    seed: int
    linking: list[float]
    success: bool
    final_info: dict
    first_obs: dict[str, np.ndarray]
    final_obs: dict[str, np.ndarray]


def run_episodes(model: RecurrentPPO, venv: VecEnv, first_seed: int,
                 n_episodes: int) -> list[EpisodeRecord]:
    """``n_episodes`` deterministic episodes, ``venv.num_envs`` at a time."""
    records: list[EpisodeRecord] = []
    n = venv.num_envs
    for start in range(0, n_episodes, n):
        venv.seed(first_seed + start)
        obs = venv.reset()
        assert isinstance(obs, dict)
        linking = [[float(info["linking"])] for info in venv.reset_infos]
        first = {k: v.copy() for k, v in obs.items()}
        states, starts = None, np.ones(n, dtype=bool)
        done = np.zeros(n, dtype=bool)
        final_info: list[dict] = [{} for _ in range(n)]
        final_obs: list[dict] = [{} for _ in range(n)]
        while not done.all():
            action, states = model.predict(obs, state=states, episode_start=starts,
                                           deterministic=True)
            obs, _, dones, infos = venv.step(action)
            starts = dones
            for i in np.flatnonzero(~done):
                linking[i].append(float(infos[i]["linking"]))
                if dones[i]:
                    done[i] = True
                    final_info[i] = infos[i]
                    final_obs[i] = infos[i]["terminal_observation"]
        for i in range(min(n, n_episodes - start)):
            records.append(EpisodeRecord(
                seed=first_seed + start + i, linking=linking[i],
                success=bool(final_info[i].get("success", False)), final_info=final_info[i],
                first_obs={k: v[i] for k, v in first.items()}, final_obs=final_obs[i]))
    return records


def deterministic_episode(model: RecurrentPPO, env: gym.Env, seed: int,
                          options: dict | None = None) -> tuple[dict, dict, dict, dict]:
    """One deterministic episode on a single (non-vector) env, carrying the LSTM state.

    Returns ``(first_obs, first_info, final_obs, final_info)``; the env is left at the end of
    the episode (to render it, or to go on simulating, e.g. a transport).
    """
    obs, info = env.reset(seed=seed, options=options)
    first_obs, first_info = obs, info
    states, start = None, np.ones(1, dtype=bool)
    terminated = truncated = False
    while not (terminated or truncated):
        action, states = model.predict(obs, state=states, episode_start=start,
                                       deterministic=True)
        obs, _, terminated, truncated, info = env.step(action)
        start = np.zeros(1, dtype=bool)
    return first_obs, first_info, obs, info

