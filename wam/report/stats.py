"""The report's statistics: pure computation on the frames of ``collect``; nothing writes.

Conventions (the paper's where it says how it computed things):

* Fig. 6a: each run's reward-mean series smoothed by a centred 10-point rolling mean (shorter
  at the ends), then averaged over seeds; band ± 1 sample s.d. over seeds.
* Fig. 6b and Fig. 8: mean with a 95 % Student-t interval of the mean (over seeds, over
  episodes); no band from a single sample.
* Table II: success per batch in %, mean ± population s.d. (ddof = 0) over batches: the paper's
  99.00 ± 1.10 from five batches of 100 is reproducible only with ddof = 0.
* A claim's number is a distribution over seeds (Agarwal et al., NeurIPS 2021, ``rliable``):
  every seed's value, their mean with a 95 % stratified-bootstrap percentile interval (each
  task's seeds resampled on their own; fixed RNG seed, so the report is deterministic) and the
  interquartile mean (``scipy.stats.trim_mean(x, 0.25)``). An ordering of two policies is the
  paired difference seed by seed with its interval; resolved only when it excludes zero.
* What has no data is null, never filled.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from scipy import stats as sps

from wam.envs.representation import OBS_MODES
from wam.envs.reward import RewardParams
from wam.sim.humanoid import PRESETS

SMOOTH_WINDOW = 10
CI_LEVEL = 0.95
CONDITIONS = (*PRESETS, "floating", "horizontal")
"""Conditions of ``wam.evaluate``: each body preset in waves, the floating body, horizontal."""
OBS_ORDER = tuple(OBS_MODES)
OBS_LABELS = {"wl": "W+L", "w": "W", "pos": "P"}
PAPER_SIGMAS = ("0.0", "0.1", "0.2", "0.3")
SUCCESS_THRESHOLD = RewardParams.linking_ref
"""Γ-success: final Γ above the reward's reference linking (the default ``env.linking_ref``)."""
BOOTSTRAP_SEED, BOOTSTRAP_SAMPLES = 0, 10_000
REFERENCE_PATH = Path(__file__).with_name("paper_reference.json")
PaperReference = dict[str, Any]


@lru_cache(maxsize=1)
def _reference_text(path: str) -> str:
    return Path(path).read_text(encoding="utf-8")


def load_paper_reference(path: str | Path | None = None) -> PaperReference:
    """The paper's Table II, Fig. 6b and Fig. 8 numbers (extracted once from its LaTeX source by
    ``tools/extract_paper_reference.py``); a fresh dict on every call."""
    return json.loads(_reference_text(str(path or REFERENCE_PATH)))


def json_num(x: Any) -> float | None:
    """JSON-safe float: NaN/inf/None become None."""
    return None if x is None or not math.isfinite(float(x)) else float(x)


def records(frame: pd.DataFrame) -> list[dict[str, Any]]:
    """A frame's rows as JSON-ready dicts (NaN → None, numpy numbers → Python's)."""
    return [{k: (None if isinstance(v, float) and np.isnan(v) else
                 float(v) if isinstance(v, np.floating | float) else
                 int(v) if isinstance(v, np.integer) else v)
             for k, v in row.items()} for row in frame.to_dict("records")]


def obs_sorted(obs: Iterable[str]) -> list[str]:
    obs = list(dict.fromkeys(obs))
    return [o for o in OBS_ORDER if o in obs] + sorted(o for o in obs if o not in OBS_ORDER)


def select_runs(frame: pd.DataFrame, scenario: str = "upright", body: str = "standard",
                sigma: float = 0.0) -> pd.DataFrame:
    """Rows of a run-annotated frame trained in the given condition."""
    if frame.empty:
        return frame
    return frame[(frame["scenario"] == scenario) & (frame["body"] == body)
                 & np.isclose(frame["sigma"].astype(float), sigma)]


def smooth(values: Sequence[float] | np.ndarray, window: int = SMOOTH_WINDOW) -> np.ndarray:
    """Centred rolling mean over ``window`` neighbouring points (as in the paper's Fig. 6a)."""
    series = pd.Series(np.asarray(values, dtype=float))
    return series.rolling(window, center=True, min_periods=1).mean().to_numpy()


def t_interval(values: Sequence[float] | np.ndarray, level: float = CI_LEVEL
               ) -> tuple[float, float]:
    """Student-t interval of the mean; (nan, nan) with fewer than two values."""
    x = np.asarray(values, dtype=float)
    x = x[np.isfinite(x)]
    if x.size < 2:
        return math.nan, math.nan
    half = sps.t.ppf(0.5 + level / 2, x.size - 1) * x.std(ddof=1) / math.sqrt(x.size)
    return float(x.mean() - half), float(x.mean() + half)


def _by_obs(frame: pd.DataFrame, second: str) -> pd.DataFrame:
    order = {o: i for i, o in enumerate(obs_sorted(frame["obs"]))}
    frame = frame.sort_values(["obs", second],
                              key=lambda c: c.map(order) if c.name == "obs" else c)
    return frame.reset_index(drop=True)


def reward_curves(episodes: pd.DataFrame, window: int = SMOOTH_WINDOW) -> pd.DataFrame:
    """Smoothed reward mean per obs and episode, ± 1 s.d. over seeds (columns obs, episode,
    mean, std, lower, upper, n_seeds)."""
    cols = ["obs", "episode", "mean", "std", "lower", "upper", "n_seeds"]
    if episodes.empty:
        return pd.DataFrame(columns=cols)
    data = pd.concat([pd.DataFrame({"obs": obs, "episode": run["episode"].to_numpy(),
                                    "smoothed": smooth(run["reward_mean"], window)})
                      for (obs, _), run in (
                          (k, r.sort_values("episode")) for k, r in
                          episodes.groupby(["obs", "path"], sort=False))], ignore_index=True)
    agg = data.groupby(["obs", "episode"])["smoothed"].agg(["mean", "std", "count"])
    agg = agg.reset_index().rename(columns={"count": "n_seeds"})
    agg["lower"], agg["upper"] = agg["mean"] - agg["std"], agg["mean"] + agg["std"]
    return _by_obs(agg, "episode")[cols]


def _ci_frame(frame: pd.DataFrame, keys: list[str], value: str) -> pd.DataFrame:
    rows = []
    for key, group in frame.groupby(keys, sort=True):
        vals = group[value].to_numpy(dtype=float)
        lower, upper = t_interval(vals)
        rows.append({**dict(zip(keys, key if isinstance(key, tuple) else (key,), strict=True)),
                     "mean": float(np.nanmean(vals)),
                     "sd": float(np.std(vals, ddof=1)) if vals.size > 1 else math.nan,
                     "lower": lower, "upper": upper, "n": int(vals.size)})
    return pd.DataFrame(rows, columns=[*keys, "mean", "sd", "lower", "upper", "n"])


def online_curves(online_eval: pd.DataFrame) -> pd.DataFrame:
    """Online Γ_U per obs and episode: mean and 95 % t-interval over seeds (runs)."""
    if online_eval.empty:
        return _ci_frame(pd.DataFrame(columns=["obs", "episode", "linking"]),
                         ["obs", "episode"], "linking")
    return _by_obs(_ci_frame(online_eval, ["obs", "episode"], "linking"), "episode")


def noise_curves(noise: pd.DataFrame) -> pd.DataFrame:
    """Γ_U per evaluation σ and step: mean and 95 % t-interval over episodes."""
    frame = noise.assign(sigma=noise["sigma"].astype(float).round(6)) if len(noise) else \
        pd.DataFrame(columns=["sigma", "step", "linking"])
    return _ci_frame(frame, ["sigma", "step"], "linking")


def success_table(success: pd.DataFrame, paper: PaperReference | None = None) -> pd.DataFrame:
    """Success per condition in % (mean ± population s.d. over batches) beside the paper's
    (columns condition, mean, std, n_batches, n_episodes, paper_mean, paper_std); conditions
    with data only, in ``CONDITIONS``' order, then others."""
    paper = load_paper_reference() if paper is None else paper
    cols = ["condition", "mean", "std", "n_batches", "n_episodes", "paper_mean", "paper_std"]
    if success.empty:
        return pd.DataFrame(columns=cols)
    keys = ["path", "condition", "batch"] if "path" in success.columns else ["condition", "batch"]
    per_batch = success.groupby(keys)["success"].agg(rate="mean", n="count").reset_index()
    present = list(dict.fromkeys(per_batch["condition"]))
    rows = []
    for cond in [c for c in CONDITIONS if c in present] + sorted(set(present) - set(CONDITIONS)):
        group = per_batch[per_batch["condition"] == cond]
        rates = group["rate"].to_numpy(dtype=float) * 100.0
        ref = paper.get("success", {}).get(cond) or {}
        rows.append({"condition": cond, "mean": float(rates.mean()),
                     "std": float(rates.std(ddof=0)), "n_batches": int(rates.size),
                     "n_episodes": int(group["n"].sum()),
                     "paper_mean": math.nan if ref.get("mean") is None else ref["mean"],
                     "paper_std": math.nan if ref.get("std") is None else ref["std"]})
    return pd.DataFrame(rows, columns=cols)


def iqm(values: np.ndarray) -> float:
    """Interquartile mean: the mean of the values between the 25th and 75th percentile."""
    x = np.asarray(values, dtype=float).ravel()
    return float(sps.trim_mean(x, 0.25)) if x.size else math.nan


def stratified_bootstrap_ci(scores: np.ndarray,
                            statistic: Callable[[np.ndarray], float] = np.mean,
                            samples: int = BOOTSTRAP_SAMPLES, seed: int = BOOTSTRAP_SEED
                            ) -> tuple[float, float]:
    """95 % percentile interval of ``statistic`` over resamples of ``scores`` (``(runs,
    tasks)`` or ``(runs,)``), each task's runs resampled on their own; (nan, nan) below 2 runs."""
    x = np.asarray(scores, dtype=float)
    x = x[:, None] if x.ndim == 1 else x
    if x.shape[0] < 2:
        return math.nan, math.nan
    idx = np.random.default_rng(seed).integers(0, x.shape[0], size=(samples, *x.shape))
    resampled = np.take_along_axis(x[None], idx, axis=1)
    values = np.array([statistic(r) for r in resampled]) if statistic is not np.mean \
        else resampled.mean(axis=(1, 2))
    alpha = (1 - CI_LEVEL) / 2 * 100
    return float(np.percentile(values, alpha)), float(np.percentile(values, 100 - alpha))


def distribution(by_seed: Mapping[int, float]) -> dict[str, Any] | None:
    """One number over seeds: ``{mean, ci95 ([lower, upper]; None for one seed), iqm, n, seeds
    ({seed: value}, text keys)}``; NaN values left out; None without seeds."""
    seeds = {int(s): float(v) for s, v in sorted(by_seed.items()) if math.isfinite(float(v))}
    if not seeds:
        return None
    x = np.array(list(seeds.values()))
    lo, hi = stratified_bootstrap_ci(x)
    return {"mean": float(x.mean()), "ci95": None if math.isnan(lo) else [lo, hi],
            "iqm": iqm(x), "n": int(x.size), "seeds": {str(s): v for s, v in seeds.items()}}


def paired_difference(a: Mapping[int, float], b: Mapping[int, float]) -> dict[str, Any] | None:
    """``a − b`` seed by seed over the shared seeds: ``{mean, ci95, n}`` (None: none shared)."""
    out = distribution({s: float(a[s]) - float(b[s]) for s in sorted(set(a) & set(b))})
    return None if out is None else {k: out[k] for k in ("mean", "ci95", "n")}


def ordering_verdict(pairs: list[dict[str, Any] | None]) -> str:
    """``reproduced`` when every difference's interval lies above zero, ``reversed`` when one
    lies below, else ``tie``; ``no data`` when a pair is missing, ``one seed`` without interval."""
    if not pairs or any(p is None for p in pairs):
        return "no data"
    cis = [p["ci95"] for p in pairs if p is not None]
    if any(ci is None for ci in cis):
        return "one seed"
    return "reproduced" if all(ci[0] > 0 for ci in cis) else \
        "reversed" if any(ci[1] < 0 for ci in cis) else "tie"


def goal_verdict(dist: Mapping[str, Any] | None, goal: float, at_most: bool = False) -> str:
    """``met`` when the interval lies on the goal's side (``>=``, or ``<=`` with ``at_most``),
    ``missed`` on the other, ``undecided`` when the goal is inside; one seed: by its value."""
    if dist is None:
        return "no data"
    sign = -1.0 if at_most else 1.0
    if dist["ci95"] is None:
        return f"{'met' if sign * (dist['mean'] - goal) >= 0 else 'missed'} (1 seed)"
    lo, hi = sorted(sign * (v - goal) for v in dist["ci95"])
    return "met" if lo >= 0 else "missed" if hi < 0 else "undecided"
