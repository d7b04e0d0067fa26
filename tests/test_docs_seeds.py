"""Every per-seed table a docs page quotes between ``<!-- seeds: <runs folder> -->`` and
``<!-- /seeds -->`` is what ``python -m wam.analysis.seeds <runs folder>`` prints today."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from wam.analysis.seeds import markdown, seed_table

REPO = Path(__file__).resolve().parents[1]
BLOCK = re.compile(r"<!-- seeds: (?P<runs>\S+) -->\n(?P<table>.*?)<!-- /seeds -->", re.DOTALL)
QUOTED = [(page, m["runs"], m["table"]) for page in sorted((REPO / "docs").glob("*.md"))
          for m in BLOCK.finditer(page.read_text())]


def test_the_recipe_page_quotes_its_tables() -> None:
    assert {runs for page, runs, _ in QUOTED if page.name == "recipe.md"} >= {
        "reports/runs/recipe", "docs/diagnosis_runs/recipe_noise",
        "docs/diagnosis_runs/recipe_tilt"}


@pytest.mark.parametrize(("page", "runs", "table"), QUOTED,
                         ids=[f"{p.name}:{r}" for p, r, _ in QUOTED])
def test_a_quoted_table_is_regenerated(page: Path, runs: str, table: str) -> None:
    assert table == markdown(seed_table(REPO / runs)), f"{page.name} quotes a stale table"
