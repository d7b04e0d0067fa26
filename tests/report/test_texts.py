"""The report's fixed paragraphs (``wam/report/texts.md``, ``page.prose``) and the evaluation
budget a page states (``page.budget``: issue #26, a quick report never says 5 × 100)."""

from __future__ import annotations

import re
from pathlib import Path
from types import SimpleNamespace

import pandas as pd
import pytest

from wam.report import page
from wam.report.evaluate_missing import SUCCESS

REPORT = Path(page.__file__).parent
CALL = re.compile(r'prose\(\s*"([a-z_0-9.]+)"')


def test_every_section_is_used_and_every_used_section_exists() -> None:
    used = {m for f in REPORT.glob("*.py") for m in CALL.findall(f.read_text(encoding="utf-8"))}
    assert used == set(page._texts())


def test_prose_fills_the_placeholders_one_line_per_paragraph() -> None:
    text = page.prose("summary.differences", mujoco="9.9.9", budget="B", water="W")
    lines = text.split("\n")
    assert len(lines) == len(page._texts()["summary.differences"]) > 1
    assert "MuJoCo 9.9.9" in lines[0] and all(line and "  " not in line for line in lines)
    assert "{" not in text and "(W)" in text
    with pytest.raises(KeyError):
        page.prose("summary.differences", mujoco="9.9.9")


def _collection(calls: dict[str, object], rows: list[tuple[str, int, int]]) -> SimpleNamespace:
    """What ``budget`` reads: runs with their ``eval_calls``, Table II rows (path, batch, ep)."""
    success = pd.DataFrame([{"path": p, "condition": "standard", "batch": b, "episode": e}
                            for p, b, e in rows], columns=["path", "condition", "batch",
                                                           "episode"])
    return SimpleNamespace(runs=pd.DataFrame({"path": list(calls),
                                              "eval_calls": list(calls.values())}),
                           success=success)


def test_budget_is_the_last_call_that_ran_the_protocol() -> None:
    quick = {"protocols": ["success", "floating"], "batches": 1, "episodes": 20}
    paper = {"protocols": ["success"], "batches": 5, "episodes": 100}
    noise = {"protocols": ["noise"], "batches": 5, "episodes": 50}
    col = _collection({"a": [paper, quick, noise], "b": [quick]}, [])
    assert page.budget(col, ["a", "b", "a"], SUCCESS) == "1 × 20"
    assert page.budget(col, ["a"], ["noise"], "{e}") == "50"
    col = _collection({"a": [paper], "b": [quick]}, [])
    assert page.budget(col, ["a", "b"], SUCCESS) == "5 × 100 or 1 × 20"
    assert page.budget(col, ["a"], SUCCESS, "{b} batch{es}") == "5 batches"
    assert page.budget(col, ["b"], SUCCESS, "{b} batch{es}") == "1 batch"


def test_budget_without_meta_counts_the_table_rows_else_says_unknown() -> None:
    rows = [("c", b, e) for b in range(2) for e in range(30)]
    col = _collection({"c": float("nan"), "d": None}, rows)
    assert page.budget(col, ["c"], SUCCESS) == "2 × 30"
    assert page.budget(col, ["c"], ["noise"]) == "? × ?"  # Table II rows say nothing of noise
    assert page.budget(col, ["d"], SUCCESS) == "? × ?"
    assert page.budget(col, [], SUCCESS) == "? × ?"
