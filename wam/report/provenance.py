"""The cost and provenance page: the report's own provenance, missing or failed runs, stale
findings, the scene calibration, the chain's wall time, the recorded compute, the evaluation
commands and every run folder against the pinned versions."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from wam.calibrate import POLICIES
from wam.provenance import off_pins, pinned_versions

from . import cost, fmt
from .collect import Collection, failed_runs
from .page import Context, Page, table
from .paper_page import _groups
from .tables import SUCCESS_THRESHOLD
from .targets import stale_lines


def _missing(ctx: Context) -> list[str]:
    shown = set(_groups(ctx.results))
    not_shown = [g for g in (ctx.results.get("groups") or {}).get("not_shown") or []
                 if g not in shown]
    problems = [*ctx.results["runs"]["missing"],
                *(f"{g}: not shown (another config of a shown condition; report it with "
                  "`--runs` on its folder)" for g in not_shown),
                *failed_runs(ctx.collection), *(f"warning: {w}" for w in ctx.collection.warnings)]
    return [f"- {p}" for p in dict.fromkeys(problems)] or ["None."]


def _calibration(calibration: Mapping[str, Any] | None) -> list[str]:
    if not calibration:
        return []
    lines = ["## Calibration of the scene (before any learning)", "",
             "Final total linking of the scripted reference holds at the centre of the "
             "placement square (`python -m wam.calibrate`; still: 1 episode, waves: 8 phases; "
             "mean [min, max]). Upright: must reach Γ_U ≥ 2.0 on still bodies; horizontal: "
             f"the scripted cradle must reach Γ_H > {SUCCESS_THRESHOLD:g} on still bodies.", ""]
    for title, res in (("Upright, Γ_U", calibration.get("results")),
                       ("Horizontal, Γ_H", calibration.get("horizontal"))):
        if res:
            rows = [[key, *(f"{fmt.num(res[f'{key}/{p}']['linking_mean'])} "
                            f"[{fmt.num(res[f'{key}/{p}']['linking_min'])}, "
                            f"{fmt.num(res[f'{key}/{p}']['linking_max'])}]" for p in POLICIES)]
                    for key in sorted({k.rsplit("/", 1)[0] for k in res})]
            lines += [f"{title}:", "", *table(["body / motion", *POLICIES], rows)]
    return [*lines, "![calibration](calibration_holds.png)", "",
            f"Calibration commit {calibration.get('git_commit', 'n/a')}.", ""]


def _reproduction(reproduction: Mapping[str, Any] | None, compute: Mapping[str, Any]) -> list[str]:
    lines = ["## Cost", ""]
    if reproduction:
        lines += [f"Measured, the chain at its commit: {reproduction.get('note', '')}", "",
                  *table(["stage", "wall time (s)"],
                         [[k, fmt.num(v, 1)] for k, v in reproduction["stages"].items()])]
        if "wall_s" in reproduction:
            wall = reproduction["wall_s"] / 60
            lines += [f"Chain wall time {fmt.num(wall, 1)} min with {reproduction.get('jobs', 1)} "
                      f"processes at a time: {'within' if wall <= cost.TARGET_MIN else 'over'} "
                      f"the {fmt.num(cost.TARGET_MIN, 0)}-minute target.", ""]
    return [*lines, *cost.markdown_lines(dict(compute))]


def _versions(collection: Collection, pinned: dict[str, str]) -> list[str]:
    runs = [v for v in collection.complete_runs["versions"] if isinstance(v, dict)]
    if not pinned or not runs:
        return []
    offs = [off_pins(v, pinned) for v in runs]
    counts: dict[str, int] = {}
    for off in offs:
        for name, (version, _) in off.items():
            counts[f"{name} {version}"] = counts.get(f"{name} {version}", 0) + 1
    others = "; others: " + ", ".join(f"{k} ({n} runs)" for k, n in sorted(counts.items())) \
        if counts else ""
    return [f"Versions: {sum(not o for o in offs)} of {len(runs)} complete runs were made with "
            f"the versions pinned in `constraints.txt`{others}.", ""]


def _cell(recorded: Any, pinned: dict[str, str]) -> str:
    if not isinstance(recorded, dict) or not pinned:
        return "n/a"
    off = off_pins(recorded, pinned)
    return ", ".join(f"{k} {v}" for k, (v, _) in off.items()) if off else "pinned"


def page(ctx: Context) -> Page:
    """The cost and provenance page."""
    meta, col = ctx.meta, ctx.everything
    wall = col.complete_runs["wall_time_s"].dropna()
    lines = [f"- Report command: `{meta.get('command', 'n/a')}`",
             f"- Report commit: {meta.get('git_commit', 'n/a')}; generated "
             f"{meta.get('generated_at', 'n/a')} in {fmt.num(meta.get('wall_time_s'), 1)} s",
             f"- Training wall time over complete runs: {fmt.num(float(wall.sum()), 1)} s",
             f"- Training commits: {fmt.unique(col.complete_runs['git_commit'])}", "",
             "## Missing or failed runs", "", *_missing(ctx), ""]
    stale = stale_lines(ctx.results, set(_groups(ctx.results)))
    lines += ["## Stale findings", "",
              "Hand-written texts (`wam/report/findings/`) whose group is not in this report "
              "or whose numbers no longer match it; not shown elsewhere.", "",
              *(stale or ["None."]), ""]
    lines += _calibration(meta.get("calibration"))
    lines += _reproduction(meta.get("reproduction"), ctx.results.get("compute") or {})
    pinned = pinned_versions()
    calls = []
    for r in col.runs[col.runs["eval_command"].notna()].itertuples():
        done = r.eval_calls if isinstance(r.eval_calls, list) and r.eval_calls else [
            {"command": r.eval_command, "git_commit": r.eval_git_commit}]
        calls.append(f"- `{r.path}`: " + "; ".join(
            f"`{c.get('command')}` ({fmt.text(c.get('git_commit'))})" for c in done))
    lines += ["## Runs", "", *(["Evaluation commands:", "", *calls, ""] if calls else []),
              *_versions(col, pinned),
              *table(["run", "status", "commit", "train (s)", "eval (s)", "versions"],
                     [[f"`{r.path}`", r.status + (f", resumed at {r.resumed_at}"
                                                  if isinstance(r.resumed_at, list)
                                                  and r.resumed_at else ""),
                       fmt.text(r.git_commit), fmt.num(r.wall_time_s, 1),
                       fmt.num(r.eval_wall_time_s, 1), _cell(r.versions, pinned)]
                      for r in col.runs.itertuples()])]
    return Page("provenance", "Cost and provenance", lines)
