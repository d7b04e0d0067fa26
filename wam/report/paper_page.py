"""The main page, ``reports/README.md``: the summary, then the paper's figures and tables
(Fig. 6a, 6b, 8, Table II, Fig. 4, Fig. 7) of the runs the report shows."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pandas as pd

from . import fmt, groups, looks, summary
from .evalfiles import load_holds, load_matrices, primary_eval_dir
from .figures import fig4_heatmaps, fig6a_reward, fig6b_online_eval, fig7_holds, fig8_noise
from .page import Context, Page, link, table
from .protocols import LABELS
from .tables import CONDITIONS, SMOOTH_WINDOW, SUCCESS_THRESHOLD, success_table
from .targets import findings_lines, load_targets, lookup
from .videos import add_videos

TITLE = "Reproduction report: Yuan et al., ICRA 2019"
RUN_FIRST = "python -m wam.evaluate run_dir=RUN \"protocols=[success,floating,noise,pictures]\""


def _shown(ctx: Context, key: str) -> Any:
    return (ctx.results.get("groups") or {}).get(key)


def seed_rows(results: Mapping[str, Any]) -> list[list[str]]:
    """Every seed's value of every claim with a distribution, per protocol."""
    rows, seen = [], set()
    for claim in load_targets()["claims"]:
        if tuple(claim.get("path") or ()) in seen:  # a target on a number already listed
            continue
        seen.add(tuple(claim.get("path") or ()))
        for name, label in LABELS.items():
            dist = lookup((results.get("protocols") or {}).get(name), claim.get("path") or [])
            if dist and "seeds" in dist:
                digits = 1 if abs(dist["mean"]) >= 5 else 2
                rows.append([claim["claim"], label, ", ".join(
                    f"{s}: {fmt.num(v, digits)}" for s, v in dist["seeds"].items())])
    return rows


def table2_lines(table2: pd.DataFrame, by: Mapping[str, str]) -> list[str]:
    """Table II (``tables.success_table``) as markdown: one policy's batch mean ± s.d. beside
    the paper's, and the group of every row."""
    rows = []
    for r in table2.itertuples():
        ref = (f"{r.paper_mean:.1f}" + (f" ± {r.paper_std:.2f}" if r.paper_std == r.paper_std
                                        else " (text only)")) if r.paper_mean == r.paper_mean \
            else "not reported"
        rows.append([r.condition, f"{r.mean:.1f} ± {r.std:.2f}", r.n_episodes, ref,
                     f"`{by.get(r.condition, '?')}`"])
    return table(["condition", "one policy (%)", "episodes", "paper (%)", "group"], rows)


def _table2(ctx: Context) -> list[str]:
    table2 = success_table(ctx.collection.success, ctx.paper)
    lines = [f"Success = final Γ > {SUCCESS_THRESHOLD:g} after 10 steps. The paper's statistic, "
             "shown here as in the paper: one policy (the group's lowest seed), mean ± population "
             "s.d. over its 5 batches of 100 episodes — a secondary number: the summary's are "
             "over seeds. Files: `table_success.md`, `table_success.csv`.", ""]
    if table2.empty:
        return [*lines, f"No Table II data: evaluate a run first (`{RUN_FIRST}`).", ""]
    return [*lines, *table2_lines(table2, _shown(ctx, "success") or {})]


def page(ctx: Context) -> Page:
    """The main page (summary first, then the paper's figures and tables)."""
    res, col = ctx.results, ctx.collection
    versions = next((v for v in col.complete_runs["versions"] if isinstance(v, dict)), {})
    p = Page("README", TITLE, [*summary.lines(res, ctx.paper, versions)])
    if ctx.meta.get("evaluations"):  # the budget of Table II, Fig. 8, Fig. 4/7 (wam.report)
        p.lines += [str(ctx.meta["evaluations"]), ""]
    training = groups.names(list((_shown(ctx, "training") or {}).values()))
    p.lines += [f"## Fig. 6 — training ({training})", ""]
    if not col.episodes.empty:
        p.figure("fig6a_reward.png", fig6a_reward(col.episodes),
                 f"Reward mean per step of every episode, each run smoothed ({SMOOTH_WINDOW}-point "
                 "centred rolling mean), then averaged over seeds; band ±1 s.d. over seeds.")
    if not col.online_eval.empty:
        p.figure("fig6b_online_eval.png", fig6b_online_eval(col.online_eval, ctx.paper),
                 "Final Γ_U of one deterministic episode per seed every few training episodes, "
                 "mean over seeds (band: 95 % t-interval); dashed: the paper's W+L curve.")
    noise_group = _shown(ctx, "noise")
    p.lines += [f"## Fig. 8 — perception noise ({groups.names([noise_group or ''])})", ""]
    if col.noise.empty:
        p.lines += [f"No noise evaluation: `{RUN_FIRST}`.", ""]
    else:
        p.figure("fig8_noise.png", fig8_noise(col.noise, ctx.paper),
                 "Γ_U after each step per perception-noise σ, one policy (the group's lowest "
                 "seed), 100 episodes per σ; band: 95 % t-interval of the mean. Right: the "
                 "paper's curves (its bands look like ±1.96 s.d. of single episodes).")
    p.lines += ["## Table II — success rates", "", *_table2(ctx),
                "Every seed's value of the summary's numbers:", "",
                *table(["claim", "protocol", "per seed"], seed_rows(res)), *looks.lines(res)]
    eval_dir = primary_eval_dir(col)
    where = eval_dir.parent.relative_to(col.root) if eval_dir is not None else None
    matrices = load_matrices(eval_dir) if eval_dir else None
    holds = load_holds(eval_dir) if eval_dir else None
    p.lines += [f"## Fig. 4 and Fig. 7 — one episode (`{where}`)", ""]
    if matrices is not None:
        g0, g1 = (matrices.get(f"linking_{k}") for k in ("first", "final"))
        p.figure("fig4_heatmaps.png", fig4_heatmaps(matrices),
                 "W_U and L_U at the first and final step of the pictures protocol's episode "
                 "(the person at the square's centre, not a random draw: the rates are Table "
                 f"II's); Γ_U rises from {fmt.num(None if g0 is None else float(g0))} to "
                 f"{fmt.num(None if g1 is None else float(g1))}.")
    if holds and eval_dir is not None:
        conds = [c for c in CONDITIONS if c in holds]
        p.figure("fig7_holds.png", fig7_holds(holds, eval_dir),
                 "Final holds of the pictures protocol (centre-placed, one episode per "
                 f"condition: {', '.join(conds)}); the paper's examples are qualitative.")
    if matrices is None and not holds:
        p.lines += [f"No pictures: `{RUN_FIRST}`.", ""]
    add_videos(p, ctx, horizontal=False)
    horizontal = (_shown(ctx, "success") or {}).get("horizontal")
    found = findings_lines(res, set(_groups(res)) - {horizontal})
    if found:
        p.lines += ["## Findings", "", *found]
    p.lines += [f"Runs, commands, missing runs and stale texts: {link('provenance')}.", ""]
    return p


def _groups(results: Mapping[str, Any]) -> list[str]:
    """Every group the report shows (the paper sections' and the protocols')."""
    shown = results.get("groups") or {}
    out = [*(shown.get("training") or {}).values(), *(shown.get("success") or {}).values(),
           shown.get("noise") or "", *(shown.get("transport") or {}).values()]
    for res in (results.get("protocols") or {}).values():
        out += list(res["groups"].values())
    return [g for g in dict.fromkeys(out) if g]
