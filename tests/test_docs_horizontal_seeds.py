"""docs/horizontal.md's "Every seed" section: each seed's row recomputed from
reports/runs/horizontal_seeds, and the five-seed means it quotes."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

REPO = Path(__file__).resolve().parents[1]
RUNS = REPO / "reports" / "runs" / "horizontal_seeds" / "horizontal-standard-wl-sigma0.0-16b8cead"
DOC = (REPO / "docs" / "horizontal.md").read_text()
BODIES = ("horizontal", "horizontal-slim", "horizontal-stout")


def success(seed: int) -> pd.Series:
    """Table II success (%) by body of one seed."""
    rows = pd.read_csv(RUNS / f"seed={seed}" / "eval" / "success.csv")
    return 100 * rows.groupby("condition")["success"].mean()


def seed_row(seed: int) -> str:
    """The doc's table row of one seed, from its files."""
    table = success(seed)
    summary = json.loads((RUNS / f"seed={seed}" / "summary.json").read_text())
    online = pd.read_csv(RUNS / f"seed={seed}" / "online_eval.csv")
    last = online[online["episode"] >= online["episode"].max() - 999]["success_rate"].mean()
    cells = [f"{table[b]:.1f}" for b in BODIES]
    return (f"| {seed} | {' | '.join(cells)} | {100 * summary['success_rate']:.0f} | "
            f"{last:.2f} | {summary['wall_time_s']:.0f} s |")


@pytest.mark.parametrize("seed", range(5))
def test_every_seed_row_is_its_data(seed: int) -> None:
    assert seed_row(seed) in DOC


def test_the_means_over_seeds() -> None:
    means = pd.concat([success(s) for s in range(5)], axis=1).mean(axis=1)
    assert f"standard **{means['horizontal']:.1f} " in DOC
    assert f"slim {means['horizontal-slim']:.1f} " in DOC
    assert f"stout {means['horizontal-stout']:.1f} " in DOC
