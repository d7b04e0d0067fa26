"""Deterministic episodes of a recurrent policy: Γ after every step and the final hold.

Used by the online evaluation during training, the final success rate, and ``wam.evaluate``.
Episodes run in lock-step on a VecEnv (all have the same fixed length); episode ``k`` of a call
is reset with seed ``first_seed + k``, so the numbers depend only on the policy and the seeds.

The *controls* of the generalisation protocol feed the policy something else than what it
sees, on the same episodes: ``open`` — the episode's first observation at every step (the
policy acts on where the person was at the start, blind to what happens after); ``shuffled`` —
at step ``t`` the observation of step ``t`` of *another* episode (a closed-loop ``replay``), so
the policy sees a plausible but unrelated scene. What the policy loses under a control is its
use of perception.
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
    observations: list[dict[str, np.ndarray]]


FEEDS = ("closed", "open", "shuffled")
"""What the policy is fed: its own observations, its episode's first one, another episode's."""


def run_episodes(model: RecurrentPPO, venv: VecEnv, first_seed: int, n_episodes: int,
                 feed: str = "closed",
                 replay: list[list[dict[str, np.ndarray]]] | None = None) -> list[EpisodeRecord]:
    """``n_episodes`` deterministic episodes, ``venv.num_envs`` at a time.

    Args:
        model: the policy.
        venv: the envs (all with the same fixed episode length).
        first_seed: episode ``k`` is reset with seed ``first_seed + k``.
        n_episodes: how many episodes.
        feed: ``closed`` (the policy's own observations), ``open`` or ``shuffled`` (see the
            module docstring).
        replay: for ``shuffled``: the observation sequences of closed-loop episodes; episode
            ``k`` is fed those of episode ``(k + 1) % len(replay)``.

    Returns:
        One record per episode; ``observations`` are what the env produced (not what was fed).
    """
    if feed not in FEEDS:
        raise ValueError(f"feed={feed!r} is not known; allowed: {', '.join(FEEDS)}")
    if feed == "shuffled" and not replay:
        raise ValueError("feed='shuffled' needs the closed-loop observations (replay)")
    records: list[EpisodeRecord] = []
    n = venv.num_envs
    for start in range(0, n_episodes, n):
        venv.seed(first_seed + start)
        obs = venv.reset()
        assert isinstance(obs, dict)
        linking = [[float(info["linking"])] for info in venv.reset_infos]
        first = {k: v.copy() for k, v in obs.items()}
        seen: list[list[dict[str, np.ndarray]]] = [[{k: v[i].copy() for k, v in obs.items()}]
                                                   for i in range(n)]
        states, starts = None, np.ones(n, dtype=bool)
        done = np.zeros(n, dtype=bool)
        final_info: list[dict] = [{} for _ in range(n)]
        final_obs: list[dict] = [{} for _ in range(n)]
        t = 0
        while not done.all():
            fed = _fed(feed, obs, first, replay, start, t, n)
            action, states = model.predict(fed, state=states, episode_start=starts,
                                           deterministic=True)
            obs, _, dones, infos = venv.step(action)
            assert isinstance(obs, dict)
            starts = dones
            t += 1
            for i in np.flatnonzero(~done):
                linking[i].append(float(infos[i]["linking"]))
                if dones[i]:
                    done[i] = True
                    final_info[i] = infos[i]
                    final_obs[i] = infos[i]["terminal_observation"]
                    seen[i].append(final_obs[i])
                else:
                    seen[i].append({k: v[i].copy() for k, v in obs.items()})
        for j in range(min(n, n_episodes - start)):
            records.append(EpisodeRecord(
                seed=first_seed + start + j, linking=linking[j],
                success=bool(final_info[j].get("success", False)), final_info=final_info[j],
                first_obs={k: v[j] for k, v in first.items()}, final_obs=final_obs[j],
                observations=seen[j]))
    return records


def _fed(feed: str, obs: dict[str, np.ndarray], first: dict[str, np.ndarray],
         replay: list[list[dict[str, np.ndarray]]] | None, start: int, t: int,
         n: int) -> dict[str, np.ndarray]:
    """The batch of observations the policy is given at step ``t`` under ``feed``."""
    if feed == "closed":
        return obs
    if feed == "open":
        return first
    assert replay is not None
    donors = [replay[(start + i + 1) % len(replay)] for i in range(n)]
    return {k: np.stack([d[min(t, len(d) - 1)][k] for d in donors]) for k in obs}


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

