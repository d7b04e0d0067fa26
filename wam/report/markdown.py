"""Markdown tables of the report: success rates, transport, calibration, runs.

Each function returns the table as text or as lines; none reads files or computes statistics
(those come from ``tables`` and ``collect``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import pandas as pd

from wam.calibrate import POLICIES
from wam.provenance import off_pins

from . import fmt
from .collect import Collection


def success_markdown(table: pd.DataFrame) -> str:
    """Markdown version of the success table (mean ± s.d. in %).

    Args:
        table: ``tables.success_table`` (one row per condition, with the paper's numbers).

    Returns:
        The table, ending with a newline.
    """
    lines = [
        "| Condition | This reproduction (%) | Batches | Episodes | Paper (%) |",
        "|---|---|---|---|---|",
    ]
    for r in table.itertuples():
        if math.isfinite(r.paper_mean):
            paper = f"{r.paper_mean:.1f}" + (
                f" ± {r.paper_std:.2f}" if math.isfinite(r.paper_std) else " (text only)"
            )
        else:
            paper = "not reported"
        lines.append(
            f"| {r.condition} | {r.mean:.1f} ± {r.std:.2f} | {r.n_batches} | {r.n_episodes} "
            f"| {paper} |"
        )
    return "\n".join(lines) + "\n"


def transport_markdown(table: pd.DataFrame) -> str:
    """Markdown version of the transport table (rates in %); the Task column is the label, so
    a lift names its self-support.

    Args:
        table: ``transport_stats.transport_table``.

    Returns:
        The table, ending with a newline.
    """
    lines = [
        "| Task | Body | Episodes | Γ-success (%) | Physical hold (%) "
        "| Held given Γ-success (%) | corr(Γ_U, held) |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in table.itertuples():
        lines.append(
            f"| {r.label} | {r.body} | {r.n} | {fmt.pct(r.gamma_success_pct)} "
            f"| {fmt.pct(r.held_pct)} | {fmt.pct(r.held_given_gamma_pct)} "
            f"| {fmt.corr(r.corr_linking_held)} |"
        )
    return "\n".join(lines) + "\n"


def calibration_table(res: Mapping[str, Any]) -> list[str]:
    """Markdown rows of one scenario's calibration: body/motion × policy (in the order of
    ``wam.calibrate.POLICIES``), mean [min, max].

    Args:
        res: ``calibration.json``'s results of one scenario, keyed ``body/motion/policy``.

    Returns:
        The table's lines.
    """
    lines = ["| body / motion | scripted hold | zero action | random |", "|---|---|---|---|"]
    for key in sorted({k.rsplit("/", 1)[0] for k in res}):
        cells = [f"{fmt.num(res[f'{key}/{p}']['linking_mean'])} "
                 f"[{fmt.num(res[f'{key}/{p}']['linking_min'])}, "
                 f"{fmt.num(res[f'{key}/{p}']['linking_max'])}]"
                 for p in POLICIES]
        lines.append(f"| {key} | " + " | ".join(cells) + " |")
    return lines


def _versions_cell(recorded: Any, pinned: dict[str, str]) -> str:
    """``pinned``, or the packages a run was made with at other versions than the pins."""
    if not isinstance(recorded, dict) or not pinned:
        return "n/a"
    off = off_pins(recorded, pinned)
    return ", ".join(f"{k} {v}" for k, (v, _) in off.items()) if off else "pinned"


def runs_table(collection: Collection, pinned: dict[str, str]) -> list[str]:
    """Markdown rows of every run folder: status (and the episodes it was resumed at: a resumed
    run differs from an uninterrupted one), commit, machine, wall times, and whether it was
    made with the versions of ``pinned`` (``wam.provenance.pinned_versions``)."""
    lines = [
        "| Run | Status | Commit | Machine | Train wall time (s) | Eval wall time (s) | "
        "Versions |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in collection.runs.itertuples():
        resumed = r.resumed_at if isinstance(r.resumed_at, list) and r.resumed_at else []
        status = r.status + (f", resumed at episode {', '.join(map(str, resumed))}"
                             if resumed else "")
        lines.append(
            f"| `{r.path}` | {status} | {fmt.text(r.git_commit)} | {fmt.text(r.machine)} "
            f"| {fmt.num(r.wall_time_s, 1)} | {fmt.num(r.eval_wall_time_s, 1)} | "
            f"{_versions_cell(r.versions, pinned)} |"
        )
    return lines


def versions_sentence(collection: Collection, pinned: dict[str, str]) -> list[str]:
    """How many complete runs were made with the pinned versions, and what the others differ
    in (``[]`` without pins or without recorded versions)."""
    runs = [v for v in collection.complete_runs["versions"] if isinstance(v, dict)]
    if not pinned or not runs:
        return []
    offs = [off_pins(v, pinned) for v in runs]
    exact = sum(not off for off in offs)
    text = (f"Versions: {exact} of {len(runs)} complete runs were made with the versions "
            "pinned in `constraints.txt` (what `tools/start.py`, the nox sessions and CI "
            "install).")
    counts: dict[str, int] = {}
    for off in offs:
        for name, (version, _) in off.items():
            counts[f"{name} {version}"] = counts.get(f"{name} {version}", 0) + 1
    if counts:
        listed = ", ".join(f"{k} ({n} runs)" for k, n in sorted(counts.items()))
        text += (f" The others were made with {listed}. Run with the pins, training and "
                 "evaluation give the same numbers as with those versions only statistically, "
                 "not to the last digit (`docs/reproducibility.md`).")
    return [text, ""]


def eval_commands(collection: Collection) -> list[str]:
    """One bullet per evaluated run: every evaluation command that wrote into its ``eval/``
    (``wam.provenance.eval_calls``, oldest first; ``;``-separated), each with its commit,
    machine and wall time."""
    runs = collection.runs[collection.runs["eval_command"].notna()]
    lines = []
    for r in runs.itertuples():
        calls = r.eval_calls if isinstance(r.eval_calls, list) and r.eval_calls else [
            {"command": r.eval_command, "git_commit": r.eval_git_commit,
             "machine": r.eval_machine, "wall_time_s": r.eval_wall_time_s}]
        lines.append(f"- `{r.path}`: " + "; ".join(
            f"`{c.get('command')}` (commit {fmt.text(c.get('git_commit'))}, machine "
            f"{fmt.text(c.get('machine'))}, {fmt.num(c.get('wall_time_s'), 1)} s)"
            for c in calls))
    return lines
