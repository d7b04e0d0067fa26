"""Transport after holding (beyond the paper, ``python -m wam.transport``): per task (a lift
per self-support: the share of the weight on the person's own legs), water and transported
body, over all episodes of the shown runs: Γ-success and physical-hold rates in %, the share of
Γ-successful holds that also hold physically, and the point-biserial correlation of final Γ_U
with holding (null when either is constant); then the rendered frames."""

from __future__ import annotations

import json
import math
import re
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from wam.sim.transport_scene import TASKS
from wam.sim.water import WATER_MODES

from . import groups
from .page import Context, Page, corr, pct, primary_first, table
from .stats import CONDITIONS, SUCCESS_THRESHOLD, json_num

TRANSPORT_TASKS = TASKS
TRANSPORT_TABLE_COLUMNS = ["task", "water", "self_support_pct", "label", "body", "n", "n_runs",
                           "gamma_success_pct", "held_pct", "held_given_gamma_pct",
                           "corr_linking_held"]
TRANSPORT_FRAMES = re.compile(r"^transport_(?P<task>[^_/]+)_frames\.png$")
"""Frames written by ``wam.transport``: ``drag``, ``lift`` (the default self-support, the one
shown), ``cradle``; a lift at another self-support ``lift-full`` / ``lift-ss<percent>``."""
COMMAND = "python -m wam.transport run_dir=RUN task=drag"


def _ordered(values: Iterable[str], known: Sequence[str]) -> list[str]:
    present = list(dict.fromkeys(values))
    return [v for v in known if v in present] + sorted(v for v in present if v not in known)


def _corr(x: np.ndarray, y: np.ndarray) -> float:
    keep = np.isfinite(x) & np.isfinite(y)
    x, y = x[keep], y[keep]
    if x.size < 2 or np.ptp(x) == 0 or np.ptp(y) == 0:
        return math.nan
    return float(np.corrcoef(x, y)[0, 1])


def transport_label(task: str, self_support: float, water: str = "anchor") -> str:
    """``drag``, ``lift (self-support 50 %)``, ``lift (full weight)``, ``lift (self-support not
    recorded)`` (NaN); in buoyant water ``, buoyant water`` (not ``cradle``: always buoyant)."""
    suffix = ", buoyant water" if water == "buoyant" and task != "cradle" else ""
    if task != "lift":
        return f"{task}{suffix}"
    if not math.isfinite(self_support):
        return f"lift (self-support not recorded){suffix}"
    if self_support == 0.0:
        return f"lift (full weight){suffix}"
    return f"lift (self-support {round(100 * self_support, 4):g} %){suffix}"


def transport_table(transport: pd.DataFrame) -> pd.DataFrame:
    """``TRANSPORT_TABLE_COLUMNS`` rows: tasks drag, lift, others, each anchor then buoyant
    water; lifts by falling self-support (not recorded last); bodies standard, slim, stout."""
    if transport.empty:
        return pd.DataFrame(columns=TRANSPORT_TABLE_COLUMNS)
    tasks = transport["task"].astype(str)
    supports = (transport["self_support"].astype(float).round(6).where(tasks == "lift")
                if "self_support" in transport else pd.Series(math.nan, index=transport.index))
    waters = (transport["water"].astype(str) if "water" in transport
              else pd.Series("anchor", index=transport.index))
    rows = []
    for task in _ordered(tasks, TRANSPORT_TASKS):
        for water in _ordered(waters[tasks == task], WATER_MODES):
            is_task = (tasks == task) & (waters == water)
            levels = sorted(set(supports[is_task].dropna()), reverse=True)
            levels += [math.nan] if supports[is_task].isna().any() else []
            for support in levels:
                same = supports.isna() if math.isnan(support) else supports == support
                by_load = transport[is_task & same]
                for body in _ordered(by_load["body"].astype(str), CONDITIONS):
                    group = by_load[by_load["body"].astype(str) == body]
                    gamma = group["gamma_success"].to_numpy(dtype=float)
                    held = group["held"].to_numpy(dtype=float)
                    rows.append({
                        "task": task, "water": water, "self_support_pct": 100.0 * support,
                        "label": transport_label(task, support, water), "body": body,
                        "n": int(len(group)),
                        "n_runs": int(group["path"].nunique()) if "path" in group else 1,
                        "gamma_success_pct": 100.0 * float(gamma.mean()),
                        "held_pct": 100.0 * float(held.mean()),
                        "held_given_gamma_pct": 100.0 * float(held[gamma == 1].mean())
                        if (gamma == 1).any() else math.nan,
                        "corr_linking_held": _corr(group["final_linking"].to_numpy(dtype=float),
                                                   held)})
    return pd.DataFrame(rows, columns=TRANSPORT_TABLE_COLUMNS)


def transport_results(transport: pd.DataFrame) -> dict[str, Any]:
    """``results.json["transport"]``: ``{label: {body: {n, self_support_pct, gamma_success_pct,
    held_pct, held_given_gamma_pct, corr_linking_held}}}``; ``{}`` without data."""
    out: dict[str, Any] = {}
    for r in transport_table(transport).itertuples():
        out.setdefault(r.label, {})[r.body] = {"n": int(r.n), **{
            k: json_num(getattr(r, k)) for k in ["self_support_pct", *TRANSPORT_TABLE_COLUMNS[7:]]}}
    return out


def table_lines(ttable: pd.DataFrame) -> list[str]:
    """The transport table as markdown, rates in %."""
    return table(["task", "body", "episodes", "Γ-success (%)", "physical hold (%)",
                  "held given Γ-success (%)", "corr(Γ, held)"],
                 [[r.label, r.body, r.n, pct(r.gamma_success_pct), pct(r.held_pct),
                   pct(r.held_given_gamma_pct), corr(r.corr_linking_held)]
                  for r in ttable.itertuples()])


def transport_frames(collection: Any) -> dict[str, Path]:
    """``{task: eval/transport_<task>_frames.png}`` of the runs with that task's rows, the
    primary evaluation's (``page.primary_eval_dir``) first, then in path order."""
    transport, out = collection.transport, {}
    for task in dict.fromkeys(transport["task"]) if len(transport) else ():
        for eval_dir in primary_first([collection.root / p / "eval" for p in sorted(set(
                transport.loc[transport["task"] == task, "path"]))], collection):
            png = eval_dir / f"transport_{task}_frames.png"
            if TRANSPORT_FRAMES.match(png.name) and png.is_file():
                out[str(task)] = png
                break
    return out


def page(ctx: Context) -> Page:
    """The table, one sentence per task, the frames."""
    col = ctx.collection
    p = Page("transport", "Transport after holding (beyond the paper)", [])
    if col.transport.empty:
        p.lines += [f"No transport data: `{COMMAND}` (and `task=lift`, `task=cradle`).", ""]
        return p
    shown = groups.names(list(((ctx.results.get("groups") or {}).get("transport") or {})
                              .values()))
    ttable = transport_table(col.transport)
    p.files["table_transport.csv"] = ttable.to_csv(index=False, float_format="%.4f").encode()
    p.files["table_transport.md"] = "\n".join(table_lines(ttable)).encode()
    p.lines += [f"Runs: {shown}. The paper shows transport only as pictures. Each deterministic "
                "hold is followed by a transport and scored twice: Γ-success = final Γ > "
                f"{SUCCESS_THRESHOLD:g} after the holding steps; physical hold = drag: the torso "
                "followed ≥ 80 % of the robot's 1 m retreat between the arms; lift and cradle: "
                "the torso rose ≥ 10 cm, off the seat, between the arms. A lift is scored per "
                "self-support (the share of the weight on the person's own legs; full weight: "
                "all on the arms). corr = point-biserial correlation of final Γ with holding. "
                "Files: `table_transport.md`, `table_transport.csv`.", "", *table_lines(ttable)]
    for label, g in ttable.groupby("label", sort=False):
        given = ", ".join(f"{r.body} {pct(r.held_given_gamma_pct)} %" for r in g.itertuples())
        p.lines.append(f"- {label}: held given Γ-success {given}; physical hold "
                       f"{pct(g['held_pct'].min())}–{pct(g['held_pct'].max())} % against "
                       f"Γ-success {pct(g['gamma_success_pct'].min())}–"
                       f"{pct(g['gamma_success_pct'].max())} %.")
    p.lines.append("")
    for task, png in transport_frames(col).items():
        p.figure(f"transport_{task}_frames.png", png.read_bytes(), strip_caption(col, task, png))
    return p


def strip_caption(col: Any, task: str, png: Path) -> str:
    """What a strip shows: its rows and the rule, from ``<stem>_frames.json``; without it
    (before the rule), the first episode as the CSV says it ended."""
    load = " at the default self-support" if task == "lift" else ""
    record = png.with_suffix(".json")
    if record.is_file():
        strips = json.loads(record.read_text(encoding="utf-8"))
        rows = "; ".join(f"row {i}: {s['why']}" for i, s in enumerate(strips["strips"], 1))
        return f"{task}{load}: frames of {rows}. Chosen by the rule: {strips['rule']}."
    rows = col.transport[(col.transport["task"] == task) & (
        col.transport["path"] == str(png.parent.parent.relative_to(col.root)))]
    first = rows.sort_values("episode").head(1)
    held = "held" if len(first) and int(first["held"].iloc[0]) else "not held"
    body = first["body"].iloc[0] if len(first) else "?"
    return (f"{task}{load}: frames of the first episode ({body} body, episode 0: {held}), the "
            "one `wam.transport` renders, not a chosen example.")
