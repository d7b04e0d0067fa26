"""Fixed observation scales measured from data, for ``algo.obs_norm=data``.

The raw topology coordinates are tiny and uneven (Writhe entries average |W| ≈ 0.0015 with a
per-entry s.d. ≈ 0.0007; Laplacian ≈ 0.08; positions ≈ 0.6 m around a fixed mean), so after the
first linear layer what an observation says about the scene is drowned by the biases. Before
training, ``measure`` runs a few episodes of the initial policy's action distribution (zero-mean
Gaussian actions with the policy's initial std) and returns per-entry means and scales; the
policy stores them as buffers (``TopologyExtractor.set_normalisation``), so evaluation,
deployment and export use exactly the training-time normalisation.

Scale per entry: ``std_entry + mean_std_of_key``. The key-level term bounds the amplification of
entries that barely move at the start pose (e.g. Writhe blocks of curves far apart) but become
large in a hold, which a pure per-entry s.d. would blow up.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from wam.envs.holding import HoldingEnv

NORM_EPISODES = 32
NORM_SEED = 7_000_000


def measure(env_kwargs: dict[str, Any], action_std: float, episodes: int = NORM_EPISODES,
            seed: int = NORM_SEED) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Per-entry ``(mean, scale)`` of each observation key over ``episodes`` episodes.

    Args:
        env_kwargs: the training env's keyword arguments (same domain, obs mode, noise).
        action_std: std of the Gaussian actions (the policy's initial std).
        episodes: episodes to sample (each gives ``max_steps + 1`` observations).
        seed: seed of the env and of the actions (the result is deterministic).

    Returns:
        ``{key: (mean, scale)}`` with arrays of the key's shape, ``scale > 0``.
    """
    env = HoldingEnv(**env_kwargs)
    rng = np.random.default_rng(seed)
    samples: dict[str, list[np.ndarray]] = {}
    try:
        for k in range(episodes):
            obs, _ = env.reset(seed=seed + k)
            done = False
            while True:
                for key, value in obs.items():
                    samples.setdefault(key, []).append(np.asarray(value, dtype=np.float64))
                if done:
                    break
                action = np.clip(rng.normal(0.0, action_std, 14), -1.0, 1.0)
                obs, _, terminated, truncated, _ = env.step(action)
                done = terminated or truncated
    finally:
        env.close()
    stats = {}
    for key, values in samples.items():
        data = np.stack(values)
        mean, std = data.mean(axis=0), data.std(axis=0)
        floor = max(float(std.mean()), 1e-8)
        stats[key] = (mean, std + floor)
    return stats
