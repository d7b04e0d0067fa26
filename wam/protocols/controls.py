"""Does the policy look? Table II's conditions closed loop against the open-loop control.

``controls``: for every Table II condition (and ``floating``, upright) ``episodes`` episodes on
the seeds of the success protocol's first batch, each fed twice: ``closed`` (the policy's own
observations, so these rows equal batch 0 of ``success.csv``) and ``open`` (the episode's first
observation at every step, ``wam.agents.rollout.FEEDS``). A policy that acts on what it sees
loses success in ``open``; one that plays a fixed motion does not. The grid's drift conditions
carry the same controls (``generalization.csv``). Rows go to ``eval/controls.csv``.
"""

from __future__ import annotations

from typing import Any

import pandas as pd
from omegaconf import DictConfig
from sb3_contrib import RecurrentPPO

from wam.agents.factory import fresh_episodes
from wam.protocols.common import env_kwargs
from wam.protocols.success import success_seed

COLUMNS = ["condition", "feed", "episode", "final_linking", "success"]
FEEDS = ("closed", "open")


def controls_protocol(cfg: DictConfig, model: RecurrentPPO,
                      conditions: dict[str, dict[str, Any]], episodes: int, n_envs: int,
                      vec_env: str = "subproc") -> pd.DataFrame:
    """Rows ``COLUMNS``: each condition's ``episodes`` episodes closed loop and open loop.

    Args:
        cfg: the run's config.
        model: its policy.
        conditions: the success protocol's conditions, in its call order (the order fixes the
            seeds: ``success_seed(c, 0)``, as the success protocol's first batch).
        episodes: episodes per condition and feed.
        n_envs: envs at a time.
        vec_env: the envs' layout (the same numbers either way).

    Returns:
        One row per condition, feed and episode.
    """
    rows = []
    for c, (condition, overrides) in enumerate(conditions.items()):
        kwargs = env_kwargs(cfg, **overrides)
        for feed in FEEDS:
            records = fresh_episodes(model, kwargs, n_envs, success_seed(c, 0), episodes, feed,
                                     kind=vec_env)
            rows += [{"condition": condition, "feed": feed, "episode": k,
                      "final_linking": r.linking[-1], "success": int(r.success)}
                     for k, r in enumerate(records)]
    return pd.DataFrame(rows, columns=COLUMNS)


def gaps(frame: pd.DataFrame) -> pd.DataFrame:
    """Per condition: success (%) closed and open loop and the gap closed − open (points)."""
    table = frame.pivot_table(index="condition", columns="feed", values="success",
                              aggfunc="mean", sort=False) * 100.0
    table["gap"] = table["closed"] - table["open"]
    return table.reset_index()
