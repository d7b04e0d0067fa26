"""The main page, ``reports/README.md``: the summary (every claim of ``targets.yaml``: the
paper's number, this project's under the paper's protocol and the recipe, each a distribution
over seeds, the verdict), how this setup differs from the paper's, then the paper's figures and
tables (Fig. 6a, 6b, 8, Table II, the open-loop control, Fig. 4, Fig. 7) of the shown runs."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pandas as pd

from . import groups
from .evaluate_missing import SUCCESS
from .figures import fig4_heatmaps, fig6a_reward, fig6b_online_eval, fig7_holds, fig8_noise
from .horizontal import seeds_table
from .page import (
    EVALUATE_CONTROLS,
    PAGES,
    PAIR_LABELS,
    Context,
    Page,
    add_videos,
    budget,
    digits_of,
    dist_cell,
    holds_caption,
    link,
    load_holds,
    load_matrices,
    num,
    primary_eval_dir,
    prose,
    report_groups,
    seeds_cell,
    table,
)
from .protocols import LABELS
from .results import DRIFT, TABLE2
from .stats import (
    OBS_LABELS,
    SMOOTH_WINDOW,
    SUCCESS_THRESHOLD,
    PaperReference,
    goal_verdict,
    success_table,
)
from .targets import findings_lines, goal_of, load_targets, lookup, paper_value

TITLE = "Reproduction report: Yuan et al., ICRA 2019"
RUN_FIRST = "python -m wam.evaluate run_dir=RUN \"protocols=[success,floating,noise,pictures]\""


def _paper_cell(paper: PaperReference, claim: Mapping[str, Any]) -> str:
    paths, value = claim.get("paper") or [], paper_value(paper, claim)
    if value is None:
        return "not reported"
    ref = lookup(paper, paths[0]) if len(paths) == 1 else None
    if isinstance(ref, dict):
        return (f"{num(value, 1)} ± {num(ref['std'], 2)} (batch s.d.)"
                if ref.get("std") is not None else f"{num(value, 1)} (text only)")
    return num(value, digits_of(value))


def seed_verdict(dist: Mapping[str, Any] | None, goal: float) -> str:
    """Whether every seed reaches ``goal``: ``every seed ≥ 98 %: met (10 seeds)`` or ``...:
    missed on seeds 3, 5 (82.8, 90.2 %)``."""
    if not dist:
        return "no data"
    low = {s: v for s, v in dist["seeds"].items() if v < goal}
    head = f"every seed ≥ {num(goal, 0)} %: "
    if not low:
        return head + f"met ({len(dist['seeds'])} seeds)"
    return head + (f"missed on seed{'s' if len(low) > 1 else ''} {', '.join(low)} "
                   f"({', '.join(num(v, 1) for v in low.values())} %)")


def _cell(res: Mapping[str, Any] | None, claim: Mapping[str, Any], goal: float | None
          ) -> tuple[str, str]:
    """A claim's cell and verdict for one protocol's results."""
    if "ordering" in claim:
        ordering = lookup(res, ["ordering", claim["ordering"]]) if res else None
        pairs = (ordering or {}).get("pairs") or {}
        return ("; ".join(f"{PAIR_LABELS.get(k, k)} {dist_cell(p, 1).split(' (')[0]}"
                          for k, p in pairs.items()) or "—",
                (ordering or {}).get("verdict", "no data"))
    dist = lookup(res, claim["path"]) if res else None
    if dist is None and res and claim.get("evaluate"):
        return "not evaluated", "not evaluated"
    cell = dist_cell(dist, digits_of(goal if goal is not None else (dist or {}).get("mean")))
    verdict = "—" if goal is None else goal_verdict(dist, goal, bool(claim.get("at_most")))
    if claim.get("every_seed") is not None and dist:
        verdict = f"mean {verdict}; {seed_verdict(dist, float(claim['every_seed']))}"
    return cell, verdict


def claim_rows(results: Mapping[str, Any], paper: PaperReference) -> list[list[str]]:
    """One row per claim of ``targets.yaml``: claim, paper, paper protocol, recipe, verdict."""
    protocols, rows = results.get("protocols") or {}, []
    for claim in load_targets()["claims"]:
        goal = None if "ordering" in claim else goal_of(paper, claim)
        cells = [_cell(protocols.get(name), claim, goal) for name in LABELS]
        paper_cell = "W+L > W > P" if "ordering" in claim else _paper_cell(paper, claim)
        if goal is not None and claim.get("goal") != "paper":
            paper_cell += f"; goal {'≤' if claim.get('at_most') else '≥'} " \
                          f"{num(goal, 0 if goal >= 5 and float(goal).is_integer() else 2)}"
            if claim.get("every_seed") is not None:
                paper_cell += f" (mean), ≥ {num(float(claim['every_seed']), 0)} (every seed)"
        rows.append([claim["claim"], paper_cell, *(c for c, _ in cells),
                     " · ".join(v for _, v in cells)])
    return rows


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
                rows.append([claim["claim"], label, seeds_cell(dist, digits_of(dist["mean"]))])
    return rows


def _per_protocol(results: Mapping[str, Any]) -> tuple[list[str], list[str]]:
    """The runs of each protocol; the protocols' claims not evaluated and the command."""
    runs, evaluate = [], []
    for name, label in LABELS.items():
        res = (results.get("protocols") or {}).get(name)
        if not res:
            runs.append(f"- {label}: no runs")
            continue
        experiments = dict.fromkeys(g.split("/")[0] for g in res["groups"].values())
        parts = [f"{OBS_LABELS.get(o, o)} `{g.rsplit('-', 1)[-1]}` "
                 f"({(lookup(res, ['training', o, 'success']) or {}).get('n', 0)} seeds)"
                 for o, g in res["groups"].items()]
        runs.append(f"- {label}: `{', '.join(experiments)}` {', '.join(parts)}, "
                    f"{'/'.join(str(e) for e in res.get('episodes') or []) or '?'} episodes")
        claims = [c["claim"] for c in load_targets()["claims"]
                  if c.get("evaluate") and lookup(res, c["path"]) is None]
        if claims:
            commands = " and ".join(f"`{EVALUATE_CONTROLS.format(runs=f'<runs>/{e}')}`"
                                    for e in experiments)
            evaluate.append(f"- {label}: {'; '.join(claims)}: not evaluated; {commands} "
                            "(`<runs>`: the folder the report was made from).")
    return [*runs, ""], [*evaluate, *([""] if evaluate else [])]


def not_evaluated(results: Mapping[str, Any]) -> list[str]:
    """The command that evaluates each protocol's rows marked ``not evaluated``."""
    return _per_protocol(results)[1]


def horizontal_line(results: Mapping[str, Any], evaluated: str = "?") -> list[str]:
    """The horizontal hold under the table: the shipped policy (the paper gives no number;
    ``evaluated``: its evaluation's budget, ``page.budget``) or, when trained, the
    distribution over every seed of the recipe."""
    row: dict[str, Any] = (results.get("success") or {}).get("horizontal") or {}
    seeds = results.get("horizontal_seeds") or {}
    if not row and not seeds:
        return []
    goal = float(load_targets()["horizontal"]["goal"])
    group = (results.get("groups") or {}).get("success", {}).get("horizontal", "?")
    if seeds:  # the claim is the distribution; the shipped policy is one column of it
        dist = (seeds.get("conditions") or {}).get("horizontal")
        return [f"Horizontal hold (the paper shows it, Fig. 7, with no number), over every "
                f"seed of the recipe (`{seeds['group']}`; goal ≥ {num(goal, 0)} %: "
                f"{goal_verdict(dist, goal)}); {link('horizontal')}:", "", *seeds_table(results)]
    return [f"Horizontal hold (the paper shows it, Fig. 7, with no number): the shipped "
            f"horizontal policy (`{group}`, one policy, {evaluated} episodes) holds the standard "
            f"body in {num(row['mean'], 1)} ± {num(row['std'], 2)} % (goal ≥ {num(goal, 0)} %: "
            f"{'met' if row['mean'] >= goal else 'missed'}); {link('horizontal')}.", ""]


def differences(results: Mapping[str, Any], versions: Mapping[str, str]) -> list[str]:
    """How this setup differs from the paper's (the versions and budgets are the runs')."""
    budget = "; ".join(
        f"{LABELS[n]} {'/'.join(map(str, r.get('episodes') or [])) or '?'} episodes per seed, "
        f"{max((lookup(r, ['training', o, 'success']) or {}).get('n', 0) for o in r['groups'])}"
        " seeds" for n, r in (results.get("protocols") or {}).items()) or "no runs"
    return ["**How this setup differs from the paper's**", "",
            prose("summary.differences", mujoco=versions.get("mujoco", "?"), budget=budget,
                  water=link("water", "water page")), ""]


def lines(results: Mapping[str, Any], paper: PaperReference, versions: Mapping[str, str],
          horizontal: str = "?") -> list[str]:
    """The summary: the claims table, the horizontal hold (``horizontal``: the shipped
    policy's evaluation budget), the differences, the links."""
    runs, evaluate = _per_protocol(results)
    return [prose("summary.numbers"), "", *runs,
            *table(["claim", "paper", f"this project, {LABELS['paper']}",
                    f"this project, {LABELS['recipe']}", "verdict (paper protocol · recipe)"],
                   claim_rows(results, paper)), *evaluate, *horizontal_line(results, horizontal),
            *differences(results, versions),
            "Beyond the paper: " + " · ".join(link(name) for name in PAGES) + ".", ""]


def looks_lines(results: Mapping[str, Any]) -> list[str]:
    """Per protocol and obs the open-loop gap on Table II's and the drift conditions."""
    rows = [[LABELS.get(name, name), OBS_LABELS.get(obs, obs),
             *(dist_cell(gap[k], 1) if gap[k] else "not evaluated" for k in ("table2", "drift"))]
            for name, res in (results.get("protocols") or {}).items()
            for obs, gap in (res.get("looks") or {}).items()]
    if not rows:
        return []
    return ["## Does it look? — the open-loop control", "",
            prose("summary.looks", table2=", ".join(TABLE2), drift=", ".join(DRIFT)), "",
            *table(["protocol", "obs", "Table II conditions", "drift conditions"], rows)]


def table2_lines(table2: pd.DataFrame, by: Mapping[str, str]) -> list[str]:
    """Table II as markdown: one policy's batch mean ± s.d. beside the paper's, each row's group."""
    def ref(r: Any) -> str:
        if r.paper_mean != r.paper_mean:
            return "not reported"
        return f"{r.paper_mean:.1f}" + (f" ± {r.paper_std:.2f}" if r.paper_std == r.paper_std
                                        else " (text only)")
    return table(["condition", "one policy (%)", "episodes", "paper (%)", "group"],
                 [[r.condition, f"{r.mean:.1f} ± {r.std:.2f}", r.n_episodes, ref(r),
                   f"`{by.get(r.condition, '?')}`"] for r in table2.itertuples()])


def page(ctx: Context) -> Page:
    """The main page (summary first, then the paper's figures and tables)."""
    res, col = ctx.results, ctx.collection
    shown = res.get("groups") or {}
    versions = next((v for v in col.complete_runs["versions"] if isinstance(v, dict)), {})
    success = col.success
    p = Page("README", TITLE, lines(res, ctx.paper, versions, budget(
        col, success.loc[success["condition"] == "horizontal", "path"], SUCCESS)))
    if ctx.meta.get("evaluations"):  # the budget of Table II, Fig. 8, Fig. 4/7 (wam.report)
        p.lines += [str(ctx.meta["evaluations"]), ""]
    training = groups.names(list((shown.get("training") or {}).values()))
    p.lines += [f"## Fig. 6 — training ({training})", ""]
    if not col.episodes.empty:
        p.figure("fig6a_reward.png", fig6a_reward(col.episodes),
                 f"Reward mean per step of every episode, each run smoothed ({SMOOTH_WINDOW}-point "
                 "centred rolling mean), then averaged over seeds; band ±1 s.d. over seeds.")
    if not col.online_eval.empty:
        p.figure("fig6b_online_eval.png", fig6b_online_eval(col.online_eval, ctx.paper),
                 "Final Γ_U of one deterministic episode per seed every few training episodes, "
                 "mean over seeds (band: 95 % t-interval); dashed: the paper's W+L curve.")
    p.lines += [f"## Fig. 8 — perception noise ({groups.names([shown.get('noise') or ''])})", ""]
    if col.noise.empty:
        p.lines += [f"No noise evaluation: `{RUN_FIRST}`.", ""]
    else:
        p.figure("fig8_noise.png", fig8_noise(col.noise, ctx.paper), prose(
            "summary.fig8", episodes=budget(col, col.noise["path"], ["noise"], "{e}")))
    table2 = success_table(success, ctx.paper)
    table2_md = table2_lines(table2, shown.get("success") or {}) if len(table2) else []
    if table2_md:
        p.files["table_success.csv"] = table2.to_csv(index=False, float_format="%.4f").encode()
        p.files["table_success.md"] = "\n".join(table2_md).encode()
    p.lines += ["## Table II — success rates", "", prose(
        "summary.table2", threshold=SUCCESS_THRESHOLD, batches=budget(
            col, success["path"], SUCCESS, "{b} batch{es} of {e} episodes")), "",
                *(table2_md or [f"No Table II data: evaluate a run first (`{RUN_FIRST}`).", ""]),
                "Every seed's value of the summary's numbers:", "",
                *table(["claim", "protocol", "per seed"], seed_rows(res)), *looks_lines(res)]
    eval_dir = primary_eval_dir(col)
    matrices = load_matrices(eval_dir) if eval_dir else None
    holds = load_holds(eval_dir) if eval_dir else None
    where = eval_dir.parent.relative_to(col.root) if eval_dir else None
    p.lines += [f"## Fig. 4 and Fig. 7 — {'examples' if holds and holds['rule'] else 'one episode'}"
                f" (`{where}`)", ""]
    if matrices is not None:
        g0, g1 = (matrices.get(f"linking_{k}") for k in ("first", "final"))
        which = ((holds or {}).get("matrices") or {})
        p.figure("fig4_heatmaps.png", fig4_heatmaps(matrices),
                 "W_U and L_U at the first and final step of " + (
                     f"the pictures protocol's {which['condition']} episode ({which['why']}; "
                     "the rates are Table II's)" if which else
                     "the pictures protocol's episode (the person at the square's centre, not a "
                     "random draw: the rates are Table II's)")
                 + f"; Γ_U rises from {num(None if g0 is None else float(g0))} to "
                 f"{num(None if g1 is None else float(g1))}.")
    if holds and eval_dir is not None:
        p.figure("fig7_holds.png", fig7_holds(holds, eval_dir),
                 holds_caption(holds, "Final holds") + " The paper's examples are qualitative.")
    if matrices is None and not holds:
        p.lines += [f"No pictures: `{RUN_FIRST}`.", ""]
    add_videos(p, ctx, horizontal=False)
    found = findings_lines(res, set(report_groups(res)) - {(shown.get("success") or {}).get(
        "horizontal")})
    if found:
        p.lines += ["## Findings", "", *found]
    p.lines += [f"Runs, commands, missing runs and stale texts: {link('provenance')}.", ""]
    return p
