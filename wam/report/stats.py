"""Numbers as distributions over seeds (Agarwal et al., NeurIPS 2021, the ``rliable`` protocol).

A claim's number is never one policy's: it is the value of every seed, their mean with a 95 %
stratified-bootstrap interval (each task's seeds resampled with replacement on their own,
percentile interval; one task: the ordinary bootstrap over seeds) and the interquartile mean
(IQM: the mean of the middle 50 %, ``scipy.stats.trim_mean(x, 0.25)``). The resampling uses a
fixed RNG seed, so the report is deterministic. An ordering of two policies is the paired
difference seed by seed (seed ``s`` of one beside seed ``s`` of the other), with its bootstrap
interval; it is resolved only when that interval excludes zero.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
from scipy import stats as sps

BOOTSTRAP_SEED = 0
BOOTSTRAP_SAMPLES = 10_000
LEVEL = 0.95


def iqm(values: np.ndarray) -> float:
    """Interquartile mean: the mean of the values between the 25th and 75th percentile."""
    x = np.asarray(values, dtype=float).ravel()
    return float(sps.trim_mean(x, 0.25)) if x.size else math.nan


def stratified_bootstrap_ci(
    scores: np.ndarray,
    statistic: Callable[[np.ndarray], float] = np.mean,
    samples: int = BOOTSTRAP_SAMPLES,
    seed: int = BOOTSTRAP_SEED,
) -> tuple[float, float]:
    """95 % percentile interval of ``statistic`` over stratified bootstrap resamples.

    Args:
        scores: ``(runs, tasks)`` (or ``(runs,)``: one task); each task's runs are resampled
            with replacement independently of the other tasks'.
        statistic: reduces a resampled ``(runs, tasks)`` array to one number.
        samples: bootstrap resamples.
        seed: the RNG seed (fixed: the same interval on every report).

    Returns:
        ``(lower, upper)``; ``(nan, nan)`` with fewer than two runs.
    """
    x = np.asarray(scores, dtype=float)
    x = x[:, None] if x.ndim == 1 else x
    if x.shape[0] < 2:
        return math.nan, math.nan
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, x.shape[0], size=(samples, *x.shape))
    resampled = np.take_along_axis(x[None], idx, axis=1)
    values = np.array([statistic(r) for r in resampled]) if statistic is not np.mean \
        else resampled.mean(axis=(1, 2))
    alpha = (1 - LEVEL) / 2 * 100
    return float(np.percentile(values, alpha)), float(np.percentile(values, 100 - alpha))


def distribution(by_seed: Mapping[int, float]) -> dict[str, Any] | None:
    """One number over seeds: ``{mean, ci95, iqm, n, seeds}`` (``None`` without seeds).

    Args:
        by_seed: the value of every seed (NaN values are left out).

    Returns:
        ``mean``, ``ci95`` (``[lower, upper]``, ``None`` for a single seed), ``iqm``, ``n`` and
        ``seeds`` (``{seed: value}`` in seed order, JSON keys as text).
    """
    seeds = {int(s): float(v) for s, v in sorted(by_seed.items()) if math.isfinite(float(v))}
    if not seeds:
        return None
    x = np.array(list(seeds.values()))
    lo, hi = stratified_bootstrap_ci(x)
    return {"mean": float(x.mean()), "ci95": None if math.isnan(lo) else [lo, hi],
            "iqm": iqm(x), "n": int(x.size), "seeds": {str(s): v for s, v in seeds.items()}}


def paired_difference(a: Mapping[int, float], b: Mapping[int, float]) -> dict[str, Any] | None:
    """``a − b`` seed by seed over the seeds both have: ``{mean, ci95, n}`` (``None`` without a
    shared seed); ``ci95`` is ``None`` for a single pair."""
    shared = sorted(set(a) & set(b))
    diff = {s: float(a[s]) - float(b[s]) for s in shared}
    out = distribution(diff)
    return None if out is None else {k: out[k] for k in ("mean", "ci95", "n")}


def ordering_verdict(pairs: list[dict[str, Any] | None]) -> str:
    """``reproduced`` when every pairwise difference's interval lies above zero, ``reversed``
    when one lies below, else ``tie`` (an unresolved ordering is never met); ``no data`` when a
    pair is missing and ``one seed`` when a pair has no interval."""
    if not pairs or any(p is None for p in pairs):
        return "no data"
    if any(p["ci95"] is None for p in pairs):  # type: ignore[index]
        return "one seed"
    if all(p["ci95"][0] > 0 for p in pairs):  # type: ignore[index]
        return "reproduced"
    if any(p["ci95"][1] < 0 for p in pairs):  # type: ignore[index]
        return "reversed"
    return "tie"


def goal_verdict(dist: Mapping[str, Any] | None, goal: float, at_most: bool = False) -> str:
    """``met`` when the interval lies on the goal's side (``>= goal``, or ``<=`` with
    ``at_most``), ``missed`` when it lies on the other, ``undecided`` when the goal is inside it;
    a single seed is compared by its value (``met (1 seed)``)."""
    if dist is None:
        return "no data"
    sign = -1.0 if at_most else 1.0
    if dist["ci95"] is None:
        ok = sign * (dist["mean"] - goal) >= 0
        return f"{'met' if ok else 'missed'} (1 seed)"
    lo, hi = sorted(sign * (v - goal) for v in dist["ci95"])
    return "met" if lo >= 0 else "missed" if hi < 0 else "undecided"
