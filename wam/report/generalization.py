"""The generalisation results of many runs: collect, aggregate over seeds, order, draw.

Every run below a root that has ``eval/generalization.csv`` (``python -m wam.evaluate ...
protocols=[generalization]``) contributes, grouped by its config without the seed (``group``,
read from its ``config.yaml``, never from its folder name) and shown by the representation
(``obs``) and the training domain (``domain``); two configs of one obs and domain are two rows,
``<obs> (<group>)``, never pooled. Per condition and group: the mean ± s.d. over seeds of the
closed-loop success and of the two controls (open loop, shuffled; only runs that have them),
and the gap closed − open. A condition where no searched hold passes (``reach_of``: out of
reach) stays in the grid table and is left out of every mean over conditions (``seed_means``:
interpolation, extrapolation, the whole grid), which are distributions over seeds
(``stats.distribution``) per training (the protocol, else the domain) and representation; the
ordering of the representations is their paired difference seed by seed.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import yaml

from .collect import config_groups
from .protocols import protocol_of
from .stats import distribution, ordering_verdict, paired_difference
from .tables import OBS_LABELS, SUCCESS_THRESHOLD
from .targets import load_targets

FRAME_COLUMNS = ["experiment", "group", "obs", "base_obs", "domain", "protocol", "trained", "seed",
                 "condition", "kind", "feed", "episode", "final_linking", "success"]
"""``obs``: the observation mode, ``<obs> (<group>)`` where two groups share it and the domain
(``by_config``); ``base_obs``: the mode alone; ``protocol``: ``paper``, ``recipe`` or None
(``protocols.protocol_of``); ``trained``: the protocol of a run of the paper's domain, else the
training domain."""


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
        frame["group"] = config_groups(cfg)[0]
        frame["obs"] = frame["base_obs"] = cfg["obs"]["name"]
        frame["domain"] = (cfg.get("domain") or {}).get("name", "paper")
        frame["protocol"] = protocol_of(cfg)
        domain = frame["domain"].iloc[0]  # a protocol's runs train on the paper's domain
        frame["trained"] = (frame["protocol"].iloc[0] if domain == "paper" else None) or domain
        frame["seed"] = int(cfg["seed"])
        frames.append(frame)
    if not frames:
        return pd.DataFrame(columns=FRAME_COLUMNS)
    return by_config(pd.concat(frames, ignore_index=True)[FRAME_COLUMNS], ["domain", "obs"])


def by_config(frame: pd.DataFrame, keys: list[str]) -> pd.DataFrame:
    """``frame`` with ``obs`` as ``<obs> (<group>)`` where two groups share the ``keys``."""
    if frame.empty:
        return frame
    runs = frame.drop_duplicates("group")
    shared = runs.groupby(keys)["group"].transform("count") > 1
    renamed = dict(zip(runs["group"], runs["obs"].where(
        ~shared, runs["obs"] + " (" + runs["group"] + ")"), strict=True))
    return frame.assign(obs=frame["group"].map(renamed))


def per_seed(frame: pd.DataFrame) -> pd.DataFrame:
    """Success (%) per run × condition × feed, with the closed-loop success on the control
    episodes' seeds (``closed_on_controls``) for the gaps."""
    keys = ["domain", "obs", "group", "seed", "condition", "kind"]
    keys += [k for k in ("base_obs", "trained") if k in frame]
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
    keys = ["condition", "kind", "domain", "obs", "group"]
    keys += [k for k in ("trained", "base_obs") if k in seeds]
    for key, g in seeds.groupby(keys, sort=False):
        row: dict[str, Any] = dict(zip(keys, key, strict=True))
        row["n"] = len(g)
        for col in ("closed", "linking", "open", "shuffled", "gap_open", "gap_shuffled"):
            if col in g and g[col].notna().any():
                values = g[col].dropna()
                row[f"{col}_mean"] = float(values.mean())
                row[f"{col}_sd"] = float(values.std(ddof=1)) if len(values) > 1 else np.nan
                if col == "open":
                    row["n_controls"] = len(values)
        rows.append(row)
    table = pd.DataFrame(rows)
    if table.empty:
        return table
    conditions = list(dict.fromkeys(frame["condition"]))
    obs_rank = {o: i for i, o in enumerate(OBS_LABELS)}
    table["_c"] = table["condition"].map(conditions.index)
    table["_d"] = (table["domain"] != "paper").astype(int)
    table["_o"] = table["obs"].map(lambda o: obs_rank.get(o, len(obs_rank)))
    table = table.sort_values(["_c", "_d", "domain", "_o"], kind="stable")
    return table.drop(columns=["_c", "_d", "_o"]).reset_index(drop=True)


def ordering(means: pd.DataFrame, trained: str, kind: str = "grid") -> dict[str, Any]:
    """The representations trained by ``trained`` (a protocol or a domain) on one ``kind`` of
    ``seed_means``: each one's distribution over seeds, the paired difference of every pair
    (seed ``s`` with seed ``s``; ``stats.paired_difference``) and the ordering verdict (W+L >
    W > P reproduced only when every interval lies above zero). A mode with two configs of
    that training is left out (two configs are never paired)."""
    mine = means[(means["trained"] == trained) & (means["kind"] == kind)]
    single = mine.groupby("base_obs")["group"].nunique() == 1
    by = {o: {int(s): float(v) for s, v in zip(g["seed"], g["success"], strict=True)}
          for o, g in mine.groupby("base_obs") if single[o]}
    obs = [o for o in OBS_LABELS if o in by]
    pairs = {f"{a}-{b}": paired_difference(by[a], by[b])
             for i, a in enumerate(obs) for b in obs[i + 1:]}
    verdict = ordering_verdict(list(pairs.values())) if len(obs) == len(OBS_LABELS) else \
        "no data"
    return {"trained": trained, "kind": kind, "mean": {o: distribution(by[o]) for o in obs},
            "pairs": pairs, "verdict": verdict}


def figure_png(table: pd.DataFrame) -> bytes:
    """PNG bar chart: closed-loop success per condition (mean ± s.d. over seeds) for each
    representation × training domain, the open-loop control as hollow markers."""
    import io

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
    ax.legend(fontsize=7, ncol=1, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.set_title("Generalisation grid: closed loop (bars, ± s.d. over seeds), open loop (o)")
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, dpi=110, format="png")
    plt.close(fig)
    return buf.getvalue()

TABLE2_CONDITIONS = ("standard", "slim", "stout", "floating")
TABLE2_DOMAINS = ("paper", "wide")
"""Training domains whose every seed's Table II conditions are tabulated (``wide`` last: the
targets are its)."""


def reachable_table(root: Path) -> pd.DataFrame:
    """The scripted hold's Γ per condition (``eval/reachable.csv``; the same for every run)."""
    for csv in sorted(Path(root).rglob("eval/reachable.csv")):
        return pd.read_csv(csv)
    return pd.DataFrame(columns=["condition", "kind", "scripted_linking"])


REACH = ("reachable", "out of reach", "not searched")
"""A condition's reach: a hold passes there (the scripted pose's or a searched one's), none of
the searched holds passes (``out of reach``: shown, left out of the means), or the scripted
pose does not pass and no search was made (``not searched``: kept in the means)."""


def reach_of(root: Path, calibration: Mapping[str, Any] | None) -> pd.DataFrame:
    """Per condition of ``reachable.csv``: ``scripted_linking``, ``searched_linking`` (the
    calibration's ``grid_reach``; NaN: not searched) and ``reach`` (``REACH``)."""
    table = reachable_table(root)[["condition", "scripted_linking"]]
    found = {c: r.get("searched") for c, r in ((calibration or {}).get("grid_reach") or {}).items()}
    extra = [c for c in found if c not in set(table["condition"])]
    table = pd.concat([table, pd.DataFrame({"condition": extra, "scripted_linking": np.nan})],
                      ignore_index=True) if extra else table.copy()
    table["searched_linking"] = [np.nan if found.get(c) is None else float(found[c])
                                 for c in table["condition"]]
    best = table[["scripted_linking", "searched_linking"]].max(axis=1)
    table["reach"] = np.where(best > SUCCESS_THRESHOLD, REACH[0], np.where(
        table["searched_linking"].notna(), REACH[1], REACH[2]))
    return table


def seed_means(frame: pd.DataFrame, out_of_reach: set[str]) -> pd.DataFrame:
    """Closed-loop success (%) per run, mean over the reachable conditions of each ``kind``
    (``interpolation``, ``extrapolation``) and over all of them (``grid``); a condition in
    ``out_of_reach`` counts in none.

    Returns:
        Rows ``trained, group, obs, base_obs, seed, kind, success, conditions`` (``conditions``:
        how many the mean is over).
    """
    if frame.empty:
        return pd.DataFrame(columns=["trained", "group", "obs", "base_obs", "seed", "kind",
                                     "success", "conditions"])
    seeds = per_seed(frame)
    seeds = seeds[~seeds["condition"].isin(out_of_reach)]
    keys = ["trained", "group", "obs", "base_obs", "seed"]
    parts = [seeds.assign(kind="grid"), seeds]
    out = pd.concat(parts).groupby([*keys, "kind"], sort=False)["closed"].agg(["mean", "count"])
    return out.rename(columns={"mean": "success", "count": "conditions"}).reset_index()


def table2_by_seed(root: Path, domain: str) -> pd.DataFrame:
    """Table II conditions of the runs trained on ``domain``: success (%) per obs × seed ×
    condition (each over its 5 × 100 episodes), from ``eval/success.csv``."""
    from .collect import collect

    success = collect(root, domain=domain).success
    if not success.empty:  # the upright Table II (horizontal runs share the paper domain)
        success = success[(success["scenario"] == "upright")
                          & success["condition"].isin(TABLE2_CONDITIONS)]
    success = by_config(success, ["obs"])
    if success.empty:
        return pd.DataFrame(columns=["obs", "seed", "condition", "success"])
    per = success.groupby(["obs", "seed", "condition"])["success"].mean().mul(100.0)
    return per.reset_index()


def noise_by_seed(root: Path, domain: str) -> pd.DataFrame:
    """Final Γ_U and success (%) per obs × seed × σ of the noise protocol (``eval/noise.csv``)."""
    from .collect import collect

    noise = by_config(collect(root, domain=domain).noise, ["obs"])
    if noise.empty:
        return pd.DataFrame(columns=["obs", "seed", "sigma", "linking", "success"])
    final = noise[noise["step"] == noise["step"].max()]
    g = final.groupby(["obs", "seed", "sigma"])["linking"]
    out = pd.DataFrame({"linking": g.mean(),
                        "success": g.apply(lambda x: 100.0 * (x > SUCCESS_THRESHOLD).mean())})
    return out.reset_index()


def _records(frame: pd.DataFrame) -> list[dict[str, Any]]:
    return [{k: (None if isinstance(v, float) and np.isnan(v) else
                 (float(v) if isinstance(v, np.floating | float) else
                  int(v) if isinstance(v, np.integer) else v))
             for k, v in row.items()} for row in frame.to_dict("records")]


def results(root: Path, calibration: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """Everything the report shows of the generalisation experiments, JSON-ready (empty dict
    when no run below ``root`` has a generalisation evaluation).

    Args:
        root: the runs root.
        calibration: ``calibration.json``; its ``grid_reach`` (``wam.reach``) gives each
            condition's searched hold (``searched_linking``; absent: not searched).
    """
    frame = collect_generalization(root)
    if frame.empty:
        return {}
    table = generalization_table(frame)
    reach = reach_of(root, calibration).set_index("condition")
    for col in ("scripted_linking", "searched_linking", "reach"):
        table[col] = table["condition"].map(reach[col])
    shared = table.groupby(["trained", "base_obs"])["group"].transform("nunique") > 1
    table["label"] = table["base_obs"].map(lambda o: OBS_LABELS.get(o, o)).where(
        ~shared, table["obs"])
    gone = set(reach.index[reach["reach"] == REACH[1]])
    means = seed_means(frame, gone)
    rank = {o: i for i, o in enumerate(OBS_LABELS)}
    means = means.sort_values(["trained", "base_obs"], key=lambda c: c.map(
        lambda v: rank.get(v, ["paper", "recipe"].index(v) if v in ("paper", "recipe") else 9)),
        kind="stable")
    out: dict[str, Any] = {"grid": _records(table), "out_of_reach": sorted(gone),
                           "means": [], "ordering": {}, "targets": {}}
    for (trained, obs, group, kind), g in means.groupby(
            ["trained", "obs", "group", "kind"], sort=False):
        out["means"].append({"trained": trained, "obs": obs, "group": group, "kind": kind,
                             "label": table.loc[table["group"] == group, "label"].iloc[0],
                             "conditions": int(g["conditions"].max()),
                             **(distribution(dict(zip(g["seed"], g["success"], strict=True)))
                                or {})})
    for trained in dict.fromkeys(frame["trained"]):
        for kind in ("grid", "extrapolation"):
            key = trained if kind == "grid" else f"{trained}/{kind}"
            out["ordering"][key] = ordering(means, trained, kind)
    for domain in TABLE2_DOMAINS:
        t2 = table2_by_seed(root, domain)
        out[f"table2_{domain}"] = _records(t2.groupby(["obs", "condition"])["success"].agg(
            ["mean", "std", "count"]).reset_index())
    nz = noise_by_seed(root, "wide")
    out["noise_wide"] = _records(
        nz.groupby(["obs", "sigma"])[["linking", "success"]].mean().reset_index())
    out["targets"] = _targets(table[~table["condition"].isin(gone)], t2)  # t2: wide's (last)
    return out


def _targets(table: pd.DataFrame, t2: pd.DataFrame) -> dict[str, Any]:
    """The targets of ``wide`` W+L (``targets.yaml`` ``generalization``), each with its value,
    threshold and verdict (``table``: the reachable conditions' rows)."""
    goals = load_targets()["generalization"]
    TARGET_TABLE2, TARGET_DRIFT_GAP = goals["table2"], goals["drift_gap"]  # noqa: N806
    TARGET_EXTRAPOLATION_MEAN = goals["extrapolation_mean"]  # noqa: N806
    TARGET_EXTRAPOLATION_MIN = goals["extrapolation_min"]  # noqa: N806
    wl = table[(table["domain"] == "wide") & (table["obs"] == "wl")]
    t2wl = t2[t2["obs"] == "wl"].groupby("condition")["success"].agg(["mean", "count"])
    out: dict[str, Any] = {}
    for cond in TABLE2_CONDITIONS:
        if cond in t2wl.index:
            v = float(t2wl.loc[cond, "mean"])
            out[f"table2_{cond}"] = {"value": v, "target": f">= {TARGET_TABLE2:g} %",
                                     "n_seeds": int(t2wl.loc[cond, "count"]),
                                     "met": v >= TARGET_TABLE2}
    ext = wl[wl["kind"] == "extrapolation"]
    if len(ext):
        mean, low = float(ext["closed_mean"].mean()), float(ext["closed_mean"].min())
        worst = str(ext.loc[ext["closed_mean"].idxmin(), "condition"])
        n = int(ext["n"].min())
        out["extrapolation_mean"] = {"value": mean, "n_seeds": n,
                                     "target": f">= {TARGET_EXTRAPOLATION_MEAN:g} %",
                                     "met": mean >= TARGET_EXTRAPOLATION_MEAN}
        out["extrapolation_min"] = {"value": low, "condition": worst, "n_seeds": n,
                                    "target": f">= {TARGET_EXTRAPOLATION_MIN:g} %",
                                    "met": low >= TARGET_EXTRAPOLATION_MIN}
    drift = wl[wl["condition"].str.contains("drift")]
    if "gap_open_mean" in drift:
        drift = drift[drift["gap_open_mean"].notna()]
    else:
        drift = drift.iloc[0:0]
    for _, row in drift.iterrows():
        out[f"drift_gap_{row['condition']}"] = {
            "value": float(row["gap_open_mean"]), "target": f">= {TARGET_DRIFT_GAP:g} points",
            "n_seeds": int(row.get("n_controls", 0) or 0),
            "met": float(row["gap_open_mean"]) >= TARGET_DRIFT_GAP}
    return out
