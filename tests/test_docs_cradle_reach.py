"""docs/horizontal.md's "Does a cradle exist on the stout body in waves?": the table and the
share of the wave's height range with a cradle are what ``reports/calibration.json``'s
``cradle_reach`` (``python -m wam.calibrate --cradle-reach``) says today."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import numpy as np

from wam.calibrate import HEIGHT_OFFSETS
from wam.sim.humanoid import PRESETS

REPO = Path(__file__).resolve().parents[1]
DOC = (REPO / "docs" / "horizontal.md").read_text()
BLOCK = re.compile(r"<!-- cradle_reach -->\n(?P<table>.*?)<!-- /cradle_reach -->", re.DOTALL)
REACH = json.loads((REPO / "reports" / "calibration.json").read_text())["cradle_reach"]


def covered(heights: np.ndarray, linking: np.ndarray, ref: float) -> float:
    """Share of ``[heights[0], heights[-1]]`` where ``linking``, linear between the heights,
    is above ``ref``."""
    fine = np.linspace(heights[0], heights[-1], 24001)
    return float((np.interp(fine, heights, linking) > ref).mean())


def table(reach: dict[str, Any]) -> str:
    """The section's table: per height, each body's scripted and searched Γ_H; then, per body,
    how many heights and what share of the range have a searched cradle above Γ_ref."""
    ref, bodies = reach["linking_ref"], list(PRESETS)
    keys = [f"{dz:+.2f}" for dz in HEIGHT_OFFSETS]
    lines = ["| body height (m) | " + " | ".join(f"{b}: scripted / searched" for b in bodies)
             + " |", "|---|" + "---|" * len(bodies)]
    for key in keys:
        cells = [f"{reach[b][key]['scripted']:.2f} / {reach[b][key]['searched']:.2f}"
                 for b in bodies]
        lines.append(f"| {key} | " + " | ".join(cells) + " |")
    shares = []
    for b in bodies:
        searched = np.array([reach[b][k]["searched"] for k in keys])
        share = covered(np.array(HEIGHT_OFFSETS), searched, ref)
        shares.append(f"{int((searched > ref).sum())} of {len(keys)} heights, "
                      f"{100 * share:.0f} % of the range")
    lines.append("| searched Γ_H > 1.5 | " + " | ".join(shares) + " |")
    return "\n".join(lines) + "\n"


def test_the_section_quotes_the_committed_table() -> None:
    match = BLOCK.search(DOC)
    assert match, "docs/horizontal.md has no cradle_reach table"
    assert match["table"] == table(REACH), "docs/horizontal.md quotes a stale cradle_reach table"


def test_the_section_names_the_commit_and_the_budget() -> None:
    section = DOC[DOC.index("## Does a cradle exist on the stout body in waves?"):]
    budget = REACH["budget"]
    assert REACH["git_commit"] in section and "+dirty" not in REACH["git_commit"]
    assert f"{budget['maxiter']} generations" in section
    assert f"{budget['popsize']} × 14" in section


def test_every_searched_cradle_keeps_the_bounds() -> None:
    """Penetration at most a millimetre beyond the allowance (the penalty is soft), every arm
    below the body's centre line over it."""
    for body in PRESETS:
        for row in REACH[body].values():
            assert row["penetration"] <= REACH["max_penetration"] + 1e-3
            assert row["above"] is not None and row["above"] <= 1e-3
