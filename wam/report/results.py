"""``results.json``: every number the report shows, computed once (``report_results``).

Which runs each number is over is ``groups``' (one config per curve, per Table II condition, per
noise curve and per transport task: never two configs pooled). The sections beyond the paper
compute their own key (``generalization``, ``water``, ``horizontal``, ``provenance``).

Beyond Table II's mean (``protocol_results``), per protocol and seed: does the policy look (the
open-loop gap: closed- minus open-loop success, points, the same episodes, on Table II's
conditions from ``eval/controls.csv``, on the grid's drift conditions from
``eval/generalization.csv``; a policy that acts on what it sees loses success open loop), the
grid's means over the reachable conditions, and the values the orderings pair seed by seed.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from . import generalization, horizontal, provenance, water
from .collect import Collection, missing_runs, sigma_key
from .groups import shown
from .stats import (
    CONDITIONS,
    OBS_ORDER,
    PAPER_SIGMAS,
    SUCCESS_THRESHOLD,
    PaperReference,
    distribution,
    json_num,
    load_paper_reference,
    noise_curves,
    obs_sorted,
    online_curves,
    ordering_verdict,
    paired_difference,
    reward_curves,
    select_runs,
    success_table,
)
from .transport import transport_results

TABLE2 = ("standard", "slim", "stout", "floating")
"""The upright Table II conditions whose every seed is a claim's sample."""
NOISE_ENDS = (0.0, 0.3)
"""The noise levels the summary compares (the paper's smallest and largest σ)."""
PAIRS = (("wl", "w"), ("w", "pos"), ("wl", "pos"))
DRIFT = ("i_drift", "e_drift")
GRID_KINDS = ("interpolation", "extrapolation", "grid")


def _list(values: Iterable[Any]) -> list[float | None]:
    return [json_num(v) for v in values]


def parse_seeds(text: str) -> list[int]:
    """``0-4`` / ``0,2,3`` / ``3`` as a sorted list of seeds; ValueError if malformed."""
    seeds: set[int] = set()
    for part in (p.strip() for p in text.split(",")):
        if not part:
            raise ValueError(f"empty item in {text!r}")
        if "-" in part:
            lo, _, hi = part.partition("-")
            if not (lo.isdigit() and hi.isdigit()):
                raise ValueError(f"{part!r} is not a range like 0-4")
            if int(lo) > int(hi):
                raise ValueError(f"range {part!r} is descending")
            seeds.update(range(int(lo), int(hi) + 1))
        elif part.isdigit():
            seeds.add(int(part))
        else:
            raise ValueError(f"{part!r} is not a non-negative integer")
    return sorted(seeds)


def results_dict(collection: Collection, paper: PaperReference | None = None,
                 expected_obs: Sequence[str] = OBS_ORDER, expected_seeds: Sequence[int] = range(5),
                 scenario: str = "upright", body: str = "standard", sigma: float = 0.0
                 ) -> dict[str, Any]:
    """The paper sections' numbers: ``success`` {condition: {mean, std, n_batches, n_episodes,
    paper_mean, paper_std} or null}, ``noise`` {σ: [mean Γ_U per step] or null},
    ``noise_ci95``, ``online_eval`` {obs: {episodes, linking, lower, upper, n_seeds} or null},
    ``training`` {obs: ...}, ``transport``, ``runs``, ``groups`` (``groups.shown``). The
    paper's five conditions, four σ and three obs are always keys (null: no data)."""
    paper = load_paper_reference() if paper is None else paper
    collection = shown(collection, scenario, body, sigma)
    curve_of = {g: k for k, g in collection.shown_groups["training"].items()}
    expected_obs, expected_seeds = list(expected_obs), list(expected_seeds)
    success: dict[str, Any] = dict.fromkeys(CONDITIONS)
    for row in success_table(collection.success, paper).itertuples():
        success[row.condition] = {
            "mean": json_num(row.mean), "std": json_num(row.std), "n_batches": int(row.n_batches),
            "n_episodes": int(row.n_episodes), "paper_mean": json_num(row.paper_mean),
            "paper_std": json_num(row.paper_std)}
    noise: dict[str, Any] = dict.fromkeys(PAPER_SIGMAS)
    noise_ci: dict[str, Any] = dict.fromkeys(PAPER_SIGMAS)
    for s, group in noise_curves(collection.noise).groupby("sigma", sort=True):
        group = group.sort_values("step")
        noise[sigma_key(s)] = _list(group["mean"])
        noise_ci[sigma_key(s)] = {"steps": [int(v) for v in group["step"]],
                                  "lower": _list(group["lower"]), "upper": _list(group["upper"]),
                                  "n": int(group["n"].min())}
    obs_keys = obs_sorted([*OBS_ORDER, *expected_obs])
    online: dict[str, Any] = dict.fromkeys(obs_keys)
    curves = online_curves(select_runs(collection.online_eval, scenario, body, sigma))
    for obs, group in curves.groupby("obs", sort=False):
        group = group.sort_values("episode")
        online[obs] = {"episodes": [int(v) for v in group["episode"]],
                       "linking": _list(group["mean"]), "lower": _list(group["lower"]),
                       "upper": _list(group["upper"]), "n_seeds": int(group["n"].max())}
    training: dict[str, Any] = dict.fromkeys(obs_keys)
    complete = select_runs(collection.complete_runs, scenario, body, sigma)
    complete = complete.assign(obs=complete["group"].map(curve_of).fillna(complete["obs"]))
    episodes = select_runs(collection.episodes, scenario, body, sigma)
    rc = reward_curves(episodes)
    per_run = (episodes.groupby(["obs", "path"])["reward_mean"].mean() if len(episodes)
               else pd.Series(dtype=float))
    for obs, group in complete.groupby("obs", sort=False):
        curve = rc[rc["obs"] == obs].sort_values("episode")
        areas = per_run[obs] if obs in per_run.index.get_level_values(0) else \
            pd.Series(dtype=float)
        training[obs] = {
            "n_seeds": int(len(group)), "seeds": sorted(int(s) for s in group["seed"]),
            "reward_curve_mean": json_num(areas.mean()), "reward_curve_std": json_num(areas.std()),
            "success_rate_mean": json_num(group["success_rate"].mean()),
            "success_rate_std": json_num(group["success_rate"].std()),
            "final_linking_mean": json_num(group["final_linking_mean"].mean()),
            "final_reward_smoothed": json_num(curve["mean"].iloc[-1]) if len(curve) else None,
            "wall_time_s_mean": json_num(group["wall_time_s"].mean())}
    missing = missing_runs(collection, expected_obs, expected_seeds, scenario, body, sigma)
    n_expected = len(expected_obs) * len(expected_seeds)
    return {
        "paper_source": paper.get("source"),
        "condition": {"scenario": scenario, "body": body, "sigma": float(sigma)},
        "success": success, "noise": noise, "noise_ci95": noise_ci, "online_eval": online,
        "training": training, "transport": transport_results(collection.transport),
        "runs": {"expected": n_expected, "found": n_expected - len(missing),
                 "complete_total": int(collection.runs["complete"].sum()), "missing": missing,
                 "incomplete": [f"{r.path}: {r.status}" for r in collection.runs.itertuples()
                                if not r.complete]},
        "groups": collection.shown_groups,
        "null_means": "no data for this condition / sigma / observation type (not run or not "
        "evaluated); nothing is imputed"}


def _by_seed(frame: pd.DataFrame, value: str) -> dict[int, float]:
    return {int(s): float(v) for s, v in frame.groupby("seed")[value].mean().items()}


def controls_gap(frame: pd.DataFrame) -> float:
    """A run's open-loop gap on Table II's conditions: mean over its ``eval/controls.csv``
    conditions of closed − open success (points)."""
    from wam.protocols.controls import gaps

    table = gaps(frame[frame["condition"].isin(TABLE2)])
    return float(table["gap"].mean()) if len(table) else float("nan")


def controls_by_seed(collection: Collection, group: str) -> dict[int, float]:
    """``{seed: open-loop gap on Table II's conditions}`` of a group's runs with controls."""
    rows = collection.controls[collection.controls["group"] == group]
    return {int(s): controls_gap(g) for s, g in rows.groupby("seed")} if len(rows) else {}


def drift_by_seed(seeds: pd.DataFrame, group: str) -> dict[int, float]:
    """``{seed: open-loop gap on the drift conditions}`` (``generalization.per_seed`` rows)."""
    if seeds.empty or "gap_open" not in seeds:
        return {}
    mine = seeds[(seeds["group"] == group) & seeds["condition"].isin(DRIFT)]
    return _by_seed(mine.dropna(subset=["gap_open"]), "gap_open") if len(mine) else {}


def table2_by_seed(success: pd.DataFrame, group: str) -> dict[int, float]:
    """``{seed: success (%) mean over Table II's four conditions}`` (seeds with all four)."""
    rows = success[(success["group"] == group) & success["condition"].isin(TABLE2)]
    per = rows.groupby(["seed", "condition"])["success"].mean().unstack("condition")
    per = per.dropna() if per.shape[1] == len(TABLE2) else per.iloc[0:0]
    return {int(s): 100.0 * float(v) for s, v in per.mean(axis=1).items()}


def protocol_results(collection: Collection, scenario: str = "upright", body: str = "standard",
                     sigma: float = 0.0, calibration: Mapping[str, Any] | None = None,
                     everything: Collection | None = None) -> dict[str, Any]:
    """Every claim of the summary as a distribution over seeds, per protocol (``paper``,
    ``recipe``; one without runs left out), over the compared condition's runs: ``{groups:
    {obs: group}, episodes, table2: {condition: dist}, table2_batches: {condition: {mean, std,
    seed}} (one policy's batch s.d.), noise: {final_linking_<σ>, success_<σ>, linking_drop,
    success_drop}, online: {obs: dist}, training: {obs: {success, reward}}, looks: {obs:
    {table2, drift}}, grid: {obs: {interpolation, extrapolation, grid}}, ordering: {metric:
    {pairs, verdict}}}`` (metrics success, reward, table2, grid). ``everything``: the runs the
    grid is read from (default ``collection``); ``calibration``: its ``grid_reach``."""
    runs = select_runs(collection.complete_runs, scenario, body, sigma)
    grid_runs = collection if everything is None else everything
    frame = generalization.collect_generalization(grid_runs)
    reach = generalization.reach_of(grid_runs.reachable, calibration)
    gone = set(reach["condition"][reach["reach"] == generalization.REACH[1]])
    per_seed = generalization.per_seed(frame) if len(frame) else pd.DataFrame()
    means = generalization.seed_means(frame, gone)
    out: dict[str, Any] = {}
    for protocol in ("paper", "recipe"):
        mine = runs[runs["protocol"] == protocol]
        groups = {str(o): str(g.groupby("group")["seed"].nunique().sort_index().idxmax())
                  for o, g in mine.groupby("obs", sort=False)}  # per obs: most seeds, then name
        groups = {o: groups[o] for o in obs_sorted(groups)}
        if not groups:
            continue
        res: dict[str, Any] = {"groups": groups, "table2": {}, "table2_batches": {}, "noise": {},
                               "online": {}, "training": {}, "ordering": {}, "looks": {},
                               "grid": {}}
        mine = runs[runs["group"].isin(groups.values())]
        res["episodes"] = sorted({int(e) for e in mine["episodes_total"].dropna()})
        success = collection.success[collection.success["group"] == groups.get("wl")]
        for cond in TABLE2:
            rows = success[success["condition"] == cond]
            if rows.empty:
                continue
            res["table2"][cond] = distribution({s: 100 * v for s, v in
                                                _by_seed(rows, "success").items()})
            first = rows[rows["seed"] == rows["seed"].min()]
            rates = 100 * first.groupby("batch")["success"].mean()
            res["table2_batches"][cond] = {"mean": float(rates.mean()),
                                           "std": float(rates.std(ddof=0)),
                                           "seed": int(first["seed"].iloc[0])}
        noise = collection.noise[collection.noise["group"] == groups.get("wl")]
        if not noise.empty:
            final = noise[noise["step"] == noise["step"].max()]
            final = final.assign(ok=100.0 * (final["linking"] > SUCCESS_THRESHOLD))
            at = {s: final[np.isclose(final["sigma"].astype(float), s)] for s in NOISE_ENDS}
            link = {s: _by_seed(f, "linking") for s, f in at.items()}
            ok = {s: _by_seed(f, "ok") for s, f in at.items()}
            for s in NOISE_ENDS:
                res["noise"][f"final_linking_{s:g}"] = distribution(link[s])
                res["noise"][f"success_{s:g}"] = distribution(ok[s])
            lo, hi = NOISE_ENDS
            res["noise"]["linking_drop"] = paired_difference(link[lo], link[hi])
            res["noise"]["success_drop"] = paired_difference(ok[lo], ok[hi])
        metrics: dict[str, dict[str, dict[int, float]]] = {"success": {}, "reward": {},
                                                           "table2": {}, "grid": {}}
        for obs, group in groups.items():
            of = mine[mine["group"] == group]
            online = collection.online_eval[collection.online_eval["group"] == group]
            last = online.sort_values("episode").groupby("seed").tail(1)
            res["online"][obs] = distribution(dict(zip(last["seed"], last["linking"],
                                                       strict=True))) if len(online) else None
            metrics["success"][obs] = {int(s): 100 * float(v) for s, v in
                                       zip(of["seed"], of["success_rate"], strict=True)}
            eps = collection.episodes[collection.episodes["group"] == group]
            metrics["reward"][obs] = _by_seed(eps, "reward_mean") if len(eps) else {}
            res["training"][obs] = {m: distribution(metrics[m][obs]) for m in ("success",
                                                                               "reward")}
            res["looks"][obs] = {"table2": distribution(controls_by_seed(grid_runs, group)),
                                 "drift": distribution(drift_by_seed(per_seed, group))}
            of_group = means[means["group"] == group] if len(means) else means
            by_kind = {k: {int(s): float(v) for s, v in zip(g["seed"], g["success"], strict=True)}
                       for k, g in of_group.groupby("kind")} if len(of_group) else {}
            res["grid"][obs] = {k: distribution(by_kind.get(k, {})) for k in GRID_KINDS}
            metrics["table2"][obs] = table2_by_seed(collection.success, group)
            metrics["grid"][obs] = by_kind.get("grid", {})
        comparable = mine["comparison"].nunique() <= 1
        for metric, values in metrics.items():
            pairs = {f"{a}-{b}": paired_difference(values[a], values[b])
                     for a, b in PAIRS if values.get(a) and values.get(b)} if comparable else {}
            verdict = ordering_verdict(list(pairs.values()) if len(pairs) == len(PAIRS) else [])
            res["ordering"][metric] = {"pairs": pairs, "verdict": verdict if comparable
                                       else "configs differ in more than the obs"}
        out[protocol] = res
    return out


def report_results(collection: Collection, everything: Collection, paper: PaperReference,
                   meta: Mapping[str, Any], expected_obs: Sequence[str] = OBS_ORDER,
                   expected_seeds: Sequence[int] = range(5), scenario: str = "upright",
                   body: str = "standard", sigma: float = 0.0) -> dict[str, Any]:
    """The whole of ``results.json``: the paper sections' and every section's numbers."""
    calibration = meta.get("calibration")
    out = results_dict(collection, paper, expected_obs, expected_seeds, scenario, body, sigma)
    out["protocols"] = protocol_results(collection, scenario, body, sigma, calibration,
                                        everything)
    out["generalization"] = generalization.results(everything, calibration)
    out["water"] = water.results(everything, calibration)
    out["compute"] = provenance.compute(everything)
    seeds = horizontal.results(everything)
    if seeds:
        out["horizontal_seeds"] = seeds
    return out
