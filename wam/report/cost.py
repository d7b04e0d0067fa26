"""The compute the runs recorded themselves: training and evaluation wall time per experiment.

``reproduction.json`` is the chain timed as a whole (``python -m wam.reproduce``), which may
date from a commit whose chain had fewer stages. This sums what every run folder below the
root recorded: ``summary.json``'s ``wall_time_s`` (training, its final evaluation included)
and the ``wall_time_s`` of every evaluation call that wrote its ``eval/``
(``wam.provenance.eval_calls``). These are single-process times on the machine that made
them, often taken while other jobs ran, summed serially: an estimate of the chain's cost, not
a measurement of it. Transport, calibration and the report are not in it (under a minute each,
see the measured stages). Pure computation over files, no figures.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import pandas as pd
import yaml

from wam.provenance import eval_calls
from wam.runs.folders import run_folders

from . import fmt

COLUMNS = ["experiment", "runs", "train_s", "eval_s", "eval_calls"]
TARGET_MIN = 150.0
"""Issue #13's cost target for the whole ``nox -s reproduce`` on the 2-core machine (min)."""


def recorded_compute(root: Path) -> pd.DataFrame:
    """Per experiment (``config.yaml``'s ``experiment``), the complete runs below ``root``,
    their summed training wall time, summed evaluation wall time and evaluation calls.

    Args:
        root: a runs root (any depth, ``wam.runs.folders.run_folders``).

    Returns:
        One row per experiment (``COLUMNS``), in order of first appearance; empty without runs.
    """
    rows: dict[str, dict[str, Any]] = {}
    for run in run_folders(root):
        try:
            summary = json.loads((run / "summary.json").read_text())
            experiment = str((yaml.safe_load((run / "config.yaml").read_text()) or {})
                             .get("experiment", ""))
        except (OSError, ValueError, yaml.YAMLError):
            continue
        row = rows.setdefault(experiment, dict.fromkeys(COLUMNS[1:], 0.0) | {
            "experiment": experiment})
        calls = eval_calls(run / "eval")
        row["runs"] += 1
        row["train_s"] += _seconds(summary.get("wall_time_s"))
        row["eval_s"] += sum(_seconds(c.get("wall_time_s")) for c in calls)
        row["eval_calls"] += len(calls)
    frame = pd.DataFrame(list(rows.values()), columns=COLUMNS)
    return frame.astype({"runs": int, "eval_calls": int}) if not frame.empty else frame


def _seconds(value: Any) -> float:
    try:
        out = float(value)
    except (TypeError, ValueError):
        return 0.0
    return out if math.isfinite(out) else 0.0


def results(root: Path) -> dict[str, Any]:
    """``results.json["compute"]``: ``{"experiments": [rows], "total_s": float}``; ``{}``
    without runs."""
    table = recorded_compute(root)
    if table.empty:
        return {}
    total = float(table["train_s"].sum() + table["eval_s"].sum())
    return {"experiments": table.to_dict("records"), "total_s": total,
            "target_min": TARGET_MIN}


def markdown_lines(res: dict[str, Any]) -> list[str]:
    """The recorded-compute table and its total against ``TARGET_MIN`` (``[]`` without)."""
    if not res:
        return []
    lines = ["Compute the runs recorded themselves (training incl. its final evaluation; every "
             "evaluation call), summed serially per experiment — an estimate of the chain's "
             "cost, not a measurement: each run's own wall time on the machine that made it, "
             "often with other jobs running (`wam/report/cost.py`).", "",
             "| experiment | runs | training (min) | evaluation (min) | evaluation calls |",
             "|---|---|---|---|---|"]
    for r in res["experiments"]:
        lines.append(f"| {r['experiment']} | {r['runs']} | {fmt.num(r['train_s'] / 60, 1)} | "
                     f"{fmt.num(r['eval_s'] / 60, 1)} | {r['eval_calls']} |")
    total = res["total_s"] / 60
    verdict = "within" if total <= res["target_min"] else "over"
    lines += ["", f"Total {fmt.num(total, 1)} min serial, {verdict} the "
              f"{fmt.num(res['target_min'], 0)}-minute target for the whole `nox -s reproduce`. "
              "A training process alone steps its 8 environments in subprocesses and keeps the "
              "2 cores only ~1.4 busy; the chain runs its processes two at a time (`--jobs`, "
              "`wam/stages.py`), each with its environments in-process (`algo.vec_env=dummy`, "
              "`vec_env=dummy`: the same numbers, less CPU), so together they keep both cores "
              "busy.", ""]
    return lines
