"""The generalisation results of many runs: collect, aggregate over seeds, order, draw.

Every run below a root that has ``eval/generalization.csv`` (``python -m wam.evaluate ...
protocols=[generalization]``) contributes, grouped by its config without the seed (``group``,
read from its ``config.yaml``, never from its folder name) and shown by the representation
(``obs``) and the training domain (``domain``); two configs of one obs and domain are two rows,
``<obs> (<group>)``, never pooled. Per condition and group: the mean ± s.d. over seeds of the
closed-loop success and of the two controls (open loop, shuffled; only runs that have them),
and the gap closed − open. The ordering of the representations is a paired bootstrap over
seeds of the mean closed-loop success over the grid.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import yaml

from wam.files import atomic_path

from .collect import config_groups
from .page import Context, Page
from .tables import OBS_LABELS, SUCCESS_THRESHOLD
from .targets import load_targets

FRAME_COLUMNS = ["experiment", "group", "obs", "domain", "seed", "condition", "kind", "feed",
                 "episode", "final_linking", "success"]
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
        frame["group"] = config_groups(cfg)[0]
        frame["obs"] = cfg["obs"]["name"]
        frame["domain"] = (cfg.get("domain") or {}).get("name", "paper")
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
                                     else None for o in means},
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


def figure(table: pd.DataFrame, path: Path) -> None:
    """``figure_png`` written to ``path`` (atomically)."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(figure_png(table))

TABLE2_CONDITIONS = ("standard", "slim", "stout", "floating")
TABLE2_DOMAINS = ("paper", "wide")
"""Training domains whose every seed's Table II conditions are tabulated (``wide`` last: the
targets are its)."""


def reachable_table(root: Path) -> pd.DataFrame:
    """The scripted hold's Γ per condition (``eval/reachable.csv``; the same for every run)."""
    for csv in sorted(Path(root).rglob("eval/reachable.csv")):
        return pd.read_csv(csv)
    return pd.DataFrame(columns=["condition", "kind", "scripted_linking"])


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


def noise_cost_sentence(rows: list[dict[str, Any]]) -> str:
    """What the largest σ costs each representation: success at σ = 0 and at the largest σ,
    mean over seeds (rows of ``results["noise_wide"]``).

    Args:
        rows: ``{"obs", "sigma", "linking", "success"}`` records.

    Returns:
        One sentence, e.g. ``σ = 0.3 m costs the `wide` policies, in success (mean over
        seeds): W+L 17.8 points (98.4 → 80.6 %), ...``.
    """
    frame = pd.DataFrame(rows)
    top = float(frame["sigma"].max())
    parts = []
    order = {o: k for k, o in enumerate(OBS_LABELS)}
    for obs, g in sorted(frame.groupby("obs", sort=False), key=lambda og: order.get(og[0], 99)):
        by = g.set_index("sigma")["success"]
        if 0.0 in by.index and top in by.index:
            parts.append(f"{OBS_LABELS.get(str(obs), str(obs))} "
                         f"{by[0.0] - by[top]:.1f} points ({by[0.0]:.1f} → {by[top]:.1f} %)")
    return (f"σ = {top:g} m costs the `wide` policies, in success (mean over seeds): "
            + ", ".join(parts) + ".")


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
    reach = reachable_table(root).set_index("condition")["scripted_linking"]
    table["scripted_linking"] = table["condition"].map(reach)
    searched = {name: row.get("searched")
                for name, row in ((calibration or {}).get("grid_reach") or {}).items()}
    table["searched_linking"] = table["condition"].map(
        lambda c: np.nan if searched.get(c) is None else float(searched[c]))
    out: dict[str, Any] = {"grid": _records(table), "ordering": {}, "targets": {}}
    for domain in dict.fromkeys(frame["domain"]):
        for kind in (None, "extrapolation"):
            key = domain if kind is None else f"{domain}/{kind}"
            out["ordering"][key] = ordering(frame, domain, kind)
    for domain in TABLE2_DOMAINS:
        t2 = table2_by_seed(root, domain)
        out[f"table2_{domain}"] = _records(t2.groupby(["obs", "condition"])["success"].agg(
            ["mean", "std", "count"]).reset_index())
    nz = noise_by_seed(root, "wide")
    out["noise_wide"] = _records(
        nz.groupby(["obs", "sigma"])[["linking", "success"]].mean().reset_index())
    out["targets"] = _targets(table, t2)  # t2: the wide domain's, the last of TABLE2_DOMAINS
    return out


def _targets(table: pd.DataFrame, t2: pd.DataFrame) -> dict[str, Any]:
    """The targets of ``wide`` W+L (``targets.yaml`` ``generalization``), each with its value,
    threshold and verdict."""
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


def _pm(mean: Any, sd: Any) -> str:
    """``mean ± sd`` in whole points; the mean alone for a single seed."""
    if mean is None:
        return "–"
    return f"{mean:.0f} ± {sd:.0f}" if sd is not None else f"{mean:.0f}"


def _points(x: float) -> str:
    """A gap in whole points, without a sign on zero (``-0.3`` is ``0``)."""
    return f"{round(float(x)) + 0:d}"


def findings(grid: list[dict[str, Any]]) -> list[str]:
    """One generated sentence per finding: per training domain × representation, the mean
    closed-loop success on the extrapolation conditions and how much of it the controls take
    away (open loop: blind to the episode; shuffled: blind to this person)."""
    frame = pd.DataFrame(grid)
    lines = []
    for (domain, obs), g in frame.groupby(["domain", "obs"], sort=False):
        ext = g[g["kind"] == "extrapolation"]
        text = (f"- {OBS_LABELS.get(obs, obs)} trained on `{domain}`: "
                f"{ext['closed_mean'].mean():.0f} % on the extrapolation conditions "
                f"(worst {ext.loc[ext['closed_mean'].idxmin(), 'condition']}: "
                f"{ext['closed_mean'].min():.0f} %)")
        if "gap_open_mean" in g and g["gap_open_mean"].notna().any():
            text += f"; the open-loop control costs it {_points(g['gap_open_mean'].mean())} points"
            if "gap_shuffled_mean" in g and g["gap_shuffled_mean"].notna().any():
                text += f", the shuffled one {_points(g['gap_shuffled_mean'].mean())}"
            text += " (mean over the grid, same episodes)"
        lines.append(text + ".")
    return lines


def _sd(sd: float | None) -> str:
    return "–" if sd is None else f"{sd:.1f}"


def _pm1(mean: float, sd: float | None) -> str:
    return f"{mean:.1f} ± {sd:.1f}" if sd is not None else f"{mean:.1f} (one seed)"


def page(ctx: Context) -> Page:
    """The generalisation page: ``markdown_lines`` and the figure."""
    res = ctx.results.get("generalization") or {}
    p = Page("generalization", "Generalisation: randomised training, the grid and its controls "
             "(beyond the paper)", markdown_lines(res))
    if res:
        p.figure("fig_generalization.png", figure_png(pd.DataFrame(res["grid"])),
                 "Closed-loop success per grid condition (bars, ± s.d. over seeds) and the "
                 "open-loop control (o), per representation and training domain.")
    return p


def markdown_lines(res: dict[str, Any]) -> list[str]:
    """The page's text: the grid table, the ordering, Table II and noise of the ``wide``
    policies and the targets (no data: how to make it)."""
    if not res:
        return ["- No run has a generalisation evaluation (`protocols=[generalization]`).", ""]
    lines = ["Success (%) per grid condition, mean ± s.d. over seeds (n = seeds; controls on the "
             "first seeds' 50 episodes): closed loop, open loop (first observation fed at "
             "every step), shuffled (another episode's observations), gap = closed − open "
             "(points, same episodes). Γ_scripted: the scripted reference hold on a still body "
             "at the condition (a fixed pose: below 1.5 means that pose does not hold there). "
             "Γ_search: where it does not, the best hold a search over mirrored arm poses "
             "finds on the still body there (kinematic, at most 5 mm inside the body; "
             "`wam.reach`, in the calibration): above 1.5 a hold exists, below it none was "
             "found.",
             "", "| condition | kind | trained on | obs | n | closed | open | shuffled | gap | "
             "Γ_scripted | Γ_search |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in res["grid"]:
        scripted, search = r.get("scripted_linking"), r.get("searched_linking")
        lines.append(
            f"| {r['condition']} | {r['kind']} | {r['domain']} | "
            f"{OBS_LABELS.get(r['obs'], r['obs'])} | {r['n']} | "
            f"{_pm(r.get('closed_mean'), r.get('closed_sd'))} | "
            f"{_pm(r.get('open_mean'), r.get('open_sd'))} | "
            f"{_pm(r.get('shuffled_mean'), r.get('shuffled_sd'))} | "
            f"{_pm(r.get('gap_open_mean'), r.get('gap_open_sd'))} | "
            f"{'–' if scripted is None else f'{scripted:.2f}'} | "
            f"{'–' if search is None else f'{search:.2f}'} |")
    lines += ["", *findings(res["grid"])]
    lines += ["", "Ordering of the representations (mean closed-loop success over the "
              "conditions; paired bootstrap over seeds, 95 % interval of the difference):", ""]
    for key, o in res["ordering"].items():
        means = ", ".join(f"{OBS_LABELS.get(k, k)} {_pm1(v, o['sd'][k])}"
                          for k, v in sorted(o["mean"].items(), key=lambda kv: -kv[1]))
        pairs = "; ".join(f"{a.replace('-', ' − ')}: {p['diff']:+.1f} [{p['ci95'][0]:+.1f}, "
                          f"{p['ci95'][1]:+.1f}] (n = {p['n_seeds']})"
                          for a, p in o["pairs"].items())
        lines.append(f"- trained on `{key}`: {means}" + (f"; {pairs}" if pairs else ""))
    for domain in TABLE2_DOMAINS:
        if not res.get(f"table2_{domain}"):
            continue
        lines += ["", f"Table II conditions for the `{domain}` policies (success %, mean ± s.d. "
                  "over seeds, each seed 5 × 100 episodes):", "",
                  "| obs | condition | mean | s.d. | seeds |", "|---|---|---|---|---|"]
        lines += [f"| {OBS_LABELS.get(r['obs'], r['obs'])} | {r['condition']} | "
                  f"{r['mean']:.1f} | {_sd(r['std'])} | {r['count']} |"
                  for r in res[f"table2_{domain}"]]
    if res.get("noise_wide"):
        lines += ["", "Perception noise (Fig. 8 protocol) for the `wide` policies: final Γ_U and "
                  "success (%) per σ, mean over seeds:", "",
                  "| obs | σ (m) | final Γ_U | success |", "|---|---|---|---|"]
        lines += [f"| {OBS_LABELS.get(r['obs'], r['obs'])} | {r['sigma']:g} | "
                  f"{r['linking']:.2f} | {r['success']:.0f} |" for r in res["noise_wide"]]
        lines += ["", noise_cost_sentence(res["noise_wide"])]
    if res.get("targets"):
        lines += ["", "Targets for `wide` W+L (issue #13):", "",
                  "| target | value | required | seeds | |", "|---|---|---|---|---|"]
        for name, t in res["targets"].items():
            where = f" ({t['condition']})" if "condition" in t else ""
            lines.append(f"| {name} | {t['value']:.1f}{where} | {t['target']} | "
                         f"{t['n_seeds']} | {'met' if t['met'] else 'missed'} |")
        lines += reach_sentences(res["grid"])
        lines += ["", "- Where a condition's episodes fail, by the person's placement after the "
                  "drift: `python tools/placement_edges.py reports/runs/wide`."]
    return [*lines, ""]


def reach_sentences(grid: list[dict[str, Any]]) -> list[str]:
    """What the reach search says about the extrapolation targets: the conditions where no
    searched hold passes and the `wide` W+L mean and minimum over the others, beside (not
    instead of) the targets' values (no lines when every searched condition has a hold).

    Args:
        grid: the grid rows (``results()["grid"]``).
    """
    frame = pd.DataFrame(grid)
    if "searched_linking" not in frame:
        return []
    no_hold = frame[frame["searched_linking"].notna()
                    & (frame["searched_linking"] <= SUCCESS_THRESHOLD)]
    if no_hold.empty:
        return []
    names = list(dict.fromkeys(no_hold["condition"]))
    best = no_hold.groupby("condition")["searched_linking"].first()
    wl = frame[(frame["domain"] == "wide") & (frame["obs"] == "wl")
               & (frame["kind"] == "extrapolation")]
    rest = wl[~wl["condition"].isin(names)]
    text = ("- No searched hold passes at " + ", ".join(f"{c} (best Γ {best[c]:.2f})"
                                                       for c in names)
            + ": the scene itself puts a full hold there out of Baxter's reach (as far as "
            "the search finds), and the extrapolation targets count it.")
    if len(rest):
        worst = str(rest.loc[rest["closed_mean"].idxmin(), "condition"])
        text += (f" Over the other extrapolation conditions `wide` W+L reaches "
                 f"{rest['closed_mean'].mean():.1f} % (worst {worst}: "
                 f"{rest['closed_mean'].min():.1f} %); the targets stay as measured above.")
    return ["", text]
