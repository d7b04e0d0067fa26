"""Table II: the success protocol (``success``) and the floating humanoid (``floating``).

``success``: bodies standard / slim / stout, ``batches`` × ``episodes``, waves; success = final
Γ > Γ_ref. A horizontal run is scored on its own scenario with the same bodies (``horizontal``
— the standard body —, ``horizontal-slim``, ``horizontal-stout``). ``floating``: the fixed,
tilted humanoid, same protocol (upright only). Both go to ``eval/success.csv``.
"""

from __future__ import annotations

from typing import Any

import pandas as pd
from omegaconf import DictConfig
from sb3_contrib import RecurrentPPO

from wam.agents.factory import fresh_draws, fresh_episodes
from wam.envs.domain import RECORD_KEYS
from wam.protocols.common import SUCCESS_SEED, env_kwargs
from wam.sim.humanoid import PRESETS
from wam.sim.motion import MotionParams


def table_conditions(scenario: str) -> dict[str, dict[str, Any]]:
    """The success protocol's conditions (Table II's bodies) of a scenario: name → env
    overrides. Upright: ``standard``, ``slim``, ``stout`` in waves; horizontal: its own scenario
    on the same bodies (``horizontal`` is the standard body, first, so it keeps its seeds)."""
    if scenario == "horizontal":
        return {"horizontal": {}, **{f"horizontal-{b}": {"body": b}
                                     for b in PRESETS if b != "standard"}}
    return {b: {"body": b, "motion": MotionParams(name="waves")}
            for b in ("standard", "slim", "stout")}


def floating_conditions() -> dict[str, dict[str, Any]]:
    """The ``floating`` protocol's one condition (upright only): the standard body tilted and
    fixed (``wam.sim.motion``); it runs on the standard body's seeds."""
    return {"floating": {"body": "standard", "motion": MotionParams(name="floating")}}


def success_seed(condition: int, batch: int) -> int:
    """The reset seed of the first episode of ``batch`` of the ``condition``-th condition of a
    success-protocol call (episode ``k`` has this ``+ k``)."""
    return SUCCESS_SEED + 100_000 * condition + 1000 * batch


def success_draws(cfg: DictConfig, conditions: dict[str, dict], batches: int,
                  episodes: int) -> pd.DataFrame:
    """What the paper's test domain drew for each episode of ``success_protocol`` (placement
    offset and wave phase: ``wam.envs.domain.RECORD_KEYS``), replayed from the reset seeds
    without stepping (``wam.agents.factory.fresh_draws``): they say where a condition's episodes
    fail without re-running them.

    Args:
        cfg: the run's config.
        conditions: the conditions, in the order of the protocol call (it fixes the seeds).
        batches: batches per condition.
        episodes: episodes per batch.

    Returns:
        Rows ``condition, batch, episode`` and the record's keys, in ``success.csv``'s order.
    """
    rows = [{"condition": condition, "batch": b, "episode": k,
             **{key: drawn[key] for key in RECORD_KEYS}}
            for c, (condition, overrides) in enumerate(conditions.items())
            for b in range(batches)
            for k, drawn in enumerate(fresh_draws(env_kwargs(cfg, **overrides),
                                                  success_seed(c, b), episodes))]
    return pd.DataFrame(rows, columns=["condition", "batch", "episode", *RECORD_KEYS])


def success_protocol(cfg: DictConfig, model: RecurrentPPO, conditions: dict[str, dict],
                     batches: int, episodes: int, n_envs: int,
                     vec_env: str = "subproc") -> pd.DataFrame:
    """Rows ``condition, batch, episode, final_linking, success`` for each condition
    (``vec_env``: the envs' layout, ``wam.agents.factory.make_vec_env``; the same numbers)."""
    rows = []
    for c, (condition, overrides) in enumerate(conditions.items()):
        kwargs = env_kwargs(cfg, **overrides)
        for b in range(batches):
            seed = success_seed(c, b)
            for k, r in enumerate(fresh_episodes(model, kwargs, n_envs, seed, episodes,
                                                 kind=vec_env)):
                rows.append({"condition": condition, "batch": b, "episode": k,
                             "final_linking": r.linking[-1], "success": int(r.success)})
    return pd.DataFrame(rows)
