"""The generalisation page: the grid table with its controls, the ordering of the
representations, the `wide` policies' Table II and noise and their targets (the numbers are
``results.json["generalization"]``, computed by ``generalization.results``)."""

from __future__ import annotations

from typing import Any

import pandas as pd

from .generalization import TABLE2_DOMAINS, figure_png
from .page import Context, Page
from .summary import PAIR_LABELS, dist_cell
from .tables import OBS_LABELS, SUCCESS_THRESHOLD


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



def _pm(mean: Any, sd: Any) -> str:
    """``mean ± sd`` in whole points; the mean alone for a single seed."""
    if mean is None:
        return "–"
    return f"{mean:.0f} ± {sd:.0f}" if sd is not None else f"{mean:.0f}"


def _points(x: float) -> str:
    """A gap in whole points, without a sign on zero (``-0.3`` is ``0``)."""
    return f"{round(float(x)) + 0:d}"


def findings(grid: list[dict[str, Any]]) -> list[str]:
    """One generated sentence per training × representation: the mean closed-loop success on
    the reachable extrapolation conditions and how much of it the controls take away (open
    loop: blind to the episode; shuffled: blind to this person)."""
    frame = pd.DataFrame(grid)
    frame = frame.assign(trained=frame.get("trained", frame["domain"]))
    lines = []
    frame = frame.assign(label=frame.get("label", frame["obs"].map(lambda o: OBS_LABELS.get(o, o))))
    for (trained, obs), g in frame.groupby(["trained", "label"], sort=False):
        ext = g[(g["kind"] == "extrapolation") & (g.get("reach") != "out of reach")]
        if ext.empty:
            continue
        text = (f"- {obs} trained by `{trained}`: "
                f"{ext['closed_mean'].mean():.0f} % on the reachable extrapolation conditions "
                f"(worst {ext.loc[ext['closed_mean'].idxmin(), 'condition']}: "
                f"{ext['closed_mean'].min():.0f} %)")
        if "gap_open_mean" in g and g["gap_open_mean"].notna().any():
            text += f"; the open-loop control costs it {_points(g['gap_open_mean'].mean())} points"
            if "gap_shuffled_mean" in g and g["gap_shuffled_mean"].notna().any():
                text += f", the shuffled one {_points(g['gap_shuffled_mean'].mean())}"
            text += " (mean over the grid, same episodes)"
        lines.append(text + ".")
    return lines


def _reach_cell(r: dict[str, Any]) -> str:
    search = r.get("searched_linking")
    text = "–" if search is None else f"{search:.2f}"
    return f"{text} (out of reach)" if r.get("reach") == "out of reach" else text


def means_lines(res: dict[str, Any]) -> list[str]:
    """The interpolation, extrapolation and whole-grid means over seeds per training and
    representation, and which conditions they leave out."""
    rows: dict[tuple[str, str], dict[str, str]] = {}
    for m in res.get("means") or []:
        cell = dist_cell(m, 1) + f", {m['conditions']} conditions"
        rows.setdefault((m["trained"], m["label"]), {})[m["kind"]] = cell
    gone = res.get("out_of_reach") or []
    best = {r["condition"]: r.get("searched_linking") for r in res["grid"]}
    note = ("Out of reach: " + ", ".join(f"{c} (best searched hold Γ {best[c]:.2f} ≤ "
                                         f"{SUCCESS_THRESHOLD:g})" for c in gone)
            + ": no searched hold passes there, so the scene puts a full hold out of Baxter's "
            "reach (as far as the search finds). It stays in the grid table, marked, and is "
            "left out of every mean below, which are over the reachable conditions."
            ) if gone else "Every condition is reachable (or not searched): the means are " \
        "over all of them."
    header = ["trained by", "obs", "interpolation", "extrapolation", "whole grid"]
    return ["", "Closed-loop success (%) over the grid's conditions, per seed, then mean [95 % "
            "bootstrap interval], IQM over seeds:", "", note, "",
            "| " + " | ".join(header) + " |", "|" + "---|" * len(header),
            *(f"| `{t}` | {o} | " + " | ".join(
                v.get(k, "—") for k in ("interpolation", "extrapolation", "grid")) + " |"
              for (t, o), v in rows.items())]


def _sd(sd: float | None) -> str:
    return "–" if sd is None else f"{sd:.1f}"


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
        scripted = r.get("scripted_linking")
        lines.append(
            f"| {r['condition']} | {r['kind']} | {r.get('trained', r['domain'])} | "
            f"{r.get('label', OBS_LABELS.get(r['obs'], r['obs']))} | {r['n']} | "
            f"{_pm(r.get('closed_mean'), r.get('closed_sd'))} | "
            f"{_pm(r.get('open_mean'), r.get('open_sd'))} | "
            f"{_pm(r.get('shuffled_mean'), r.get('shuffled_sd'))} | "
            f"{_pm(r.get('gap_open_mean'), r.get('gap_open_sd'))} | "
            f"{'–' if scripted is None else f'{scripted:.2f}'} | {_reach_cell(r)} |")
    lines += [*means_lines(res), "", *findings(res["grid"])]
    lines += ["", "Ordering of the representations (closed-loop success, mean over the reachable "
              "conditions, paired difference seed by seed, 95 % bootstrap interval; reproduced "
              "only when every interval lies above zero):", ""]
    for o in res["ordering"].values():
        pairs = "; ".join(f"{PAIR_LABELS.get(a, a)} {dist_cell(p, 1)}"
                          for a, p in o["pairs"].items() if p)
        lines.append(f"- `{o['trained']}`, {o['kind']}: {pairs or 'no pair'}: {o['verdict']}")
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
        lines += reach_sentences(res)
        lines += ["", "- Where a condition's episodes fail, by the person's placement after the "
                  "drift: `python tools/placement_edges.py reports/runs/wide`."]
    return [*lines, ""]


def reach_sentences(res: dict[str, Any]) -> list[str]:
    """What the targets leave out: the conditions where no searched hold passes (the targets'
    extrapolation mean and minimum are over the others); no lines when there is none."""
    gone = res.get("out_of_reach") or []
    if not gone:
        return []
    return ["", f"- The extrapolation targets are over the reachable conditions: "
            f"{', '.join(gone)} (out of reach, see above) is left out of them."]
