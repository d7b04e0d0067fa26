"""``results.json``: the report's numbers, machine-readable (``results_dict``).

Statistics come from ``tables`` and ``transport_stats``; which runs each number is over is
decided by ``groups`` (one config per curve, per Table II condition, per noise curve and per
transport table: never two configs pooled).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from . import generalization, looks
from .collect import Collection, missing_runs, sigma_key
from .fmt import json_num as _num
from .groups import shown
from .paper import PaperReference, load_paper_reference
from .stats import distribution, ordering_verdict, paired_difference
from .tables import (
    CONDITIONS,
    OBS_ORDER,
    PAPER_SIGMAS,
    SUCCESS_THRESHOLD,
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


TABLE2 = ("standard", "slim", "stout", "floating")
"""The upright Table II conditions whose every seed is a claim's sample."""
NOISE_ENDS = (0.0, 0.3)
"""The noise levels the summary compares (the paper's smallest and largest σ)."""
PAIRS = (("wl", "w"), ("w", "pos"), ("wl", "pos"))


def _protocol_groups(runs: pd.DataFrame, protocol: str) -> dict[str, str]:
    """``{obs: group}`` of a protocol's compared runs: per obs the group with most seeds (then
    by name)."""
    mine = runs[runs["protocol"] == protocol]
    out: dict[str, str] = {}
    for obs, g in mine.groupby("obs", sort=False):
        counts = g.groupby("group")["seed"].nunique().sort_index()
        out[str(obs)] = str(counts.idxmax())
    return {o: out[o] for o in _obs_sorted(out)}


def _by_seed(frame: pd.DataFrame, value: str) -> dict[int, float]:
    return {int(s): float(v) for s, v in frame.groupby("seed")[value].mean().items()}


def _last_online(online: pd.DataFrame) -> dict[int, float]:
    last = online.sort_values("episode").groupby("seed").tail(1)
    return {int(s): float(v) for s, v in zip(last["seed"], last["linking"], strict=True)}


def protocol_results(collection: Collection, scenario: str = "upright", body: str = "standard",
                     sigma: float = 0.0,
                     calibration: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """Every claim of the summary as a distribution over seeds (``stats.distribution``), per
    protocol (``protocols``: ``paper``, ``recipe``), over the compared condition's runs.

    Returns:
        ``{protocol: {groups: {obs: group}, episodes, table2: {condition: dist},
        table2_batches: {condition: {mean, std, seed}} (one policy's batch s.d., the paper's
        statistic), noise: {"final_linking_<σ>", "success_<σ>", "linking_drop",
        "success_drop": dist}, online: {obs: dist}, training: {obs: {success, reward: dist}},
        looks: {obs: {table2, drift: dist}} (the open-loop gap, points), grid: {obs:
        {interpolation, extrapolation, grid: dist}} (``looks.protocol_rows``), ordering:
        {metric: {pairs: {"a-b": paired difference}, verdict}}}}`` (metrics: the final
        evaluation's ``success``, the training ``reward``, ``table2``: the mean over Table II's
        conditions, ``grid``: over the grid's reachable conditions); a protocol without runs is
        left out.
        ``calibration``: its ``grid_reach`` says which grid conditions are out of reach.
    """
    runs = select_runs(collection.complete_runs, scenario, body, sigma)
    out: dict[str, Any] = {}
    frame = generalization.collect_generalization(collection.root)
    reach = generalization.reach_of(collection.root, calibration)
    gone = set(reach["condition"][reach["reach"] == generalization.REACH[1]])
    grid = (generalization.per_seed(frame) if len(frame) else pd.DataFrame(),
            generalization.seed_means(frame, gone))
    for protocol in ("paper", "recipe"):
        groups = _protocol_groups(runs, protocol)
        if not groups:
            continue
        wl = groups.get("wl")
        res: dict[str, Any] = {"groups": groups, "table2": {}, "table2_batches": {},
                               "noise": {}, "online": {}, "training": {}, "ordering": {}}
        mine = runs[runs["group"].isin(groups.values())]
        res["episodes"] = sorted({int(e) for e in mine["episodes_total"].dropna()})
        success = collection.success[collection.success["group"] == wl]
        for cond in TABLE2:
            rows = success[success["condition"] == cond]
            if rows.empty:
                continue
            res["table2"][cond] = distribution(
                {s: 100 * v for s, v in _by_seed(rows, "success").items()})
            first = rows[rows["seed"] == rows["seed"].min()]
            rates = 100 * first.groupby("batch")["success"].mean()
            res["table2_batches"][cond] = {"mean": float(rates.mean()),
                                           "std": float(rates.std(ddof=0)),
                                           "seed": int(first["seed"].iloc[0])}
        noise = collection.noise[collection.noise["group"] == wl]
        if not noise.empty:
            final = noise[noise["step"] == noise["step"].max()]
            final = final.assign(ok=100.0 * (final["linking"] > SUCCESS_THRESHOLD))
            at = {s: final[np.isclose(final["sigma"].astype(float), s)] for s in NOISE_ENDS}
            link = {s: _by_seed(f, "linking") for s, f in at.items()}
            ok = {s: _by_seed(f, "ok") for s, f in at.items()}
            lo, hi = NOISE_ENDS
            for s in NOISE_ENDS:
                res["noise"][f"final_linking_{s:g}"] = distribution(link[s])
                res["noise"][f"success_{s:g}"] = distribution(ok[s])
            res["noise"]["linking_drop"] = paired_difference(link[lo], link[hi])
            res["noise"]["success_drop"] = paired_difference(ok[lo], ok[hi])
        metrics: dict[str, dict[str, dict[int, float]]] = {"success": {}, "reward": {}}
        for obs, group in groups.items():
            of = mine[mine["group"] == group]
            online = collection.online_eval[collection.online_eval["group"] == group]
            res["online"][obs] = distribution(_last_online(online)) if len(online) else None
            metrics["success"][obs] = {int(s): 100 * float(v) for s, v in
                                       zip(of["seed"], of["success_rate"], strict=True)}
            eps = collection.episodes[collection.episodes["group"] == group]
            metrics["reward"][obs] = _by_seed(eps, "reward_mean") if len(eps) else {}
            res["training"][obs] = {m: distribution(v[obs]) for m, v in metrics.items()}
        rows = looks.protocol_rows(collection, groups, grid)
        res["looks"], res["grid"] = rows["looks"], rows["grid"]
        metrics.update(rows["by_seed"])
        comparable = mine["comparison"].nunique() <= 1
        for metric, values in metrics.items():
            pairs = {f"{a}-{b}": paired_difference(values[a], values[b])
                     for a, b in PAIRS if values.get(a) and values.get(b)} if comparable else {}
            verdict = ordering_verdict(list(pairs.values()) if len(pairs) == len(PAIRS) else [])
            verdict = verdict if comparable else "configs differ in more than the obs"
            res["ordering"][metric] = {"pairs": pairs, "verdict": verdict}
        out[protocol] = res
    return out
