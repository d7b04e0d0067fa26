"""``noise`` (Fig. 8): perception noise σ ∈ ``sigmas`` on the standard body, Γ after every
step: ``eval/noise.csv`` (upright only)."""

from __future__ import annotations

import pandas as pd
from omegaconf import DictConfig
from sb3_contrib import RecurrentPPO

from wam.agents.factory import fresh_episodes
from wam.protocols.common import NOISE_SEED, env_kwargs


def noise_protocol(cfg: DictConfig, model: RecurrentPPO, sigmas: list[float], episodes: int,
                   n_envs: int, vec_env: str = "subproc") -> pd.DataFrame:
    """Rows ``sigma, episode, step, linking``: Γ after every step, per perception noise σ."""
    rows = []
    for sigma in sigmas:
        kwargs = env_kwargs(cfg, noise_sigma=float(sigma), body="standard")
        for k, r in enumerate(fresh_episodes(model, kwargs, n_envs, NOISE_SEED, episodes,
                                             kind=vec_env)):
            rows += [{"sigma": float(sigma), "episode": k, "step": t, "linking": g}
                     for t, g in enumerate(r.linking)]
    return pd.DataFrame(rows)
