"""The horizontal hold (the paper shows it, with no number): the shipped horizontal policy's
Table II rows beside the distribution over the seeds of ``groups.SEEDS_EXPERIMENT`` (the
shipped recipe trained on every seed, issue #28), every horizontal run by water model and
algorithm, their online evaluations, the rendered holds and videos."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pandas as pd

from . import water
from .collect import Collection
from .evaluate_missing import SUCCESS
from .figures import GAMMA_H, fig7_holds, horizontal_online
from .groups import SEEDS_EXPERIMENT
from .page import (
    Context,
    Page,
    add_videos,
    budget,
    dist_cell,
    holds_caption,
    num,
    prose,
    seeds_cell,
    table,
)
from .stats import distribution
from .targets import findings_lines

CONDITIONS = ("horizontal", "horizontal-slim", "horizontal-stout")
"""The lying standard, slim and stout bodies (``eval/success.csv`` conditions)."""


def results(everything: Collection) -> dict[str, Any]:
    """``results.json["horizontal_seeds"]`` (``{}`` without the experiment): its group (the one
    with most seeds), ``seeds``, per condition the success (%) over seeds
    (``stats.distribution``), every seed's training wall time."""
    runs = everything.complete_runs
    runs = runs[runs["experiment"] == SEEDS_EXPERIMENT]
    if runs.empty:
        return {}
    group = str(runs.groupby("group")["seed"].nunique().sort_index().idxmax())
    runs = runs[runs["group"] == group].sort_values("seed")
    success = everything.success[everything.success["group"] == group]
    conditions = {c: distribution({int(s): 100.0 * float(v) for s, v in g.groupby("seed")[
        "success"].mean().items()}) for c, g in success.groupby("condition") if c in CONDITIONS}
    wall = {str(int(r.seed)): float(r.wall_time_s) for r in runs.itertuples()}
    return {"group": group, "seeds": [int(s) for s in runs["seed"]],
            "conditions": {c: conditions[c] for c in CONDITIONS if c in conditions},
            "wall_time_s": wall, "total_wall_time_s": float(sum(wall.values()))}


def seeds_rows(results: Mapping[str, Any]) -> list[list[str]]:
    """Per condition: the shipped policy (batch mean ± s.d.) and the seeds' distribution."""
    seeds = (results.get("horizontal_seeds") or {}).get("conditions") or {}
    shipped = results.get("success") or {}
    return [[c, f"{num(shipped[c]['mean'], 1)} ± {num(shipped[c]['std'], 2)}"
             if shipped.get(c) else "—", dist_cell(seeds.get(c), 1), seeds_cell(seeds.get(c), 1)]
            for c in CONDITIONS if shipped.get(c) or seeds.get(c)]


def seeds_table(results: Mapping[str, Any]) -> list[str]:
    """``seeds_rows`` as a table."""
    return table(["condition", "shipped policy", "over seeds", "per seed"], seeds_rows(results))


def seeds_lines(results: Mapping[str, Any], evaluated: str = "?") -> list[str]:
    """The shipped policy beside every seed of the recipe (``evaluated``: each seed's
    evaluation budget, ``page.budget``; no seeds: nothing)."""
    res = results.get("horizontal_seeds") or {}
    if not res:
        return []
    return [prose("horizontal.seeds", group=res["group"], evaluated=evaluated,
                  seeds=", ".join(map(str, res["seeds"]))), "", *seeds_table(results)]


def reach_lines(calibration: Mapping[str, Any] | None,
                results: Mapping[str, Any]) -> list[str]:
    """Whether a cradle exists on each lying body (``calibration.json``'s ``cradle_reach``:
    the kinematic search at each height the waves sweep) beside the seeds' success."""
    reach = (calibration or {}).get("cradle_reach") or {}
    seeds = (results.get("horizontal_seeds") or {}).get("conditions") or {}
    rows = []
    for condition in CONDITIONS:
        body = condition.removeprefix("horizontal").removeprefix("-") or "standard"
        heights = reach.get(body) or {}
        if not heights:
            continue
        found = [float(h["searched"]) for h in heights.values()]
        above = [dz for dz, h in heights.items() if float(h["searched"]) > reach["linking_ref"]]
        rows.append([condition, f"{len(above)} of {len(found)}",
                     f"{num(min(found))}–{num(max(found))}", dist_cell(seeds.get(condition), 1)])
    if not rows:
        return []
    return [f"Does a cradle exist? The kinematic search from below (`python -m wam.calibrate "
            f"--cradle-reach`, at {reach.get('git_commit', '?')}) at each still-body height the "
            "waves sweep: heights where its Γ_H passes 1.5 (a cradle exists there), the range of "
            "the searched Γ_H, beside the seeds' success (docs/horizontal.md):", "",
            *table(["condition", "heights with a cradle", "searched Γ_H", "success over seeds"],
                   rows)]


def page(ctx: Context) -> Page:
    """The horizontal page (no data: says so)."""
    res, everything, success = ctx.results, ctx.everything, ctx.collection.success
    p = Page("horizontal", "The horizontal hold (beyond the paper's numbers)", [])
    rows = {c: r for c, r in (res.get("success") or {}).items() if c.startswith("horizontal")
            and r}
    if rows:
        group = (res.get("groups") or {}).get("success", {}).get("horizontal", "?")
        batches = budget(ctx.collection, success.loc[success["condition"].isin(list(rows)),
                                                     "path"], SUCCESS, "{b} batch{es} of {e}")
        p.lines += [f"Table II protocol on the lying body, one policy (`{group}`), mean ± "
                    f"population s.d. over {batches} episodes (success: final Γ_H > 1.5):",
                    "", *table(["condition", "success (%)", "episodes"],
                               [[c, f"{num(r['mean'], 1)} ± {num(r['std'], 2)}",
                                 r["n_episodes"]] for c, r in rows.items()])]
        p.lines += findings_lines(res, {group}, only=group)
    seeds = everything.success[everything.success["group"] == (res.get("horizontal_seeds")
                                                                or {}).get("group")]
    p.lines += seeds_lines(res, budget(everything, seeds["path"], SUCCESS))
    p.lines += reach_lines(ctx.meta.get("calibration"), res)
    training = pd.DataFrame((res.get("water") or {}).get("training") or [])
    if not training.empty:
        p.lines += ["Every horizontal run (standard body, waves) by the water it trained in "
                    "(the final evaluation of `wam.run`, deterministic episodes):", "",
                    *table(["experiment", "water", "algo", "episodes", "seed", "success",
                            "mean final Γ_H"],
                           [[r.experiment, r.trained_water, r.algo, r.episodes, r.seed,
                             f"{num(r.success, 1)} % of {r.n}", num(r.final_linking)]
                            for r in training.itertuples()])]
    online = water.online_table(ctx.everything)
    if not online.empty:
        p.figure("fig_horizontal_online.png", horizontal_online(online, water.SMOOTH),
                 "Online evaluation of the horizontal runs: final Γ_H of one deterministic "
                 f"episode every 10 training episodes, mean of {water.SMOOTH} evaluations.")
    holds = water.horizontal_holds(ctx.everything)
    if holds is not None:
        p.figure("fig_horizontal_holds.png", fig7_holds(*holds, gamma=GAMMA_H), holds_caption(
            holds[0], "Final holds of the shipped horizontal policy on the three bodies (Γ_H)"))
    add_videos(p, ctx, horizontal=True)
    return p if p.lines else Page(p.name, p.title, ["No horizontal runs.", ""])
