"""The generalisation protocol: a grid of conditions, closed loop and two open-loop controls.

Each condition of the grid (``conf/generalization/default.yaml``) is the paper's test protocol
with some keys of a training domain changed (``wam.envs.domain.Domain``). For each condition:

* ``closed``: ``episodes`` deterministic episodes with the policy's own observations;
* ``open``: the first ``control_episodes`` of them again, the episode's first observation fed at
  every step;
* ``shuffled``: the same episodes, fed the observations of another closed-loop episode of the
  condition, step by step (``wam.agents.rollout``).

closed − open is what the policy gains from perceiving what happens during the episode;
closed − shuffled what it gains from perceiving anything at all. Beside each condition the
scripted reference hold's final Γ on a still body at the placement's centre (``reachable``)
shows whether that fixed pose holds there; where it does not, the calibration searches for any
pose that does (``wam.protocols.reach``), so a condition no hold can pass is visible as such.
"""

from __future__ import annotations

from typing import Any

import pandas as pd
from omegaconf import DictConfig
from sb3_contrib import RecurrentPPO

from wam.agents.factory import env_kwargs, fresh_draws, fresh_episodes
from wam.config.evaluation import GRID_KINDS, Condition
from wam.config.evaluation import load_grid as load_grid  # the grid's schema, re-exported
from wam.envs.domain import RECORD_KEYS
from wam.protocols.reach import condition_env, fixed_offset, scripted_linking
from wam.sim.humanoid import make_params
from wam.sim.motion import MotionParams

GRID_SEED = 5_000_000
KINDS = GRID_KINDS
"""The conditions' kinds (``wam.config.GRID_KINDS``: the grid's schema and ``load_grid``)."""
COLUMNS = ["condition", "kind", "feed", "episode", "final_linking", "success"]
REACHABLE_COLUMNS = ["condition", "kind", "scripted_linking"]


def condition_kwargs(cfg: DictConfig, condition: Condition) -> dict[str, Any]:
    """The env of a condition: the run's env settings, the paper's test body and waves, no
    perception noise, and the condition's domain."""
    return env_kwargs(cfg, body=make_params("standard"), motion=MotionParams(name="waves"),
                      noise_sigma=0.0, domain=condition.domain)


def condition_seed(index: int) -> int:
    """The reset seed of episode 0 of the grid's ``index``-th condition (episode ``k``: + k)."""
    return GRID_SEED + 10_000 * index


def episode_draws(cfg: DictConfig, grid: dict[str, Condition], name: str,
                  episodes: int) -> pd.DataFrame:
    """What the domain drew for each protocol episode of condition ``name`` (placement offset,
    drift, waves, tilt: ``wam.envs.domain.RECORD_KEYS``), replayed from the episodes' reset seeds
    without stepping (``wam.agents.factory.fresh_draws``): the values the protocol's closed-loop
    and control episodes had, e.g. how far a drift carried the person.

    Args:
        cfg: the run's config (its env settings, as the protocol used them).
        grid: the grid the run was evaluated on (its order fixes the seeds).
        name: a condition of ``grid``.
        episodes: how many episodes (the first ones).

    Returns:
        Rows ``episode`` and the record's keys, one per episode.

    Raises:
        KeyError: ``name`` is not a condition of ``grid``.
    """
    if name not in grid:
        raise KeyError(f"condition {name!r} is not in the grid; allowed: {', '.join(grid)}")
    draws = fresh_draws(condition_kwargs(cfg, grid[name]), condition_seed(list(grid).index(name)),
                        episodes)
    rows = [{"episode": k, **{key: d[key] for key in RECORD_KEYS}} for k, d in enumerate(draws)]
    return pd.DataFrame(rows, columns=["episode", *RECORD_KEYS])


def generalization_protocol(cfg: DictConfig, model: RecurrentPPO,
                            grid: dict[str, Condition], episodes: int, control_episodes: int,
                            n_envs: int, controls: bool = True,
                            vec_env: str = "subproc") -> pd.DataFrame:
    """Rows ``COLUMNS``: every condition closed loop and, with ``controls``, open and shuffled
    on the first ``control_episodes`` seeds of the closed-loop episodes (``vec_env``: the
    envs' layout, ``wam.agents.factory.make_vec_env``; the same numbers either way)."""
    rows: list[dict[str, Any]] = []
    for c, condition in enumerate(grid.values()):
        kwargs = condition_kwargs(cfg, condition)
        seed = condition_seed(c)
        closed = fresh_episodes(model, kwargs, n_envs, seed, episodes, kind=vec_env)
        runs = {"closed": closed}
        if controls and control_episodes > 0:
            m = min(control_episodes, episodes)
            replay = [r.observations for r in closed[:m]]
            runs["open"] = fresh_episodes(model, kwargs, n_envs, seed, m, "open", kind=vec_env)
            runs["shuffled"] = fresh_episodes(model, kwargs, n_envs, seed, m, "shuffled", replay,
                                              vec_env)
        for feed, records in runs.items():
            rows += [{"condition": condition.name, "kind": condition.kind, "feed": feed,
                      "episode": k, "final_linking": r.linking[-1], "success": int(r.success)}
                     for k, r in enumerate(records)]
    return pd.DataFrame(rows, columns=COLUMNS)


def reachable(cfg: DictConfig, grid: dict[str, Condition]) -> pd.DataFrame:
    """Rows ``REACHABLE_COLUMNS``: the scripted reference hold's final Γ per condition, on a
    still body at the square's centre (or the condition's fixed offset), without drift. The
    script issues delta actions (``wam.envs.scripted``), so its env has ``action="delta"``
    whatever the run's ``env.action``: the reference is the same for every run."""
    rows = []
    for condition in grid.values():
        env = condition_env(condition.domain, dict(condition_kwargs(cfg, condition),
                                                   action="delta"))
        rows.append({"condition": condition.name, "kind": condition.kind,
                     "scripted_linking": scripted_linking(env, fixed_offset(condition.domain),
                                                          GRID_SEED)})
        env.close()
    return pd.DataFrame(rows, columns=REACHABLE_COLUMNS)


def summarise(frame: pd.DataFrame) -> pd.DataFrame:
    """Per condition: success (%) and mean final Γ per feed, and the gaps closed − open and
    closed − shuffled in success points (on the control episodes' seeds)."""
    out = []
    for (condition, kind), g in frame.groupby(["condition", "kind"], sort=False):
        row: dict[str, Any] = {"condition": condition, "kind": kind}
        for feed, h in g.groupby("feed"):
            row[f"success_{feed}"] = 100.0 * h["success"].mean()
            row[f"linking_{feed}"] = h["final_linking"].mean()
        closed = g[g["feed"] == "closed"]
        for feed in ("open", "shuffled"):
            ctrl = g[g["feed"] == feed]
            if len(ctrl):
                same = closed[closed["episode"].isin(ctrl["episode"])]
                row[f"gap_{feed}"] = 100.0 * (same["success"].mean() - ctrl["success"].mean())
        out.append(row)
    return pd.DataFrame(out)
