"""The generalisation page: the grid with its controls, the ordering of the representations,
the `wide` policies' Table II, noise and targets (``results.json["generalization"]``).

Every complete run with ``eval/generalization.csv`` (``protocols=[generalization]``) counts,
grouped by its config without the seed and shown by representation (``obs``) and training
domain; two configs of one obs and domain are two rows, ``<obs> (<group>)``, never pooled. Per
condition and group: mean ± s.d. over seeds of the closed-loop success and of the controls
(open loop, shuffled; runs that have them) and the gap closed − open. A condition where no
searched hold passes (``reach_of``: out of reach) stays in the grid and is left out of every
mean over conditions (``seed_means``), which are distributions over seeds per training (the
protocol, else the domain) and representation, ordered by paired differences seed by seed.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from .collect import Collection
from .evaluate_missing import SUCCESS
from .figures import generalization_bars
from .page import Context, Page, budget, dist_cell, png, table
from .stats import (
    OBS_LABELS,
    SUCCESS_THRESHOLD,
    distribution,
    ordering_verdict,
    paired_difference,
    records,
)
from .targets import load_targets, target

FRAME_COLUMNS = ["experiment", "group", "obs", "base_obs", "domain", "protocol", "trained",
                 "seed", "condition", "kind", "feed", "episode", "final_linking", "success"]
"""``obs``: the mode, ``<obs> (<group>)`` where two groups share it and the domain;
``base_obs``: the mode alone; ``trained``: the protocol of a paper-domain run, else the domain."""
TABLE2_CONDITIONS = ("standard", "slim", "stout", "floating")
TABLE2_DOMAINS = ("paper", "wide")
"""Domains whose every seed's Table II conditions are tabulated (``wide`` last: its targets)."""
REACH = ("reachable", "out of reach", "not searched")
"""A hold passes there (scripted or searched); none of the searched holds passes (shown, left
out of the means); the scripted pose fails and no search was made (kept in the means)."""
PAIR_LABELS = {"wl-w": "W+L − W", "w-pos": "W − P", "wl-pos": "W+L − P"}


def collect_generalization(collection: Collection) -> pd.DataFrame:
    """``FRAME_COLUMNS`` rows of every complete run with a generalisation evaluation."""
    frame = collection.generalization
    if frame.empty:
        return pd.DataFrame(columns=FRAME_COLUMNS)
    frame = frame.assign(base_obs=frame["obs"], trained=[
        (p if d == "paper" and isinstance(p, str) else None) or d
        for p, d in zip(frame["protocol"], frame["domain"], strict=True)])
    return by_config(frame[FRAME_COLUMNS].reset_index(drop=True), ["domain", "obs"])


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
    """Success (%) per run × condition: closed loop, each control, and the gap to the closed
    loop on the control's episodes (``gap_open``, ``gap_shuffled``)."""
    keys = ["domain", "obs", "group", "seed", "condition", "kind"]
    keys += [k for k in ("base_obs", "trained") if k in frame]
    rows = []
    for key, g in frame.groupby(keys, sort=False):
        closed = g[g["feed"] == "closed"]
        row: dict[str, Any] = {**dict(zip(keys, key, strict=True)),
                               "closed": 100.0 * closed["success"].mean(),
                               "linking": closed["final_linking"].mean()}
        for feed in ("open", "shuffled"):
            ctrl = g[g["feed"] == feed]
            if len(ctrl):
                row[feed] = 100.0 * ctrl["success"].mean()
                same = closed[closed["episode"].isin(ctrl["episode"])]
                row[f"gap_{feed}"] = 100.0 * same["success"].mean() - row[feed]
        rows.append(row)
    return pd.DataFrame(rows)


def generalization_table(frame: pd.DataFrame) -> pd.DataFrame:
    """Per condition × domain × obs: mean and s.d. over seeds of the closed loop, final Γ, the
    controls and the gaps; ``n`` seeds (and ``n_controls``)."""
    seeds = per_seed(frame)
    keys = ["condition", "kind", "domain", "obs", "group"]
    keys += [k for k in ("trained", "base_obs") if k in seeds]
    rows = []
    for key, g in seeds.groupby(keys, sort=False):
        row: dict[str, Any] = {**dict(zip(keys, key, strict=True)), "n": len(g)}
        for col in ("closed", "linking", "open", "shuffled", "gap_open", "gap_shuffled"):
            if col in g and g[col].notna().any():
                values = g[col].dropna()
                row[f"{col}_mean"] = float(values.mean())
                row[f"{col}_sd"] = float(values.std(ddof=1)) if len(values) > 1 else np.nan
                if col == "open":
                    row["n_controls"] = len(values)
        rows.append(row)
    out = pd.DataFrame(rows)
    if out.empty:
        return out
    conditions, rank = list(dict.fromkeys(frame["condition"])), list(OBS_LABELS)
    out = out.assign(_c=out["condition"].map(conditions.index),
                     _d=(out["domain"] != "paper").astype(int),
                     _o=out["obs"].map(lambda o: rank.index(o) if o in rank else len(rank)))
    out = out.sort_values(["_c", "_d", "domain", "_o"], kind="stable")
    return out.drop(columns=["_c", "_d", "_o"]).reset_index(drop=True)


def ordering(means: pd.DataFrame, trained: str, kind: str = "grid") -> dict[str, Any]:
    """The representations trained by ``trained`` on one ``kind`` of ``seed_means``: each
    one's distribution over seeds, every pair's paired difference and the ordering verdict; a
    mode with two configs of that training is left out (two configs are never paired)."""
    mine = means[(means["trained"] == trained) & (means["kind"] == kind)]
    single = mine.groupby("base_obs")["group"].nunique() == 1
    by = {o: {int(s): float(v) for s, v in zip(g["seed"], g["success"], strict=True)}
          for o, g in mine.groupby("base_obs") if single[o]}
    obs = [o for o in OBS_LABELS if o in by]
    pairs = {f"{a}-{b}": paired_difference(by[a], by[b])
             for i, a in enumerate(obs) for b in obs[i + 1:]}
    verdict = ordering_verdict(list(pairs.values())) if len(obs) == len(OBS_LABELS) else "no data"
    return {"trained": trained, "kind": kind, "mean": {o: distribution(by[o]) for o in obs},
            "pairs": pairs, "verdict": verdict}


def reach_of(reachable: pd.DataFrame, calibration: Mapping[str, Any] | None) -> pd.DataFrame:
    """Per condition of ``reachable.csv`` (the scripted hold's Γ) and of the calibration's
    ``grid_reach``: ``scripted_linking``, ``searched_linking`` (NaN: not searched), ``reach``."""
    found = {c: r.get("searched") for c, r in ((calibration or {}).get("grid_reach") or {}).items()}
    out = reachable[["condition", "scripted_linking"]]
    extra = [c for c in found if c not in set(out["condition"])]
    out = pd.concat([out, pd.DataFrame({"condition": extra, "scripted_linking": np.nan})],
                    ignore_index=True) if extra else out.copy()
    out["searched_linking"] = [np.nan if found.get(c) is None else float(found[c])
                               for c in out["condition"]]
    best = out[["scripted_linking", "searched_linking"]].max(axis=1)
    out["reach"] = np.where(best > SUCCESS_THRESHOLD, REACH[0], np.where(
        out["searched_linking"].notna(), REACH[1], REACH[2]))
    return out


def seed_means(frame: pd.DataFrame, out_of_reach: set[str]) -> pd.DataFrame:
    """Closed-loop success (%) per run, mean over the reachable conditions of each ``kind``
    and of all (``grid``): rows trained, group, obs, base_obs, seed, kind, success, conditions."""
    keys = ["trained", "group", "obs", "base_obs", "seed"]
    if frame.empty:
        return pd.DataFrame(columns=[*keys, "kind", "success", "conditions"])
    seeds = per_seed(frame)
    seeds = seeds[~seeds["condition"].isin(out_of_reach)]
    out = pd.concat([seeds.assign(kind="grid"), seeds]).groupby(
        [*keys, "kind"], sort=False)["closed"].agg(["mean", "count"])
    return out.rename(columns={"mean": "success", "count": "conditions"}).reset_index()


def table2_by_seed(collection: Collection, domain: str) -> pd.DataFrame:
    """Success (%) per obs × seed × upright Table II condition of the runs of ``domain``."""
    success = collection.domain(domain).success
    success = success[(success["scenario"] == "upright")
                      & success["condition"].isin(TABLE2_CONDITIONS)]
    success = by_config(success, ["obs"])
    if success.empty:
        return pd.DataFrame(columns=["obs", "seed", "condition", "success"])
    return success.groupby(["obs", "seed", "condition"])["success"].mean().mul(100.0).reset_index()


def noise_by_seed(collection: Collection, domain: str) -> pd.DataFrame:
    """Final Γ_U and success (%) per obs × seed × σ of the noise protocol."""
    noise = by_config(collection.domain(domain).noise, ["obs"])
    if noise.empty:
        return pd.DataFrame(columns=["obs", "seed", "sigma", "linking", "success"])
    g = noise[noise["step"] == noise["step"].max()].groupby(["obs", "seed", "sigma"])["linking"]
    return pd.DataFrame({"linking": g.mean(), "success": g.apply(
        lambda x: 100.0 * (x > SUCCESS_THRESHOLD).mean())}).reset_index()


def results(collection: Collection, calibration: Mapping[str, Any] | None = None
            ) -> dict[str, Any]:
    """``results.json["generalization"]`` (``{}`` without a generalisation evaluation);
    ``calibration``'s ``grid_reach`` gives each condition's searched hold."""
    frame = collect_generalization(collection)
    if frame.empty:
        return {}
    grid = generalization_table(frame)
    reach = reach_of(collection.reachable, calibration).set_index("condition")
    for col in ("scripted_linking", "searched_linking", "reach"):
        grid[col] = grid["condition"].map(reach[col])
    shared = grid.groupby(["trained", "base_obs"])["group"].transform("nunique") > 1
    grid["label"] = grid["base_obs"].map(lambda o: OBS_LABELS.get(o, o)).where(~shared,
                                                                               grid["obs"])
    gone = set(reach.index[reach["reach"] == REACH[1]])
    rank = {o: i for i, o in enumerate(OBS_LABELS)}
    means = seed_means(frame, gone).sort_values(["trained", "base_obs"], key=lambda c: c.map(
        lambda v: rank.get(v, ["paper", "recipe"].index(v) if v in ("paper", "recipe") else 9)),
        kind="stable")
    out: dict[str, Any] = {"grid": records(grid), "out_of_reach": sorted(gone), "means": [],
                           "ordering": {}, "targets": {}}
    for (trained, obs, group, kind), g in means.groupby(["trained", "obs", "group", "kind"],
                                                        sort=False):
        out["means"].append({"trained": trained, "obs": obs, "group": group, "kind": kind,
                             "label": grid.loc[grid["group"] == group, "label"].iloc[0],
                             "conditions": int(g["conditions"].max()),
                             **(distribution(dict(zip(g["seed"], g["success"], strict=True)))
                                or {})})
    for trained in dict.fromkeys(frame["trained"]):
        for kind in ("grid", "extrapolation"):
            key = trained if kind == "grid" else f"{trained}/{kind}"
            out["ordering"][key] = ordering(means, trained, kind)
    for domain in TABLE2_DOMAINS:
        t2 = table2_by_seed(collection, domain)
        out[f"table2_{domain}"] = records(t2.groupby(["obs", "condition"])["success"].agg(
            ["mean", "std", "count"]).reset_index())
        out[f"table2_{domain}_budget"] = budget(
            collection, collection.domain(domain).success["path"], SUCCESS, "{b} × {e}")
    out["noise_wide"] = records(noise_by_seed(collection, "wide").groupby(["obs", "sigma"])[
        ["linking", "success"]].mean().reset_index())
    out["targets"] = _targets(grid[~grid["condition"].isin(gone)], t2)  # t2: wide's (last)
    return out


def _targets(grid: pd.DataFrame, t2: pd.DataFrame) -> dict[str, Any]:
    """The targets of ``wide`` W+L (``targets.yaml`` ``generalization``) on the reachable rows."""
    goals = load_targets()["generalization"]
    wl = grid[(grid["domain"] == "wide") & (grid["obs"] == "wl")]
    t2wl = t2[t2["obs"] == "wl"].groupby("condition")["success"].agg(["mean", "count"])
    out: dict[str, Any] = {f"table2_{c}": target(float(t2wl.loc[c, "mean"]), goals["table2"], "%",
                                                 n_seeds=int(t2wl.loc[c, "count"]))
                           for c in TABLE2_CONDITIONS if c in t2wl.index}
    ext = wl[wl["kind"] == "extrapolation"]
    if len(ext):
        n, worst = int(ext["n"].min()), str(ext.loc[ext["closed_mean"].idxmin(), "condition"])
        out["extrapolation_mean"] = target(float(ext["closed_mean"].mean()),
                                           goals["extrapolation_mean"], "%", n_seeds=n)
        out["extrapolation_min"] = target(float(ext["closed_mean"].min()),
                                          goals["extrapolation_min"], "%", condition=worst,
                                          n_seeds=n)
    drift = wl[wl["condition"].str.contains("drift")]
    drift = drift[drift["gap_open_mean"].notna()] if "gap_open_mean" in drift else drift.iloc[:0]
    for _, row in drift.iterrows():
        out[f"drift_gap_{row['condition']}"] = target(
            float(row["gap_open_mean"]), goals["drift_gap"], "points",
            n_seeds=int(row.get("n_controls", 0) or 0))
    return out


def _pm(mean: Any, sd: Any) -> str:
    """``mean ± sd`` in whole points; the mean alone for a single seed."""
    return "–" if mean is None else f"{mean:.0f} ± {sd:.0f}" if sd is not None else f"{mean:.0f}"


def _points(x: float) -> str:
    """A gap in whole points, without a sign on zero (``-0.3`` is ``0``)."""
    return f"{round(float(x)) + 0:d}"


def noise_cost_sentence(rows: list[dict[str, Any]]) -> str:
    """What the largest σ costs each representation in success (``noise_wide`` rows)."""
    frame = pd.DataFrame(rows)
    top, parts, order = float(frame["sigma"].max()), [], list(OBS_LABELS)
    for obs, g in sorted(frame.groupby("obs", sort=False),
                         key=lambda og: order.index(og[0]) if og[0] in order else 99):
        by = g.set_index("sigma")["success"]
        if 0.0 in by.index and top in by.index:
            parts.append(f"{OBS_LABELS.get(str(obs), str(obs))} "
                         f"{by[0.0] - by[top]:.1f} points ({by[0.0]:.1f} → {by[top]:.1f} %)")
    return (f"σ = {top:g} m costs the `wide` policies, in success (mean over seeds): "
            + ", ".join(parts) + ".")


def findings(grid: list[dict[str, Any]]) -> list[str]:
    """Per training × representation: the mean closed-loop success on the reachable
    extrapolation conditions and what the controls take away."""
    frame = pd.DataFrame(grid)
    frame = frame.assign(trained=frame.get("trained", frame["domain"]))
    frame = frame.assign(label=frame.get("label", frame["obs"].map(lambda o: OBS_LABELS.get(o, o))))
    lines = []
    for (trained, obs), g in frame.groupby(["trained", "label"], sort=False):
        ext = g[(g["kind"] == "extrapolation") & (g.get("reach") != "out of reach")]
        if ext.empty:
            continue
        text = (f"- {obs} trained by `{trained}`: {ext['closed_mean'].mean():.0f} % on the "
                "reachable extrapolation conditions (worst "
                f"{ext.loc[ext['closed_mean'].idxmin(), 'condition']}: "
                f"{ext['closed_mean'].min():.0f} %)")
        if "gap_open_mean" in g and g["gap_open_mean"].notna().any():
            text += f"; the open-loop control costs it {_points(g['gap_open_mean'].mean())} points"
            if "gap_shuffled_mean" in g and g["gap_shuffled_mean"].notna().any():
                text += f", the shuffled one {_points(g['gap_shuffled_mean'].mean())}"
            text += " (mean over the grid, same episodes)"
        lines.append(text + ".")
    return lines


def _means_lines(res: dict[str, Any]) -> list[str]:
    rows: dict[tuple[str, str], dict[str, str]] = {}
    for m in res.get("means") or []:
        rows.setdefault((m["trained"], m["label"]), {})[m["kind"]] = \
            dist_cell(m, 1) + f", {m['conditions']} conditions"
    gone = res.get("out_of_reach") or []
    best = {r["condition"]: r.get("searched_linking") for r in res["grid"]}
    note = ("Out of reach: " + ", ".join(f"{c} (best searched hold Γ {best[c]:.2f} ≤ "
                                         f"{SUCCESS_THRESHOLD:g})" for c in gone)
            + ": no searched hold passes there, so the scene puts a full hold out of Baxter's "
            "reach (as far as the search finds). It stays in the grid table, marked, and is "
            "left out of every mean below, which are over the reachable conditions."
            ) if gone else "Every condition is reachable (or not searched): the means are " \
        "over all of them."
    return ["", "Closed-loop success (%) over the grid's conditions, per seed, then mean [95 % "
            "bootstrap interval], IQM over seeds:", "", note, "",
            *table(["trained by", "obs", "interpolation", "extrapolation", "whole grid"],
                   [[f"`{t}`", o, *(v.get(k, "—") for k in ("interpolation", "extrapolation",
                                                            "grid"))]
                    for (t, o), v in rows.items()])[:-1]]


def markdown_lines(res: dict[str, Any]) -> list[str]:
    """The page's text (no data: how to make it)."""
    if not res:
        return ["- No run has a generalisation evaluation (`protocols=[generalization]`).", ""]
    def fix(x: Any) -> str:
        return "–" if x is None else f"{x:.2f}"
    lines = ["Success (%) per grid condition, mean ± s.d. over seeds (n = seeds; controls on the "
             "first seeds' 50 episodes): closed loop, open loop (first observation fed at "
             "every step), shuffled (another episode's observations), gap = closed − open "
             "(points, same episodes). Γ_scripted: the scripted reference hold on a still body "
             "at the condition (a fixed pose: below 1.5 means that pose does not hold there). "
             "Γ_search: where it does not, the best hold a search over mirrored arm poses "
             "finds on the still body there (kinematic, at most 5 mm inside the body; "
             "`wam.reach`, in the calibration): above 1.5 a hold exists, below it none was "
             "found.", "",
             *table(["condition", "kind", "trained on", "obs", "n", "closed", "open", "shuffled",
                     "gap", "Γ_scripted", "Γ_search"],
                    [[r["condition"], r["kind"], r.get("trained", r["domain"]),
                      r.get("label", OBS_LABELS.get(r["obs"], r["obs"])), r["n"],
                      *(_pm(r.get(f"{c}_mean"), r.get(f"{c}_sd"))
                        for c in ("closed", "open", "shuffled", "gap_open")),
                      fix(r.get("scripted_linking")),
                      fix(r.get("searched_linking")) + (" (out of reach)" if r.get("reach")
                                                        == "out of reach" else "")]
                     for r in res["grid"]])[:-1], *_means_lines(res), "", *findings(res["grid"]),
             "", "Ordering of the representations (closed-loop success, mean over the reachable "
             "conditions, paired difference seed by seed, 95 % bootstrap interval; reproduced "
             "only when every interval lies above zero):", ""]
    for o in res["ordering"].values():
        pairs = "; ".join(f"{PAIR_LABELS.get(a, a)} {dist_cell(p, 1)}"
                          for a, p in o["pairs"].items() if p)
        lines.append(f"- `{o['trained']}`, {o['kind']}: {pairs or 'no pair'}: {o['verdict']}")
    for domain in TABLE2_DOMAINS:
        if res.get(f"table2_{domain}"):
            lines += ["", f"Table II conditions for the `{domain}` policies (success %, mean ± "
                      f"s.d. over seeds, each seed {res.get(f'table2_{domain}_budget', '?')} "
                      "episodes):", "",
                      *table(["obs", "condition", "mean", "s.d.", "seeds"],
                             [[OBS_LABELS.get(r["obs"], r["obs"]), r["condition"],
                               f"{r['mean']:.1f}", "–" if r["std"] is None else f"{r['std']:.1f}",
                               r["count"]] for r in res[f"table2_{domain}"]])[:-1]]
    if res.get("noise_wide"):
        lines += ["", "Perception noise (Fig. 8 protocol) for the `wide` policies: final Γ_U and "
                  "success (%) per σ, mean over seeds:", "",
                  *table(["obs", "σ (m)", "final Γ_U", "success"],
                         [[OBS_LABELS.get(r["obs"], r["obs"]), f"{r['sigma']:g}",
                           f"{r['linking']:.2f}", f"{r['success']:.0f}"]
                          for r in res["noise_wide"]]), noise_cost_sentence(res["noise_wide"])]
    if res.get("targets"):
        gone = res.get("out_of_reach") or []
        lines += ["", "Targets for `wide` W+L (issue #13):", "",
                  *table(["target", "value", "required", "seeds", ""],
                         [[name, f"{t['value']:.1f}" + (f" ({t['condition']})" if "condition"
                                                        in t else ""), t["target"], t["n_seeds"],
                           "met" if t["met"] else "missed"]
                          for name, t in res["targets"].items()])[:-1],
                  *(["", "- The extrapolation targets are over the reachable conditions: "
                     f"{', '.join(gone)} (out of reach, see above) is left out of them."]
                    if gone else []),
                  "", "- Where a condition's episodes fail, by the person's placement after the "
                  "drift: `python tools/placement_edges.py reports/runs/wide`."]
    return [*lines, ""]


def page(ctx: Context) -> Page:
    res = ctx.results.get("generalization") or {}
    p = Page("generalization", "Generalisation: randomised training, the grid and its controls "
             "(beyond the paper)", markdown_lines(res))
    if res:
        bars = generalization_bars(pd.DataFrame(res["grid"]))
        p.figure("fig_generalization.png", png(bars, 110),
                 "Closed-loop success per grid condition (bars, ± s.d. over seeds) and the "
                 "open-loop control (o), per representation and training domain.")
    return p
