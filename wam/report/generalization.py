"""The generalisation results of many runs: collect, aggregate over seeds, order, draw.

Every run below a root that has ``eval/generalization.csv`` (``python -m wam.evaluate ...
protocols=[generalization]``) contributes, grouped by what it was trained with — the
representation (``obs``) and the training domain (``domain``), read from its ``config.yaml``,
never from its folder name. Per condition and group: the mean ± s.d. over seeds of the
closed-loop success and of the two controls (open loop, shuffled; only runs that have them),
and the gap closed − open. The ordering of the representations is a paired bootstrap over
seeds of the mean closed-loop success over the grid.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import yaml

from wam.files import atomic_path

FRAME_COLUMNS = ["experiment", "obs", "domain", "seed", "condition", "kind", "feed", "episode",
                 "final_linking", "success"]
OBS_LABELS = {"wl": "W+L", "w": "W", "pos": "P"}
BOOTSTRAP_SEED = 0
BOOTSTRAP_SAMPLES = 2000


def collect_generalization(root: Path) -> pd.DataFrame:
    """Rows ``FRAME_COLUMNS`` of every run at any depth below ``root`` with a generalisation
    evaluation (runs in ``.sweeps`` folders are Hydra's bookkeeping and are skipped)."""
    frames = []
    for csv in sorted(Path(root).rglob("eval/generalization.csv")):
        run = csv.parent.parent
        if ".sweeps" in run.parts or not (run / "summary.json").exists():
            continue
        cfg = yaml.safe_load((run / "config.yaml").read_text())
        frame = pd.read_csv(csv)
        frame["experiment"] = cfg.get("experiment", "")
        frame["obs"] = cfg["obs"]["name"]
        frame["domain"] = (cfg.get("domain") or {}).get("name", "paper")
        frame["seed"] = int(cfg["seed"])
        frames.append(frame)
    if not frames:
        return pd.DataFrame(columns=FRAME_COLUMNS)
    return pd.concat(frames, ignore_index=True)[FRAME_COLUMNS]


def per_seed(frame: pd.DataFrame) -> pd.DataFrame:
    """Success (%) per run × condition × feed, with the closed-loop success on the control
    episodes' seeds (``closed_on_controls``) for the gaps."""
    keys = ["domain", "obs", "seed", "condition", "kind"]
    rows = []
    for key, g in frame.groupby(keys, sort=False):
        row: dict[str, Any] = dict(zip(keys, key, strict=True))
        closed = g[g["feed"] == "closed"]
        row["closed"] = 100.0 * closed["success"].mean()
        row["linking"] = closed["final_linking"].mean()
        for feed in ("open", "shuffled"):
            ctrl = g[g["feed"] == feed]
            if len(ctrl):
                row[feed] = 100.0 * ctrl["success"].mean()
                same = closed[closed["episode"].isin(ctrl["episode"])]
                row[f"gap_{feed}"] = 100.0 * same["success"].mean() - row[feed]
        rows.append(row)
    return pd.DataFrame(rows)


def generalization_table(frame: pd.DataFrame) -> pd.DataFrame:
    """Per condition × domain × obs: mean and s.d. over seeds of closed-loop success, final Γ,
    both controls and the gap closed − open; ``n`` seeds (and ``n_controls``)."""
    seeds = per_seed(frame)
    rows = []
    for key, g in seeds.groupby(["condition", "kind", "domain", "obs"], sort=False):
        row: dict[str, Any] = dict(zip(["condition", "kind", "domain", "obs"], key, strict=True))
        row["n"] = len(g)
        for col in ("closed", "linking", "open", "shuffled", "gap_open", "gap_shuffled"):
            if col in g and g[col].notna().any():
                values = g[col].dropna()
                row[f"{col}_mean"] = float(values.mean())
                row[f"{col}_sd"] = float(values.std(ddof=1)) if len(values) > 1 else 0.0
                if col == "open":
                    row["n_controls"] = len(values)
        rows.append(row)
    return pd.DataFrame(rows)


def ordering(frame: pd.DataFrame, domain: str, kind: str | None = None) -> dict[str, Any]:
    """Mean closed-loop success over the grid (or one ``kind``) per representation, trained on
    ``domain``, and for each pair a paired bootstrap over seeds (seed ``s`` of one
    representation paired with seed ``s`` of the other): the 95 % interval of the difference
    and the share of resamples in which the first is better."""
    seeds = per_seed(frame)
    seeds = seeds[seeds["domain"] == domain]
    if kind is not None:
        seeds = seeds[seeds["kind"] == kind]
    means = seeds.groupby(["obs", "seed"])["closed"].mean().unstack("obs")
    result: dict[str, Any] = {"domain": domain, "kind": kind or "all",
                              "mean": {o: float(means[o].mean()) for o in means},
                              "sd": {o: float(means[o].std(ddof=1)) if means[o].count() > 1
                                     else 0.0 for o in means},
                              "pairs": {}}
    rng = np.random.default_rng(BOOTSTRAP_SEED)
    obs = [o for o in OBS_LABELS if o in means]
    for i, a in enumerate(obs):
        for b in obs[i + 1:]:
            diff = (means[a] - means[b]).dropna().to_numpy()
            if diff.size == 0:
                continue
            boot = rng.choice(diff, size=(BOOTSTRAP_SAMPLES, diff.size)).mean(axis=1)
            result["pairs"][f"{a}-{b}"] = {
                "diff": float(diff.mean()), "ci95": [float(np.percentile(boot, 2.5)),
                                                     float(np.percentile(boot, 97.5))],
                "p_first_better": float((boot > 0).mean()), "n_seeds": int(diff.size)}
    return result


def figure(table: pd.DataFrame, path: Path) -> None:
    """Bar chart: closed-loop success per condition (mean ± s.d. over seeds) for each
    representation × training domain, open-loop control as hollow markers."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    conditions = list(dict.fromkeys(table["condition"]))
    groups = list(dict.fromkeys(zip(table["domain"], table["obs"], strict=True)))
    width = 0.8 / max(len(groups), 1)
    fig, ax = plt.subplots(figsize=(max(8.0, 0.6 * len(conditions) * max(1, len(groups) / 3)),
                                    4.0))
    x = np.arange(len(conditions))
    for j, (domain, obs) in enumerate(groups):
        g = table[(table["domain"] == domain) & (table["obs"] == obs)].set_index("condition")
        g = g.reindex(conditions)
        pos = x - 0.4 + width * (j + 0.5)
        ax.bar(pos, g["closed_mean"], width, yerr=g["closed_sd"].fillna(0), capsize=2,
               label=f"{OBS_LABELS.get(obs, obs)}, {domain}")
        if "open_mean" in g:
            ax.plot(pos, g["open_mean"], "o", mfc="none", mec="k", ms=4)
    ax.set_xticks(x, conditions, rotation=45, ha="right")
    ax.set_ylabel("success (%)")
    ax.set_ylim(0, 105)
    ax.legend(fontsize=7, ncol=2)
    ax.set_title("Generalisation grid: closed loop (bars, ± s.d. over seeds), open loop (o)")
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
