"""Number and text formatting of the report: one rule per kind of value, missing values named.

Every figure in README.md and the markdown tables goes through these, so a missing value (None,
NaN, infinity) reads the same everywhere: ``n/a`` for numbers, a dash for text cells.
"""

from __future__ import annotations

import math
from typing import Any

import pandas as pd


def num(x: Any, digits: int = 2) -> str:
    """``x`` with ``digits`` decimals; ``n/a`` when missing or not finite.

    Args:
        x: a number, or None.
        digits: decimals shown.

    Returns:
        The formatted number or ``n/a``.
    """
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "n/a"
    return f"{x:.{digits}f}"


def scaled(value: float | None, scale: float, digits: int) -> str:
    """``value × scale`` with ``digits`` decimals (``n/a`` for None), e.g. a rate in %."""
    return num(None if value is None else scale * value, digits)


def pct(x: Any) -> str:
    """A percentage with one decimal; ``n/a`` when missing or not finite."""
    return "n/a" if x is None or not math.isfinite(x) else f"{x:.1f}"


def corr(x: Any) -> str:
    """A correlation with its sign and two decimals; ``n/a`` when missing or not finite."""
    return "n/a" if x is None or not math.isfinite(x) else f"{x:+.2f}"


def ci(lo: Any, hi: Any) -> str:
    """A 95 % confidence interval, or a note that there is none (a single sample)."""
    if lo is None or hi is None or not (math.isfinite(lo) and math.isfinite(hi)):
        return "no CI (single sample)"
    return f"95 % CI {lo:.2f} to {hi:.2f}"


def text(x: Any) -> str:
    """A text cell; missing values (None/NaN) become a dash."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "–"
    return str(x)


def unique(values: pd.Series) -> str:
    """The distinct non-missing values, sorted and comma-separated (``n/a`` when none)."""
    return ", ".join(sorted({str(v) for v in values.dropna()})) or "n/a"


def json_num(x: Any) -> float | None:
    """JSON-safe float: NaN/inf/None become None."""
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


EVALUATE_CONTROLS = ("python -m wam.evaluate \"run_dir='{runs}'\" "
                     "\"protocols=[generalization,controls]\"")
"""The command that evaluates the open-loop controls (``{runs}``: the runs folder)."""
