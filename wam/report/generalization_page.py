"""The generalisation page: the grid table with its controls, the ordering of the
representations, the `wide` policies' Table II and noise and their targets (the numbers are
``results.json["generalization"]``, computed by ``generalization.results``)."""

from __future__ import annotations

from typing import Any

import pandas as pd

from .generalization import TABLE2_DOMAINS, figure_png
from .page import Context, Page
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
