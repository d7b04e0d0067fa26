"""wam.report.fmt: one rule per kind of value; missing values read n/a or a dash."""

from __future__ import annotations

import math

import pandas as pd

from wam.report import page as fmt


def test_numbers_and_missing_numbers() -> None:
    assert fmt.num(1.23456) == "1.23" and fmt.num(1.2, 3) == "1.200"
    assert fmt.num(None) == fmt.num(math.nan) == fmt.num(math.inf) == "n/a"
    assert fmt.pct(12.345) == "12.3" and fmt.pct(math.nan) == "n/a"
    assert fmt.corr(0.5) == "+0.50" and fmt.corr(-0.25) == "-0.25" and fmt.corr(None) == "n/a"


def test_intervals_text_and_unique() -> None:
    assert fmt.text("abc") == "abc" and fmt.text(None) == fmt.text(math.nan) == "–"
    assert fmt.unique(pd.Series(["b", "a", None, "b"])) == "a, b"
    assert fmt.unique(pd.Series([None], dtype=object)) == "n/a"
