"""The cost and provenance page: the report's own provenance, missing or failed runs, stale
findings, the scene calibration, the chain's wall time, the compute the runs recorded, the
evaluation commands and every run folder against the pinned versions.

The recorded compute (``compute``) sums what every run below the root recorded: its training
wall time (``summary.json``, the final evaluation included) and that of every evaluation call
that wrote its ``eval/`` (``wam.provenance.eval_calls``): single-process times on the machine
that made them, often taken while other jobs ran, summed serially — an estimate of the chain's
cost (``reproduction.json`` measures the chain as a whole), not a measurement of it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import pandas as pd

from wam.calibrate import POLICIES
from wam.provenance import off_pins, pinned_versions

from .collect import Collection, failed_runs
from .page import Context, Page, num, report_groups, table, text, unique
from .stats import SUCCESS_THRESHOLD
from .targets import load_targets, stale_lines

COLUMNS = ["experiment", "runs", "train_s", "eval_s", "eval_calls"]


def _seconds(value: Any) -> float:
    try:
        out = float(value)
    except (TypeError, ValueError):
        return 0.0
    return out if math.isfinite(out) else 0.0


def recorded_compute(collection: Collection) -> pd.DataFrame:
    """Per experiment (first appearance first): complete runs, summed training and evaluation
    wall time (s), evaluation calls; empty without runs."""
    rows: dict[str, dict[str, Any]] = {}
    for r in collection.complete_runs.itertuples():
        row = rows.setdefault(r.experiment, {"experiment": r.experiment, "runs": 0,
                                             "train_s": 0.0, "eval_s": 0.0, "eval_calls": 0})
        calls = r.eval_calls if isinstance(r.eval_calls, list) else []
        row["runs"] += 1
        row["train_s"] += _seconds(r.wall_time_s)
        row["eval_s"] += sum(_seconds(c.get("wall_time_s")) for c in calls)
        row["eval_calls"] += len(calls)
    return pd.DataFrame(list(rows.values()), columns=COLUMNS)


def compute(collection: Collection) -> dict[str, Any]:
    """``results.json["compute"]``: ``{experiments, total_s, target_min}``; ``{}`` without runs."""
    frame = recorded_compute(collection)
    if frame.empty:
        return {}
    return {"experiments": frame.to_dict("records"),
            "total_s": float(frame["train_s"].sum() + frame["eval_s"].sum()),
            "target_min": float(load_targets()["cost"]["target_min"])}


def compute_lines(res: Mapping[str, Any], seeds: Mapping[str, Any] | None = None) -> list[str]:
    """The recorded-compute table, its total against the target, the horizontal seeds' cost."""
    if not res:
        return []
    total = res["total_s"] / 60
    lines = ["Compute the runs recorded themselves (training incl. its final evaluation; every "
             "evaluation call), summed serially per experiment — an estimate of the chain's "
             "cost, not a measurement: each run's own wall time on the machine that made it, "
             "often with other jobs running (`wam/report/provenance.py`).", "",
             *table(["experiment", "runs", "training (min)", "evaluation (min)",
                     "evaluation calls"],
                    [[r["experiment"], r["runs"], num(r["train_s"] / 60, 1),
                      num(r["eval_s"] / 60, 1), r["eval_calls"]] for r in res["experiments"]]),
             f"Total {num(total, 1)} min serial, "
             f"{'within' if total <= res['target_min'] else 'over'} the "
             f"{num(res['target_min'], 0)}-minute target for the whole `nox -s reproduce`. "
             "A training process alone steps its 8 environments in subprocesses and keeps the "
             "2 cores only ~1.4 busy; the chain runs its processes two at a time (`--jobs`, "
             "`wam/stages.py`), each with its environments in-process (`algo.vec_env=dummy`, "
             "`vec_env=dummy`: the same numbers, less CPU), so together they keep both cores "
             "busy.", ""]
    if seeds:
        lines += [f"Training the horizontal recipe on every seed (`{seeds['group']}`): "
                  + ", ".join(f"seed {s} {num(v / 60, 1)} min" for s, v in
                              seeds["wall_time_s"].items())
                  + f"; {num(seeds['total_wall_time_s'] / 60, 1)} min in all "
                  f"({num(seeds['total_wall_time_s'] / 3600, 2)} h).", ""]
    return lines


def _calibration(calibration: Mapping[str, Any] | None) -> list[str]:
    if not calibration:
        return []
    lines = ["## Calibration of the scene (before any learning)", "",
             "Final total linking of the scripted reference holds at the centre of the "
             "placement square (`python -m wam.calibrate`; still: 1 episode, waves: 8 phases; "
             "mean [min, max]). Upright: must reach Γ_U ≥ 2.0 on still bodies; horizontal: "
             f"the scripted cradle must reach Γ_H > {SUCCESS_THRESHOLD:g} on still bodies.", ""]
    for title, res in (("Upright, Γ_U", calibration.get("results")),
                       ("Horizontal, Γ_H", calibration.get("horizontal"))):
        if res:
            rows = [[key, *(f"{num(res[f'{key}/{p}']['linking_mean'])} "
                            f"[{num(res[f'{key}/{p}']['linking_min'])}, "
                            f"{num(res[f'{key}/{p}']['linking_max'])}]" for p in POLICIES)]
                    for key in sorted({k.rsplit("/", 1)[0] for k in res})]
            lines += [f"{title}:", "", *table(["body / motion", *POLICIES], rows)]
    return [*lines, "![calibration](calibration_holds.png)", "",
            f"Calibration commit {calibration.get('git_commit', 'n/a')}.", ""]


def _reproduction(reproduction: Mapping[str, Any] | None, compute: Mapping[str, Any],
                  seeds: Mapping[str, Any] | None = None) -> list[str]:
    lines = ["## Cost", ""]
    if reproduction:
        lines += [f"Measured, the chain at its commit: {reproduction.get('note', '')}", "",
                  *table(["stage", "wall time (s)"],
                         [[k, num(v, 1)] for k, v in reproduction["stages"].items()])]
        if "wall_s" in reproduction:
            wall, goal = reproduction["wall_s"] / 60, float(load_targets()["cost"]["target_min"])
            lines += [f"Chain wall time {num(wall, 1)} min with {reproduction.get('jobs', 1)} "
                      f"processes at a time: {'within' if wall <= goal else 'over'} "
                      f"the {num(goal, 0)}-minute target.", ""]
    return [*lines, *compute_lines(compute, seeds)]


def _versions(runs: pd.DataFrame, pinned: dict[str, str]) -> list[str]:
    recorded = [v for v in runs["versions"] if isinstance(v, dict)]
    if not pinned or not recorded:
        return []
    offs = [off_pins(v, pinned) for v in recorded]
    counts: dict[str, int] = {}
    for off in offs:
        for name, (version, _) in off.items():
            counts[f"{name} {version}"] = counts.get(f"{name} {version}", 0) + 1
    others = "; others: " + ", ".join(f"{k} ({n} runs)" for k, n in sorted(counts.items())) \
        if counts else ""
    return [f"Versions: {sum(not o for o in offs)} of {len(recorded)} complete runs were made "
            f"with the versions pinned in `constraints.txt`{others}.", ""]


def _cell(recorded: Any, pinned: dict[str, str]) -> str:
    if not isinstance(recorded, dict) or not pinned:
        return "n/a"
    off = off_pins(recorded, pinned)
    return ", ".join(f"{k} {v}" for k, (v, _) in off.items()) if off else "pinned"


def page(ctx: Context) -> Page:
    meta, col, res = ctx.meta, ctx.everything, ctx.results
    shown = set(report_groups(res))
    problems = [*res["runs"]["missing"],
                *(f"{g}: not shown (another config of a shown condition; report it with "
                  "`--runs` on its folder)" for g in (res.get("groups") or {}).get("not_shown")
                  or [] if g not in shown),
                *failed_runs(ctx.collection), *(f"warning: {w}" for w in ctx.collection.warnings)]
    lines = [f"- Report command: `{meta.get('command', 'n/a')}`",
             f"- Report commit: {meta.get('git_commit', 'n/a')}; generated "
             f"{meta.get('generated_at', 'n/a')} in {num(meta.get('wall_time_s'), 1)} s",
             "- Training wall time over complete runs: "
             f"{num(float(col.complete_runs['wall_time_s'].dropna().sum()), 1)} s",
             f"- Training commits: {unique(col.complete_runs['git_commit'])}", "",
             "## Missing or failed runs", "",
             *([f"- {p}" for p in dict.fromkeys(problems)] or ["None."]), "",
             "## Stale findings", "",
             "Hand-written texts (`wam/report/findings/`) whose group is not in this report "
             "or whose numbers no longer match it; not shown elsewhere.", "",
             *(stale_lines(res, shown) or ["None."]), "",
             *_calibration(meta.get("calibration")),
             *_reproduction(meta.get("reproduction"), res.get("compute") or {},
                            res.get("horizontal_seeds"))]
    pinned = pinned_versions()
    calls = []
    for r in col.runs[col.runs["eval_command"].notna()].itertuples():
        done = r.eval_calls if isinstance(r.eval_calls, list) and r.eval_calls else [
            {"command": r.eval_command, "git_commit": r.eval_git_commit}]
        calls.append(f"- `{r.path}`: " + "; ".join(
            f"`{c.get('command')}` ({text(c.get('git_commit'))})" for c in done))
    lines += ["## Runs", "", *(["Evaluation commands:", "", *calls, ""] if calls else []),
              *_versions(col.complete_runs, pinned),
              *table(["run", "status", "commit", "train (s)", "eval (s)", "versions"],
                     [[f"`{r.path}`", r.status + (f", resumed at {r.resumed_at}"
                                                  if isinstance(r.resumed_at, list)
                                                  and r.resumed_at else ""),
                       text(r.git_commit), num(r.wall_time_s, 1), num(r.eval_wall_time_s, 1),
                       _cell(r.versions, pinned)] for r in col.runs.itertuples()])]
    return Page("provenance", "Cost and provenance", lines)
