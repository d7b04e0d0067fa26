"""Statistics behind the report: curves for the figures, the success table and results.json.

Everything here is pure computation on the frames of :mod:`wam.report.collect`; nothing writes
files. Conventions (chosen to match the paper where it says how it computed things):

* Reward curves (Fig. 6a): each run's reward-mean series is smoothed with a centred rolling mean
  over 10 neighbouring points (5 before, the point, 4 after; shorter at the ends), then averaged
  over seeds; the band is ± 1 sample standard deviation over seeds.
* Online evaluation (Fig. 6b) and noise (Fig. 8): mean with a 95 % Student-t confidence interval
  of the mean (over seeds for Fig. 6b, over episodes for Fig. 8); no band from a single sample.
* Success (Table II): success rate per batch in percent, mean ± population standard deviation
  (ddof = 0) over batches. The paper's numbers (e.g. 99.00 ± 1.10 from five batches of 100) are
  only reproducible with ddof = 0, so the same estimator is used here.
* Transport: ``transport_stats``; results.json: ``results``.
* Conditions, noise levels and observation types without data are reported as null, never filled.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np
import pandas as pd
from scipy import stats

from wam.envs.representation import OBS_MODES
from wam.envs.reward import RewardParams
from wam.sim.humanoid import PRESETS

from .paper import PaperReference, load_paper_reference

SMOOTH_WINDOW = 10
CI_LEVEL = 0.95
CONDITIONS = (*PRESETS, "floating", "horizontal")
"""Evaluation conditions of ``wam.evaluate``: each body preset in waves, the floating standard
body and the horizontal scenario."""
OBS_ORDER = tuple(OBS_MODES)
OBS_LABELS = {"wl": "W+L", "w": "W", "pos": "P"}
PAPER_SIGMAS = ("0.0", "0.1", "0.2", "0.3")
SUCCESS_THRESHOLD = RewardParams.linking_ref
"""Γ-success: final Γ above the reward's reference linking (the default ``env.linking_ref``)."""


def smooth(values: Sequence[float] | np.ndarray, window: int = SMOOTH_WINDOW) -> np.ndarray:
    """Centred rolling mean over ``window`` neighbouring points (as in the paper's Fig. 6a)."""
    series = pd.Series(np.asarray(values, dtype=float))
    return series.rolling(window, center=True, min_periods=1).mean().to_numpy()


def t_interval(
    values: Sequence[float] | np.ndarray, level: float = CI_LEVEL
) -> tuple[float, float]:
    """Student-t confidence interval of the mean; (nan, nan) with fewer than two values."""
    x = np.asarray(values, dtype=float)
    x = x[np.isfinite(x)]
    if x.size < 2:
        return math.nan, math.nan
    half = stats.t.ppf(0.5 + level / 2, x.size - 1) * x.std(ddof=1) / math.sqrt(x.size)
    return float(x.mean() - half), float(x.mean() + half)


def select_runs(
    frame: pd.DataFrame, scenario: str = "upright", body: str = "standard", sigma: float = 0.0
) -> pd.DataFrame:
    """Rows of a run-annotated frame trained in the given condition."""
    if frame.empty:
        return frame
    keep = (
        (frame["scenario"] == scenario)
        & (frame["body"] == body)
        & np.isclose(frame["sigma"].astype(float), sigma)
    )
    return frame[keep]


def _obs_sorted(obs: Iterable[str]) -> list[str]:
    obs = list(dict.fromkeys(obs))
    return [o for o in OBS_ORDER if o in obs] + sorted(o for o in obs if o not in OBS_ORDER)


def reward_curves(episodes: pd.DataFrame, window: int = SMOOTH_WINDOW) -> pd.DataFrame:
    """Smoothed reward mean per episode and obs: mean and ± 1 s.d. over seeds.

    Columns: obs, episode, mean, std, lower, upper, n_seeds.
    """
    cols = ["obs", "episode", "mean", "std", "lower", "upper", "n_seeds"]
    if episodes.empty:
        return pd.DataFrame(columns=cols)
    parts = []
    for (obs, _path), run in episodes.groupby(["obs", "path"], sort=False):
        run = run.sort_values("episode")
        parts.append(
            pd.DataFrame(
                {
                    "obs": obs,
                    "episode": run["episode"].to_numpy(),
                    "smoothed": smooth(run["reward_mean"], window),
                }
            )
        )
    data = pd.concat(parts, ignore_index=True)
    agg = data.groupby(["obs", "episode"])["smoothed"].agg(["mean", "std", "count"]).reset_index()
    agg = agg.rename(columns={"count": "n_seeds"})
    agg["lower"] = agg["mean"] - agg["std"]
    agg["upper"] = agg["mean"] + agg["std"]
    order = {o: i for i, o in enumerate(_obs_sorted(agg["obs"]))}
    agg = agg.sort_values(["obs", "episode"], key=lambda c: c.map(order) if c.name == "obs" else c)
    return agg[cols].reset_index(drop=True)


def _ci_frame(frame: pd.DataFrame, keys: list[str], value: str) -> pd.DataFrame:
    rows = []
    for key, group in frame.groupby(keys, sort=True):
        key = key if isinstance(key, tuple) else (key,)
        vals = group[value].to_numpy(dtype=float)
        lower, upper = t_interval(vals)
        rows.append(
            {
                **dict(zip(keys, key, strict=True)),
                "mean": float(np.nanmean(vals)),
                "sd": float(np.std(vals, ddof=1)) if vals.size > 1 else math.nan,
                "lower": lower,
                "upper": upper,
                "n": int(vals.size),
            }
        )
    return pd.DataFrame(rows, columns=[*keys, "mean", "sd", "lower", "upper", "n"])


def online_curves(online_eval: pd.DataFrame) -> pd.DataFrame:
    """Online-evaluation Γ_U per obs and episode: mean and 95 % t-CI over seeds (runs).

    Columns: obs, episode, mean, sd, lower, upper, n (number of seeds).
    """
    if online_eval.empty:
        return _ci_frame(
            pd.DataFrame(columns=["obs", "episode", "linking"]), ["obs", "episode"], "linking"
        )
    out = _ci_frame(online_eval, ["obs", "episode"], "linking")
    order = {o: i for i, o in enumerate(_obs_sorted(out["obs"]))}
    out = out.sort_values(["obs", "episode"], key=lambda c: c.map(order) if c.name == "obs" else c)
    return out.reset_index(drop=True)


def noise_curves(noise: pd.DataFrame) -> pd.DataFrame:
    """Γ_U per evaluation noise σ and step: mean and 95 % t-CI over episodes.

    Columns: sigma, step, mean, sd, lower, upper, n (number of episodes).
    """
    if noise.empty:
        return _ci_frame(
            pd.DataFrame(columns=["sigma", "step", "linking"]), ["sigma", "step"], "linking"
        )
    frame = noise.assign(sigma=noise["sigma"].astype(float).round(6))
    return _ci_frame(frame, ["sigma", "step"], "linking")


def success_table(success: pd.DataFrame, paper: PaperReference | None = None) -> pd.DataFrame:
    """Success rate per condition in % (mean ± population s.d. over batches) beside the paper.

    Columns: condition, mean, std, n_batches, n_episodes, paper_mean, paper_std. Only conditions
    with data are listed (in the order standard, slim, stout, floating, horizontal, others).
    """
    paper = load_paper_reference() if paper is None else paper
    cols = ["condition", "mean", "std", "n_batches", "n_episodes", "paper_mean", "paper_std"]
    if success.empty:
        return pd.DataFrame(columns=cols)
    keys = ["path", "condition", "batch"] if "path" in success.columns else ["condition", "batch"]
    per_batch = success.groupby(keys)["success"].agg(rate="mean", n="count").reset_index()
    rows = []
    present = list(dict.fromkeys(per_batch["condition"]))
    order = [c for c in CONDITIONS if c in present] + sorted(
        c for c in present if c not in CONDITIONS
    )
    for cond in order:
        group = per_batch[per_batch["condition"] == cond]
        rates = group["rate"].to_numpy(dtype=float) * 100.0
        ref = paper.get("success", {}).get(cond) or {}
        rows.append(
            {
                "condition": cond,
                "mean": float(rates.mean()),
                "std": float(rates.std(ddof=0)),
                "n_batches": int(rates.size),
                "n_episodes": int(group["n"].sum()),
                "paper_mean": ref.get("mean", math.nan)
                if ref.get("mean") is not None
                else math.nan,
                "paper_std": ref.get("std", math.nan) if ref.get("std") is not None else math.nan,
            }
        )
    return pd.DataFrame(rows, columns=cols)
