"""Every per-seed table a docs page quotes between ``<!-- seeds: <runs folder> -->`` and
``<!-- /seeds -->`` is what ``python -m wam.analysis.seeds <runs folder>`` prints today."""

from __future__ import annotations

import re
from pathlib import Path

import pandas as pd
import pytest

from wam.analysis.seeds import markdown, seed_table

REPO = Path(__file__).resolve().parents[1]
BLOCK = re.compile(r"<!-- seeds: (?P<runs>\S+) -->\n(?P<table>.*?)<!-- /seeds -->", re.DOTALL)
QUOTED = [(page, m["runs"], m["table"]) for page in sorted((REPO / "docs").glob("*.md"))
          for m in BLOCK.finditer(page.read_text())]


def test_the_recipe_page_quotes_its_tables() -> None:
    assert {runs for page, runs, _ in QUOTED if page.name == "recipe.md"} >= {
        "reports/runs/recipe", "docs/diagnosis_runs/recipe_noise",
        "docs/diagnosis_runs/recipe_tilt", "docs/diagnosis_runs/scr_tilt",
        "docs/diagnosis_runs/scr_tiltcur", "docs/diagnosis_runs/scr_halftilt"}


@pytest.mark.parametrize(("page", "runs", "table"), QUOTED,
                         ids=[f"{p.name}:{r}" for p, r, _ in QUOTED])
def test_a_quoted_table_is_regenerated(page: Path, runs: str, table: str) -> None:
    assert table == markdown(seed_table(REPO / runs)), f"{page.name} quotes a stale table"


def test_the_floating_parts_sentence_is_its_episodes() -> None:
    """docs/recipe.md's "still a / b %, tilted in waves c / d %, tilted and still e / f %" is the
    success of A's seeds 3 and 8 in ``docs/diagnosis_runs/floating_parts``."""
    rates = {}
    for seed in (3, 8):
        frame = pd.read_csv(REPO / "docs" / "diagnosis_runs" / "floating_parts"
                            / f"recipe_noise_seed={seed}" / "generalization.csv")
        assert len(frame) == 300
        rates[seed] = (frame.groupby("condition")["success"].mean() * 100).round().astype(int)
    parts = [f"{rates[3][c]} / {rates[8][c]} %" for c in ("still", "tilt_waves", "tilt_still")]
    sentence = f"still {parts[0]}, tilted in waves {parts[1]}, tilted and still {parts[2]}."
    assert sentence in (REPO / "docs" / "recipe.md").read_text()
