"""``results.json``: the report's numbers, machine-readable (``results_dict``).

Statistics come from ``tables`` and ``transport_stats``; which runs each number is over is
decided by ``groups`` (one config per curve, per Table II condition, per noise curve and per
transport table: never two configs pooled).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import pandas as pd

from .collect import Collection, missing_runs, sigma_key
from .fmt import json_num as _num
from .groups import shown
from .paper import PaperReference, load_paper_reference
from .tables import (
    CONDITIONS,
    OBS_ORDER,
    PAPER_SIGMAS,
    _obs_sorted,
    noise_curves,
    online_curves,
    reward_curves,
    select_runs,
    success_table,
)
from .transport_stats import transport_results


def _list(values: Iterable[Any]) -> list[float | None]:
    return [_num(v) for v in values]


def parse_seeds(text: str) -> list[int]:
    """Parse ``0-4`` / ``0,2,3`` / ``3`` into a sorted list of seeds; ValueError if malformed."""
    seeds: set[int] = set()
    for part in text.split(","):
        part = part.strip()
        if not part:
            raise ValueError(f"empty item in {text!r}")
        if "-" in part:
            lo_s, _, hi_s = part.partition("-")
            if not (lo_s.isdigit() and hi_s.isdigit()):
                raise ValueError(f"{part!r} is not a range like 0-4")
            lo, hi = int(lo_s), int(hi_s)
            if lo > hi:
                raise ValueError(f"range {part!r} is descending")
            seeds.update(range(lo, hi + 1))
        elif part.isdigit():
            seeds.add(int(part))
        else:
            raise ValueError(f"{part!r} is not a non-negative integer")
    return sorted(seeds)


def results_dict(
    collection: Collection,
    paper: PaperReference | None = None,
    expected_obs: Sequence[str] = OBS_ORDER,
    expected_seeds: Sequence[int] = range(5),
    scenario: str = "upright",
    body: str = "standard",
    sigma: float = 0.0,
) -> dict[str, Any]:
    """Machine-readable results (the content of results.json).

    Keys: ``success`` {condition: {mean, std, n_batches, n_episodes, paper_mean, paper_std} or
    null}, ``noise`` {σ: [mean Γ_U per step] or null}, ``noise_ci95`` {σ: {lower, upper, n}},
    ``online_eval`` {obs: {episodes, linking, lower, upper, n_seeds} or null}, ``training``
    {obs: {...} or null}, ``transport`` {task label: {body: {n, self_support_pct,
    gamma_success_pct, held_pct, held_given_gamma_pct, corr_linking_held}}} (a lift per
    self-support, see :func:`transport_results`; tasks without data omitted, ``{}`` when none),
    ``runs`` {expected, found, missing, incomplete}, ``groups`` (the config of every curve,
    condition, noise curve and transport task, ``groups.shown``), ``null_means``.
    The paper's five conditions, four σ and three obs are always present as keys (null = no data);
    extra ones with data are added.
    """
    paper = load_paper_reference() if paper is None else paper
    collection = shown(collection, scenario, body, sigma)
    curve_of = {g: k for k, g in collection.shown_groups["training"].items()}
    expected_obs = list(expected_obs)
    expected_seeds = list(expected_seeds)

    table = success_table(collection.success, paper)
    success: dict[str, Any] = dict.fromkeys(CONDITIONS)
    for row in table.itertuples():
        success[row.condition] = {
            "mean": _num(row.mean),
            "std": _num(row.std),
            "n_batches": int(row.n_batches),
            "n_episodes": int(row.n_episodes),
            "paper_mean": _num(row.paper_mean),
            "paper_std": _num(row.paper_std),
        }

    curves = noise_curves(collection.noise)
    noise: dict[str, Any] = dict.fromkeys(PAPER_SIGMAS)
    noise_ci: dict[str, Any] = dict.fromkeys(PAPER_SIGMAS)
    for s, group in curves.groupby("sigma", sort=True):
        group = group.sort_values("step")
        key = sigma_key(s)
        noise[key] = _list(group["mean"])
        noise_ci[key] = {
            "steps": [int(v) for v in group["step"]],
            "lower": _list(group["lower"]),
            "upper": _list(group["upper"]),
            "n": int(group["n"].min()),
        }

    obs_keys = _obs_sorted([*OBS_ORDER, *expected_obs])
    online: dict[str, Any] = dict.fromkeys(obs_keys)
    oc = online_curves(select_runs(collection.online_eval, scenario, body, sigma))
    for obs, group in oc.groupby("obs", sort=False):
        group = group.sort_values("episode")
        online[obs] = {
            "episodes": [int(v) for v in group["episode"]],
            "linking": _list(group["mean"]),
            "lower": _list(group["lower"]),
            "upper": _list(group["upper"]),
            "n_seeds": int(group["n"].max()),
        }

    training: dict[str, Any] = dict.fromkeys(obs_keys)
    complete = select_runs(collection.complete_runs, scenario, body, sigma)
    complete = complete.assign(obs=complete["group"].map(curve_of).fillna(complete["obs"]))
    episodes = select_runs(collection.episodes, scenario, body, sigma)
    rc = reward_curves(episodes)
    per_run_reward = (episodes.groupby(["obs", "path"])["reward_mean"].mean()
                      if not episodes.empty else pd.Series(dtype=float))
    for obs, group in complete.groupby("obs", sort=False):
        curve = rc[rc["obs"] == obs].sort_values("episode")
        areas = per_run_reward[obs] if obs in per_run_reward.index.get_level_values(0) \
            else pd.Series(dtype=float)
        training[obs] = {
            "n_seeds": int(len(group)),
            "seeds": sorted(int(s) for s in group["seed"]),
            "reward_curve_mean": _num(areas.mean()),
            "reward_curve_std": _num(areas.std()),
            "success_rate_mean": _num(group["success_rate"].mean()),
            "success_rate_std": _num(group["success_rate"].std()),
            "final_linking_mean": _num(group["final_linking_mean"].mean()),
            "final_reward_smoothed": _num(curve["mean"].iloc[-1]) if not curve.empty else None,
            "wall_time_s_mean": _num(group["wall_time_s"].mean()),
        }

    missing = missing_runs(collection, expected_obs, expected_seeds, scenario, body, sigma)
    n_expected = len(expected_obs) * len(expected_seeds)
    incomplete = [f"{r.path}: {r.status}" for r in collection.runs.itertuples() if not r.complete]
    return {
        "paper_source": paper.get("source"),
        "condition": {"scenario": scenario, "body": body, "sigma": float(sigma)},
        "success": success,
        "noise": noise,
        "noise_ci95": noise_ci,
        "online_eval": online,
        "training": training,
        "transport": transport_results(collection.transport),
        "runs": {
            "expected": n_expected,
            "found": n_expected - len(missing),
            "complete_total": int(collection.runs["complete"].sum()),
            "missing": missing,
            "incomplete": incomplete,
        },
        "groups": collection.shown_groups,
        "null_means": "no data for this condition / sigma / observation type (not run or not "
        "evaluated); nothing is imputed",
    }
