"""Per-seed rows of a protocol beyond Table II's mean: does the policy look (the open-loop
gap), the generalisation grid's means, and the values the orderings pair seed by seed.

* The open-loop gap of a run: closed-loop success minus open-loop success (points, the same
  episodes) — on Table II's conditions from ``eval/controls.csv`` (``protocols=[controls]``,
  ``wam.protocols.controls.gaps``; mean over the conditions), on the grid's drift conditions
  (``i_drift``, ``e_drift``) from ``eval/generalization.csv``. A policy that acts on what it
  sees loses success open loop; one that plays a fixed motion does not.
* The grid's means of a run: closed-loop success over the reachable conditions of each kind
  (``generalization.seed_means``; a condition out of reach counts in none).
* Every number is a distribution over seeds (``stats.distribution``); a run without the file
  contributes nothing, and a protocol none of whose runs has it is ``not evaluated``.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import pandas as pd

from . import fmt
from .collect import Collection
from .stats import distribution

TABLE2 = ("standard", "slim", "stout", "floating")
DRIFT = ("i_drift", "e_drift")
GRID_KINDS = ("interpolation", "extrapolation", "grid")
EVALUATE = fmt.EVALUATE_CONTROLS


def controls_gap(frame: pd.DataFrame) -> float:
    """A run's open-loop gap on Table II's conditions: the mean over the conditions of its
    ``eval/controls.csv`` of closed − open success (points)."""
    from wam.protocols.controls import gaps

    table = gaps(frame[frame["condition"].isin(TABLE2)])
    return float(table["gap"].mean()) if len(table) else float("nan")


def controls_by_seed(collection: Collection, group: str) -> dict[int, float]:
    """``{seed: open-loop gap on Table II's conditions}`` of a group's complete runs that have
    ``eval/controls.csv``."""
    runs = collection.complete_runs
    runs = runs[runs["group"] == group]
    csvs = {int(s): Path(collection.root) / p / "eval" / "controls.csv"
            for p, s in zip(runs["path"], runs["seed"], strict=True)}
    return {s: controls_gap(pd.read_csv(c)) for s, c in csvs.items() if c.is_file()}


def drift_by_seed(seeds: pd.DataFrame, group: str) -> dict[int, float]:
    """``{seed: open-loop gap on the drift conditions}`` (mean over ``DRIFT``) of a group's
    runs whose grid has the open-loop control (``generalization.per_seed`` rows)."""
    if seeds.empty or "gap_open" not in seeds:
        return {}
    mine = seeds[(seeds["group"] == group) & seeds["condition"].isin(DRIFT)]
    gaps = mine.dropna(subset=["gap_open"]).groupby("seed")["gap_open"].mean()
    return {int(s): float(v) for s, v in gaps.items()}


def table2_by_seed(success: pd.DataFrame, group: str) -> dict[int, float]:
    """``{seed: success (%) mean over Table II's four conditions}`` of a group (seeds that
    have all four)."""
    rows = success[(success["group"] == group) & success["condition"].isin(TABLE2)]
    per = rows.groupby(["seed", "condition"])["success"].mean().unstack("condition")
    per = per.dropna() if per.shape[1] == len(TABLE2) else per.iloc[0:0]
    return {int(s): 100.0 * float(v) for s, v in per.mean(axis=1).items()}


def protocol_rows(collection: Collection, groups: Mapping[str, str],
                  grid: tuple[pd.DataFrame, pd.DataFrame]) -> dict[str, Any]:
    """A protocol's rows of this module.

    Args:
        collection: the runs (``collect``).
        groups: ``{obs: group}`` of the protocol.
        grid: ``(generalization.per_seed rows, generalization.seed_means rows)`` of every run.

    Returns:
        ``looks: {obs: {table2, drift: dist}}``, ``grid: {obs: {interpolation,
        extrapolation, grid: dist}}`` and ``by_seed: {"table2" | "grid": {obs: {seed:
        value}}}`` (the orderings' inputs).
    """
    per_seed, means = grid
    out: dict[str, Any] = {"looks": {}, "grid": {}, "by_seed": {"table2": {}, "grid": {}}}
    for obs, group in groups.items():
        out["looks"][obs] = {"table2": distribution(controls_by_seed(collection, group)),
                             "drift": distribution(drift_by_seed(per_seed, group))}
        mine = means[means["group"] == group] if len(means) else means
        by_kind = {k: {int(s): float(v) for s, v in zip(g["seed"], g["success"], strict=True)}
                   for k, g in mine.groupby("kind")} if len(mine) else {}
        out["grid"][obs] = {k: distribution(by_kind.get(k, {})) for k in GRID_KINDS}
        out["by_seed"]["table2"][obs] = table2_by_seed(collection.success, group)
        out["by_seed"]["grid"][obs] = by_kind.get("grid", {})
    return out


def lines(results: Mapping[str, Any]) -> list[str]:
    """The main page's section: per protocol and observation the open-loop gap on Table II's
    conditions and on the grid's drift conditions, distributions over seeds."""
    from .protocols import LABELS
    from .summary import dist_cell
    from .tables import OBS_LABELS

    rows = []
    for name, res in (results.get("protocols") or {}).items():
        for obs, gap in (res.get("looks") or {}).items():
            rows.append(f"| {LABELS.get(name, name)} | {OBS_LABELS.get(obs, obs)} | "
                        + " | ".join(dist_cell(gap[k], 1) if gap[k] else "not evaluated"
                                     for k in ("table2", "drift")) + " |")
    if not rows:
        return []
    return ["## Does it look? — the open-loop control", "",
            "Closed-loop minus open-loop success (points, the same episodes; open loop: the "
            "episode's first observation fed at every step), per seed, then mean [95 % "
            "interval], IQM over seeds. A policy that acts on what it sees loses success open "
            "loop; one that plays a fixed motion does not (target for W+L: ≥ 20 points). "
            f"Table II's conditions ({', '.join(TABLE2)}): `eval/controls.csv`; the grid's "
            f"drift conditions ({', '.join(DRIFT)}): `eval/generalization.csv`.", "",
            "| protocol | obs | Table II conditions | drift conditions |", "|---|---|---|---|",
            *rows, ""]
