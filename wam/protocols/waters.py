"""``water``: the success (and floating) conditions in every other water model than the run's
(``wam.sim.water``), on the same seeds as ``success.csv``: ``eval/water.csv``."""

from __future__ import annotations

import pandas as pd
from omegaconf import DictConfig
from sb3_contrib import RecurrentPPO

from wam.protocols.success import floating_conditions, success_protocol
from wam.sim.water import WATER_MODES


def water_protocol(cfg: DictConfig, model: RecurrentPPO, conditions: dict[str, dict],
                   batches: int, episodes: int, n_envs: int,
                   vec_env: str = "subproc") -> pd.DataFrame:
    """The success protocol's conditions (and floating, upright) in every other water model
    (``wam.sim.water``) than the one the run trained with, on the same seeds as
    ``success.csv``: rows ``water, condition, batch, episode, final_linking, success``."""
    groups = [conditions]
    if cfg.scenario.name == "upright":
        groups.append(floating_conditions())
    frames = [success_protocol(cfg, model, {c: {**o, "water": mode} for c, o in group.items()},
                               batches, episodes, n_envs, vec_env).assign(water=mode)
              for mode in WATER_MODES if mode != cfg.env.water for group in groups]
    columns = ["water", "condition", "batch", "episode", "final_linking", "success"]
    return pd.concat(frames, ignore_index=True)[columns]
