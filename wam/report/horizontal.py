"""The horizontal hold page (the paper shows it, with no number): the shipped horizontal
policy's Table II rows, every horizontal run by its water model and algorithm, their online
evaluations, the rendered holds and videos."""

from __future__ import annotations

import pandas as pd

from . import fmt, water
from .figures import GAMMA_H, fig7_holds
from .page import Context, Page, table
from .targets import findings_lines
from .videos import add_videos


def page(ctx: Context) -> Page:
    """The horizontal page (no data: says so)."""
    res = ctx.results
    p = Page("horizontal", "The horizontal hold (beyond the paper's numbers)", [])
    rows = {c: r for c, r in (res.get("success") or {}).items()
            if c.startswith("horizontal") and r}
    if rows:
        group = (res.get("groups") or {}).get("success", {}).get("horizontal", "?")
        p.lines += [f"Table II protocol on the lying body, one policy (`{group}`), mean ± "
                    "population s.d. over 5 batches of 100 episodes (success: final Γ_H > 1.5):",
                    "", *table(["condition", "success (%)", "episodes"],
                               [[c, f"{fmt.num(r['mean'], 1)} ± {fmt.num(r['std'], 2)}",
                                 r["n_episodes"]] for c, r in rows.items()])]
        p.lines += findings_lines(res, {group}, only=group)
    training = pd.DataFrame((res.get("water") or {}).get("training") or [])
    if not training.empty:
        p.lines += ["Every horizontal run (standard body, waves) by the water it trained in "
                    "(the final evaluation of `wam.run`, deterministic episodes):", "",
                    *table(["experiment", "water", "algo", "episodes", "seed", "success",
                            "mean final Γ_H"],
                           [[r.experiment, r.trained_water, r.algo, r.episodes, r.seed,
                             f"{fmt.num(r.success, 1)} % of {r.n}", fmt.num(r.final_linking)]
                            for r in training.itertuples()])]
    online = water.online_table(ctx.everything.root)
    if not online.empty:
        p.figure("fig_horizontal_online.png", water.online_figure(online),
                 "Online evaluation of the horizontal runs: final Γ_H of one deterministic "
                 f"episode every 10 training episodes, mean of {water.SMOOTH} evaluations.")
    holds = water.horizontal_holds(ctx.everything.root)
    if holds is not None:
        p.figure("fig_horizontal_holds.png", fig7_holds(*holds, gamma=GAMMA_H),
                 "Final holds of the shipped horizontal policy on the three bodies (pictures "
                 "protocol, one centre-placed episode each; Γ_H).")
    add_videos(p, ctx, horizontal=True)
    return p if p.lines else Page(p.name, p.title, ["No horizontal runs.", ""])
