"""Transport after holding (beyond the paper, ``python -m wam.transport``): per task (a lift per
self-support, the share of the weight on the person's own legs) and evaluated body, over all
episodes of the runs with ``eval/transport.csv``: Γ-success and physical-hold rates in %, the share
of Γ-successful holds that also hold physically, and the Pearson (point-biserial) correlation of
final Γ_U with holding (null when either variable is constant). Pure computation, no files.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
import pandas as pd

from wam.sim.transport_scene import TASKS
from wam.sim.water import WATER_MODES

from .fmt import json_num as _num
from .tables import CONDITIONS

TRANSPORT_TASKS = TASKS
TRANSPORT_TABLE_COLUMNS = [
    "task",
    "water",
    "self_support_pct",
    "label",
    "body",
    "n",
    "n_runs",
    "gamma_success_pct",
    "held_pct",
    "held_given_gamma_pct",
    "corr_linking_held",
]


def _ordered(values: Iterable[str], known: Sequence[str]) -> list[str]:
    present = list(dict.fromkeys(values))
    return [v for v in known if v in present] + sorted(v for v in present if v not in known)


def _corr(x: np.ndarray, y: np.ndarray) -> float:
    """Pearson correlation of finite pairs; NaN when fewer than two or either is constant."""
    keep = np.isfinite(x) & np.isfinite(y)
    x, y = x[keep], y[keep]
    if x.size < 2 or np.ptp(x) == 0 or np.ptp(y) == 0:
        return math.nan
    return float(np.corrcoef(x, y)[0, 1])


def transport_label(task: str, self_support: float, water: str = "anchor") -> str:
    """Row label of a transport: the task; a lift with its load, ``lift (self-support 50 %)``,
    ``lift (full weight)`` (self-support 0) or ``lift (self-support not recorded)`` (NaN: a
    file from before the ``self_support`` column); a drag or lift in buoyant water ends in
    ``, buoyant water`` (``cradle`` is always in buoyant water and keeps its name)."""
    suffix = ", buoyant water" if water == "buoyant" and task != "cradle" else ""
    if task != "lift":
        return f"{task}{suffix}"
    if not math.isfinite(self_support):
        return f"lift (self-support not recorded){suffix}"
    if self_support == 0.0:
        return f"lift (full weight){suffix}"
    return f"lift (self-support {round(100 * self_support, 4):g} %){suffix}"


def _supports(transport: pd.DataFrame) -> pd.Series:
    """Per row the lift's self-support rounded to 1e-6; NaN for other tasks or when absent."""
    if "self_support" not in transport.columns:
        return pd.Series(math.nan, index=transport.index)
    support = transport["self_support"].astype(float).round(6)
    return support.where(transport["task"].astype(str) == "lift")


def transport_table(transport: pd.DataFrame) -> pd.DataFrame:
    """Γ-success vs physical hold after transport, per task, water, self-support and evaluated
    body.

    Columns: task, water (``wam.sim.water``), self_support_pct (a lift's share of the weight on
    the person's own legs in %; 0 = full weight on the arms; NaN for drag and when not
    recorded), label (see :func:`transport_label`), body, n (episodes), n_runs,
    gamma_success_pct, held_pct (both over all episodes), held_given_gamma_pct (share of the
    Γ-successful episodes that also held; NaN without any), corr_linking_held (``np.corrcoef``
    of final Γ_U with held; NaN when either is constant). Tasks in the order drag, lift,
    others, each in the order anchor, buoyant water; lifts by falling self-support (not
    recorded last); bodies standard, slim, stout, others.
    """
    if transport.empty:
        return pd.DataFrame(columns=TRANSPORT_TABLE_COLUMNS)
    supports = _supports(transport)
    waters = (transport["water"].astype(str) if "water" in transport
              else pd.Series("anchor", index=transport.index))
    rows = []
    for task, water in [(t, w) for t in _ordered(transport["task"].astype(str), TRANSPORT_TASKS)
                        for w in _ordered(waters[transport["task"].astype(str) == t],
                                          WATER_MODES)]:
        is_task = (transport["task"].astype(str) == task) & (waters == water)
        levels = sorted(set(supports[is_task].dropna()), reverse=True)
        if supports[is_task].isna().any():
            levels.append(math.nan)
        for support in levels:
            same = supports.isna() if math.isnan(support) else supports == support
            by_load = transport[is_task & same]
            for body in _ordered(by_load["body"].astype(str), CONDITIONS):
                group = by_load[by_load["body"].astype(str) == body]
                gamma = group["gamma_success"].to_numpy(dtype=float)
                held = group["held"].to_numpy(dtype=float)
                good = gamma == 1
                rows.append(
                    {
                        "task": task,
                        "water": water,
                        "self_support_pct": 100.0 * support,
                        "label": transport_label(task, support, water),
                        "body": body,
                        "n": int(len(group)),
                        "n_runs": int(group["path"].nunique()) if "path" in group else 1,
                        "gamma_success_pct": 100.0 * float(gamma.mean()),
                        "held_pct": 100.0 * float(held.mean()),
                        "held_given_gamma_pct": 100.0 * float(held[good].mean())
                        if good.any()
                        else math.nan,
                        "corr_linking_held": _corr(
                            group["final_linking"].to_numpy(dtype=float), held
                        ),
                    }
                )
    return pd.DataFrame(rows, columns=TRANSPORT_TABLE_COLUMNS)


def transport_results(transport: pd.DataFrame) -> dict[str, Any]:
    """``results.json["transport"]``: {label: {body: {n, self_support_pct, gamma_success_pct,
    held_pct, held_given_gamma_pct, corr_linking_held}}} with the labels of
    :func:`transport_label` (``drag``, ``lift (self-support 50 %)``, ``lift (full weight)``);
    only tasks with data, ``{}`` when none."""
    out: dict[str, Any] = {}
    for r in transport_table(transport).itertuples():
        out.setdefault(r.label, {})[r.body] = {
            "n": int(r.n),
            "self_support_pct": _num(r.self_support_pct),
            "gamma_success_pct": _num(r.gamma_success_pct),
            "held_pct": _num(r.held_pct),
            "held_given_gamma_pct": _num(r.held_given_gamma_pct),
            "corr_linking_held": _num(r.corr_linking_held),
        }
    return out
