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
* Transport (beyond the paper, ``python -m wam.transport``): per task (a lift per self-support,
  the share of the weight on the person's own legs) and evaluated body, over all episodes of all
  runs with ``eval/transport.csv``: Γ-success and physical-hold rates in %, the share of
  Γ-successful holds that also hold physically, and the Pearson (point-biserial) correlation of
  final Γ_U with holding (null when either variable is constant).
* Conditions, noise levels and observation types without data are reported as null, never filled.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
import pandas as pd
from scipy import stats

from wam.envs.representation import OBS_MODES
from wam.envs.reward import RewardParams
from wam.sim.humanoid import PRESETS
from wam.sim.transport_scene import TASKS

from .collect import Collection, missing_runs, sigma_key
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
TRANSPORT_TASKS = TASKS
TRANSPORT_TABLE_COLUMNS = [
    "task",
    "self_support_pct",
    "label",
    "body",
    "n",
    "n_runs",
    "gamma_success_pct",
    "held_pct",
    "held_given_gamma_pct",
    "corr_linking_held",
]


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


def _ordered(values: Iterable[str], known: Sequence[str]) -> list[str]:
    present = list(dict.fromkeys(values))
    return [v for v in known if v in present] + sorted(v for v in present if v not in known)


def _corr(x: np.ndarray, y: np.ndarray) -> float:
    """Pearson correlation of finite pairs; NaN when fewer than two or either is constant."""
    keep = np.isfinite(x) & np.isfinite(y)
    x, y = x[keep], y[keep]
    if x.size < 2 or np.ptp(x) == 0 or np.ptp(y) == 0:
        return math.nan
    return float(np.corrcoef(x, y)[0, 1])


def transport_label(task: str, self_support: float) -> str:
    """Row label of a transport: the task; a lift with its load, ``lift (self-support 50 %)``,
    ``lift (full weight)`` (self-support 0) or ``lift (self-support not recorded)`` (NaN: a
    file from before the ``self_support`` column)."""
    if task != "lift":
        return task
    if not math.isfinite(self_support):
        return "lift (self-support not recorded)"
    if self_support == 0.0:
        return "lift (full weight)"
    return f"lift (self-support {round(100 * self_support, 4):g} %)"


def _supports(transport: pd.DataFrame) -> pd.Series:
    """Per row the lift's self-support rounded to 1e-6; NaN for other tasks or when absent."""
    if "self_support" not in transport.columns:
        return pd.Series(math.nan, index=transport.index)
    support = transport["self_support"].astype(float).round(6)
    return support.where(transport["task"].astype(str) == "lift")


def transport_table(transport: pd.DataFrame) -> pd.DataFrame:
    """Γ-success vs physical hold after transport, per task, self-support and evaluated body.

    Columns: task, self_support_pct (a lift's share of the weight on the person's own legs in %;
    0 = full weight on the arms; NaN for drag and when not recorded), label (see
    :func:`transport_label`), body, n (episodes), n_runs, gamma_success_pct, held_pct (both over
    all episodes), held_given_gamma_pct (share of the Γ-successful episodes that also held; NaN
    without any), corr_linking_held (``np.corrcoef`` of final Γ_U with held; NaN when either is
    constant). Tasks in the order drag, lift, others; lifts by falling self-support (not
    recorded last); bodies standard, slim, stout, others.
    """
    if transport.empty:
        return pd.DataFrame(columns=TRANSPORT_TABLE_COLUMNS)
    supports = _supports(transport)
    rows = []
    for task in _ordered(transport["task"].astype(str), TRANSPORT_TASKS):
        is_task = transport["task"].astype(str) == task
        levels = sorted(set(supports[is_task].dropna()), reverse=True)
        if supports[is_task].isna().any():
            levels.append(math.nan)
        for support in levels:
            same = supports.isna() if math.isnan(support) else supports == support
            by_load = transport[is_task & same]
            for body in _ordered(by_load["body"].astype(str), CONDITIONS):
                group = by_load[by_load["body"].astype(str) == body]
                gamma = group["gamma_success"].to_numpy(dtype=float)
                held = group["held"].to_numpy(dtype=float)
                good = gamma == 1
                rows.append(
                    {
                        "task": task,
                        "self_support_pct": 100.0 * support,
                        "label": transport_label(task, support),
                        "body": body,
                        "n": int(len(group)),
                        "n_runs": int(group["path"].nunique()) if "path" in group else 1,
                        "gamma_success_pct": 100.0 * float(gamma.mean()),
                        "held_pct": 100.0 * float(held.mean()),
                        "held_given_gamma_pct": 100.0 * float(held[good].mean())
                        if good.any()
                        else math.nan,
                        "corr_linking_held": _corr(
                            group["final_linking"].to_numpy(dtype=float), held
                        ),
                    }
                )
    return pd.DataFrame(rows, columns=TRANSPORT_TABLE_COLUMNS)


def transport_results(transport: pd.DataFrame) -> dict[str, Any]:
    """``results.json["transport"]``: {label: {body: {n, self_support_pct, gamma_success_pct,
    held_pct, held_given_gamma_pct, corr_linking_held}}} with the labels of
    :func:`transport_label` (``drag``, ``lift (self-support 50 %)``, ``lift (full weight)``);
    only tasks with data, ``{}`` when none."""
    out: dict[str, Any] = {}
    for r in transport_table(transport).itertuples():
        out.setdefault(r.label, {})[r.body] = {
            "n": int(r.n),
            "self_support_pct": _num(r.self_support_pct),
            "gamma_success_pct": _num(r.gamma_success_pct),
            "held_pct": _num(r.held_pct),
            "held_given_gamma_pct": _num(r.held_given_gamma_pct),
            "corr_linking_held": _num(r.corr_linking_held),
        }
    return out


def _num(x: Any) -> float | None:
    """JSON-safe float: NaN/inf/None become None."""
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def _list(values: Iterable[Any]) -> list[float | None]:
    return [_num(v) for v in values]


def parse_seeds(text: str) -> list[int]:
    """Parse ``0-4`` / ``0,2,3`` / ``3`` into a sorted list of seeds; ValueError if malformed."""
    seeds: set[int] = set()
    for part in text.split(","):
        part = part.strip()
        if not part:
            raise ValueError(f"empty item in {text!r}")
        if "-" in part:
            lo_s, _, hi_s = part.partition("-")
            if not (lo_s.isdigit() and hi_s.isdigit()):
                raise ValueError(f"{part!r} is not a range like 0-4")
            lo, hi = int(lo_s), int(hi_s)
            if lo > hi:
                raise ValueError(f"range {part!r} is descending")
            seeds.update(range(lo, hi + 1))
        elif part.isdigit():
            seeds.add(int(part))
        else:
            raise ValueError(f"{part!r} is not a non-negative integer")
    return sorted(seeds)


def results_dict(
    collection: Collection,
    paper: PaperReference | None = None,
    expected_obs: Sequence[str] = OBS_ORDER,
    expected_seeds: Sequence[int] = range(5),
    scenario: str = "upright",
    body: str = "standard",
    sigma: float = 0.0,
) -> dict[str, Any]:
    """Machine-readable results (the content of results.json).

    Keys: ``success`` {condition: {mean, std, n_batches, n_episodes, paper_mean, paper_std} or
    null}, ``noise`` {σ: [mean Γ_U per step] or null}, ``noise_ci95`` {σ: {lower, upper, n}},
    ``online_eval`` {obs: {episodes, linking, lower, upper, n_seeds} or null}, ``training``
    {obs: {...} or null}, ``transport`` {task label: {body: {n, self_support_pct,
    gamma_success_pct, held_pct, held_given_gamma_pct, corr_linking_held}}} (a lift per
    self-support, see :func:`transport_results`; tasks without data omitted, ``{}`` when none),
    ``runs`` {expected, found, missing, incomplete}, ``null_means``.
    The paper's five conditions, four σ and three obs are always present as keys (null = no data);
    extra ones with data are added.
    """
    paper = load_paper_reference() if paper is None else paper
    expected_obs = list(expected_obs)
    expected_seeds = list(expected_seeds)

    table = success_table(collection.success, paper)
    success: dict[str, Any] = dict.fromkeys(CONDITIONS)
    for row in table.itertuples():
        success[row.condition] = {
            "mean": _num(row.mean),
            "std": _num(row.std),
            "n_batches": int(row.n_batches),
            "n_episodes": int(row.n_episodes),
            "paper_mean": _num(row.paper_mean),
            "paper_std": _num(row.paper_std),
        }

    curves = noise_curves(collection.noise)
    noise: dict[str, Any] = dict.fromkeys(PAPER_SIGMAS)
    noise_ci: dict[str, Any] = dict.fromkeys(PAPER_SIGMAS)
    for s, group in curves.groupby("sigma", sort=True):
        group = group.sort_values("step")
        key = sigma_key(s)
        noise[key] = _list(group["mean"])
        noise_ci[key] = {
            "steps": [int(v) for v in group["step"]],
            "lower": _list(group["lower"]),
            "upper": _list(group["upper"]),
            "n": int(group["n"].min()),
        }

    obs_keys = _obs_sorted([*OBS_ORDER, *expected_obs])
    online: dict[str, Any] = dict.fromkeys(obs_keys)
    oc = online_curves(select_runs(collection.online_eval, scenario, body, sigma))
    for obs, group in oc.groupby("obs", sort=False):
        group = group.sort_values("episode")
        online[obs] = {
            "episodes": [int(v) for v in group["episode"]],
            "linking": _list(group["mean"]),
            "lower": _list(group["lower"]),
            "upper": _list(group["upper"]),
            "n_seeds": int(group["n"].max()),
        }

    training: dict[str, Any] = dict.fromkeys(obs_keys)
    complete = select_runs(collection.complete_runs, scenario, body, sigma)
    episodes = select_runs(collection.episodes, scenario, body, sigma)
    rc = reward_curves(episodes)
    per_run_reward = (episodes.groupby(["obs", "path"])["reward_mean"].mean()
                      if not episodes.empty else pd.Series(dtype=float))
    for obs, group in complete.groupby("obs", sort=False):
        curve = rc[rc["obs"] == obs].sort_values("episode")
        areas = per_run_reward[obs] if obs in per_run_reward.index.get_level_values(0) \
            else pd.Series(dtype=float)
        training[obs] = {
            "n_seeds": int(len(group)),
            "seeds": sorted(int(s) for s in group["seed"]),
            "reward_curve_mean": _num(areas.mean()),
            "reward_curve_std": _num(areas.std()),
            "success_rate_mean": _num(group["success_rate"].mean()),
            "success_rate_std": _num(group["success_rate"].std()),
            "final_linking_mean": _num(group["final_linking_mean"].mean()),
            "final_reward_smoothed": _num(curve["mean"].iloc[-1]) if not curve.empty else None,
            "wall_time_s_mean": _num(group["wall_time_s"].mean()),
        }

    missing = missing_runs(collection, expected_obs, expected_seeds, scenario, body, sigma)
    n_expected = len(expected_obs) * len(expected_seeds)
    incomplete = [f"{r.path}: {r.status}" for r in collection.runs.itertuples() if not r.complete]
    return {
        "paper_source": paper.get("source"),
        "condition": {"scenario": scenario, "body": body, "sigma": float(sigma)},
        "success": success,
        "noise": noise,
        "noise_ci95": noise_ci,
        "online_eval": online,
        "training": training,
        "transport": transport_results(collection.transport),
        "runs": {
            "expected": n_expected,
            "found": n_expected - len(missing),
            "complete_total": int(collection.runs["complete"].sum()),
            "missing": missing,
            "incomplete": incomplete,
        },
        "null_means": "no data for this condition / sigma / observation type (not run or not "
        "evaluated); nothing is imputed",
    }
