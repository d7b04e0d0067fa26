"""README.md of the report: the template ``readme.md.tmpl`` filled in by one function per section.

The template (beside this module) holds the skeleton: title, headings and the order of the
sections. A placeholder ``${name}`` alone on a line stands for the lines of the section
function registered as ``name`` (none, if it returns none); inside a line it stands for those
lines joined. A section that may be absent as a whole (calibration, reproduction) writes its own
heading. To add a section: write one function here decorated with ``@section("name")`` that
takes the ``Context`` and returns markdown lines (ending with an empty line), and put
``${name}`` (under its heading) where it belongs in the template.
"""

from __future__ import annotations

import re
import string
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from wam.provenance import pinned_versions

from . import cost, fmt, generalization, groups, markdown, sentences, targets, videos, water
from .collect import Collection, failed_runs
from .paper import PaperReference
from .tables import CONDITIONS, SMOOTH_WINDOW, SUCCESS_THRESHOLD, success_table
from .transport_stats import transport_table

TEMPLATE = Path(__file__).resolve().parent / "readme.md.tmpl"
TRANSPORT_COMMAND = "python -m wam.transport run_dir=... task=drag"
LIFT_COMMANDS = "`task=lift` and `task=lift lift_self_support=0`"
_BLOCK = re.compile(r"\$\{(\w+)\}|\$(\w+)")


@dataclass(frozen=True)
class Context:
    """Everything a section may show.

    Attributes:
        collection: the collected runs.
        results: ``results.json``'s content.
        paper: the paper's reference numbers.
        files: names of the report files written beside README.md (figures, tables).
        meta: provenance of the report (command, commit, machine, times, stage outputs).
        eval_dir: the evaluation folder the pictures come from (None without one).
        matrices: its ``matrices.npz`` arrays (None without).
        holds: its ``holds.json`` (None without).
        frames: transport frames per task (``evalfiles.transport_frames``).
        videos: episode GIFs to embed, name → link relative to the report.
    """

    collection: Collection
    results: Mapping[str, Any]
    paper: PaperReference
    files: Sequence[str]
    meta: Mapping[str, Any]
    eval_dir: Path | None = None
    matrices: Mapping | None = None
    holds: Mapping | None = None
    frames: Mapping[str, Path] = field(default_factory=dict)
    videos: Mapping[str, str] = field(default_factory=dict)


Section = Callable[[Context], list[str]]
SECTIONS: dict[str, Section] = {}
"""The section functions by placeholder name, in definition order."""


def section(name: str) -> Callable[[Section], Section]:
    """Register a section function under the placeholder ``name`` of the template."""

    def register(fn: Section) -> Section:
        if name in SECTIONS:
            raise ValueError(f"section {name!r} is defined twice")
        SECTIONS[name] = fn
        return fn

    return register


def render(template: str, ctx: Context, sections_: Mapping[str, Section] = SECTIONS) -> str:
    """Fill in a template with the sections' lines.

    Args:
        template: the template text (``string.Template`` placeholders).
        ctx: what the sections show.
        sections_: the section functions by name.

    Returns:
        The text: the lines of the filled-in template joined by newlines.

    Raises:
        KeyError: a placeholder has no section function.
    """
    out: list[str] = []
    for line in template.splitlines():
        block = _BLOCK.fullmatch(line)
        if block:
            out += sections_[block[1] or block[2]](ctx)
            continue
        names = string.Template(line).get_identifiers()
        out.append(string.Template(line).substitute(
            {name: "\n".join(sections_[name](ctx)) for name in names}))
    return "\n".join(out)


def build_readme(ctx: Context, template: Path = TEMPLATE) -> str:
    """README.md text: every figure/table with generated comparison sentences and provenance.

    Args:
        ctx: what the report shows.
        template: the skeleton (default: ``readme.md.tmpl``).

    Returns:
        The README's text.
    """
    return render(template.read_text(encoding="utf-8"), ctx)


@section("paper_source")
def _paper_source(ctx: Context) -> list[str]:
    return [str(ctx.paper.get("source"))]


@section("condition")
def _condition(ctx: Context) -> list[str]:
    cond, runs = ctx.results["condition"], ctx.results["runs"]
    return [f"Training condition compared: scenario `{cond['scenario']}`, body `{cond['body']}`, "
            f"training noise σ = {cond['sigma']}. Runs: {runs['found']} of {runs['expected']} "
            f"expected runs complete ({runs['complete_total']} complete run directories in "
            "total)."]


def _shown(ctx: Context, key: str) -> Any:
    return (ctx.results.get("groups") or {}).get(key)


@section("groups_training")
def _groups_training(ctx: Context) -> list[str]:
    return [groups.names(list((_shown(ctx, "training") or {}).values()))]


@section("groups_noise")
def _groups_noise(ctx: Context) -> list[str]:
    return [groups.names([_shown(ctx, "noise") or ""])]


@section("groups_success")
def _groups_success(ctx: Context) -> list[str]:
    by_condition = _shown(ctx, "success") or {}
    shared = set(by_condition.values())
    if len(shared) <= 1:
        return [groups.names(list(shared))]
    conditions: dict[str, list[str]] = {}
    for condition, group in by_condition.items():
        conditions.setdefault(group, []).append(condition)
    return ["; ".join(f"{', '.join(c)}: {g}" for g, c in conditions.items())]


@section("groups_transport")
def _groups_transport(ctx: Context) -> list[str]:
    return [groups.names(list((_shown(ctx, "transport") or {}).values()))]


@section("groups_pictures")
def _groups_pictures(ctx: Context) -> list[str]:
    runs = [ctx.eval_dir.parent] if ctx.eval_dir else []
    return [groups.names(groups.of_runs(ctx.collection, runs))]


@section("groups_videos")
def _groups_videos(ctx: Context) -> list[str]:
    gifs = videos.episode_videos(ctx.collection).values()
    return [groups.names(groups.of_runs(ctx.collection, [g.parent.parent.parent for g in gifs]))]


@section("groups_generalization")
def _groups_generalization(ctx: Context) -> list[str]:
    grid = (ctx.results.get("generalization") or {}).get("grid", [])
    return [groups.names([r["group"] for r in grid])]


def _figure(ctx: Context, name: str, caption: str) -> list[str]:
    """A figure of the report with its caption, when the figure was drawn (no lines else)."""
    if name not in ctx.files:
        return []
    number = name.split("_", 1)[0].removeprefix("fig")
    alt = f"Fig. {number}" if number else Path(name).stem.replace("_", " ")
    return [f"![{alt}]({name})", "", caption, ""]


@section("fig6a")
def _fig6a(ctx: Context) -> list[str]:
    caption = ("Reward mean per step of every episode, each run smoothed with a "
               f"{SMOOTH_WINDOW}-point centred rolling mean, then averaged over seeds; "
               "band = ±1 sample s.d. over seeds.")
    return [*_figure(ctx, "fig6a_reward.png", caption),
            *sentences.reward_sentences(ctx.results), ""]


@section("fig6b")
def _fig6b(ctx: Context) -> list[str]:
    caption = ("Mean final Γ_U of the deterministic policy vs training episode (log x); band = "
               "95 % Student-t confidence interval of the mean over seeds. Dashed: paper W+L "
               "with its 95 % CI band.")
    return [*_figure(ctx, "fig6b_online_eval.png", caption),
            *sentences.online_sentences(ctx.results, ctx.paper), ""]


@section("fig8")
def _fig8(ctx: Context) -> list[str]:
    caption = ("Γ_U after each step for each perception-noise σ (m); band = 95 % Student-t CI "
               "of the mean over episodes. Right panel: the paper's curves and bands. Note "
               "that the paper's bands (half-width ≈ 0.57 at step 10, 100 episodes) are "
               "symmetric about the mean and far wider than a CI of the mean over 100 "
               "episodes; they look like ±1.96 s.d. of single episodes, so band widths are "
               "not directly comparable.")
    return [*_figure(ctx, "fig8_noise.png", caption),
            *sentences.noise_sentences(ctx.results, ctx.paper), ""]


@section("fig4")
def _fig4(ctx: Context) -> list[str]:
    if "fig4_heatmaps.png" not in ctx.files or ctx.matrices is None:
        return ["- No eval/matrices.npz found.", ""]
    g0, g1 = ctx.matrices.get("linking_first"), ctx.matrices.get("linking_final")
    return _figure(ctx, "fig4_heatmaps.png",
                   f"W_U (20×14) and L_U (38×3) at the first and final step of one episode of "
                   f"`{ctx.eval_dir}`; colour scales shared per row. Γ_U rises from "
                   f"{fmt.num(None if g0 is None else float(g0))} to "
                   f"{fmt.num(None if g1 is None else float(g1))} "
                   "(paper Fig. 4 shows the same qualitative increase; it gives no numbers).")


@section("fig7")
def _fig7(ctx: Context) -> list[str]:
    if "fig7_holds.png" not in ctx.files or not ctx.holds:
        return ["- No eval/holds.json found.", ""]
    lines = _figure(ctx, "fig7_holds.png", f"Rendered final holds from `{ctx.eval_dir}`.")
    examples = ctx.paper.get("holds_examples", {})
    for c, h in ctx.holds.items():
        ref = examples.get(c)
        ref_txt = (f"paper examples Γ_U = {', '.join(f'{v:.1f}' for v in ref)}" if ref
                   else "paper: qualitative only")
        lines.append(f"- {c}: Γ_U = {fmt.num(h.get('linking'))} ({ref_txt}).")
    return [*lines, ""]


@section("table2")
def _table2(ctx: Context) -> list[str]:
    lines = [f"Success = final Γ_U > {SUCCESS_THRESHOLD:g} after 10 steps. Per condition: mean ± "
             "population s.d. (ddof = 0, the estimator that reproduces the paper's values) of "
             "the per-batch success rate. Files: `table_success.md`, `table_success.csv`.", ""]
    if "table_success.md" in ctx.files:
        lines += [markdown.success_markdown(success_table(ctx.collection.success, ctx.paper)), ""]
    lines += [*sentences.success_sentences(ctx.results, ctx.paper), ""]
    nulls = [c for c in CONDITIONS if ctx.results["success"].get(c) is None]
    if nulls:
        lines += [f"Null in results.json (no data): {', '.join(nulls)}.", ""]
    return lines


@section("transport")
def _transport(ctx: Context) -> list[str]:
    collection, results = ctx.collection, ctx.results
    if not results["transport"]:
        return ["No transport data (no eval/transport.csv in any complete run); run "
                f"`{TRANSPORT_COMMAND}` (and {LIFT_COMMANDS}) first.", ""]
    paths = sorted(set(collection.transport["path"]))
    table = transport_table(collection.transport)
    loads = ", ".join(dict.fromkeys(
        label.removeprefix("lift (").removesuffix(")")
        for label in table.loc[table["task"] == "lift", "label"]))
    lines = [
        "The paper shows transport only qualitatively (rendered frames, no numbers) and asked "
        "for a better way to show the hold. Here every deterministic hold of the trained policy "
        "(`python -m wam.transport`) is followed by a transport of the released person and "
        f"scored twice: Γ-success = final Γ_U > {SUCCESS_THRESHOLD:g} after the holding steps; "
        "physical hold = drag: the torso followed ≥ 80 % of the robot's 1 m retreat and stayed "
        "between the arms; lift: the torso rose ≥ 10 cm, lost seat contact and stayed between "
        "the arms. The lift is scored per load, the share of their weight the person carries "
        "on their own legs while being helped up (`lift_self_support`; Baxter's arms carry the "
        "rest): at the default self-support and at full weight (`lift_self_support=0`, all of "
        "it on the arms)"
        + (f"; lifts here: {loads}" if loads else "")
        + ". Rates are over all episodes; 'held given Γ-success' is the share of the "
        "Γ-successful holds that also held physically; corr = Pearson (point-biserial) "
        "correlation of final Γ_U with holding (n/a when either is constant). Files: "
        "`table_transport.md`, `table_transport.csv`. Runs: "
        + ", ".join(f"`{p}`" for p in paths) + ".",
        "",
    ]
    if "table_transport.md" in ctx.files:
        lines += [markdown.transport_markdown(table), ""]
    lines += [*sentences.transport_sentences(results), ""]
    for task, png in ctx.frames.items():
        name = f"transport_{task}_frames.png"
        if name in ctx.files:
            src = png.parent
            if src.is_relative_to(collection.root):
                src = src.relative_to(collection.root)
            load = " at the default self-support" if task == "lift" else ""
            lines += [f"![transport {task}]({name})", "",
                      f"Rendered frames of the first {task} episode (first body){load}, from "
                      f"`{src}`.", ""]
    return lines


@section("videos")
def _videos(ctx: Context) -> list[str]:
    return videos.markdown_lines(dict(ctx.videos))


@section("generalization")
def _generalization(ctx: Context) -> list[str]:
    lines = generalization.markdown_lines(ctx.results.get("generalization") or {})
    return lines + _figure(ctx, "fig_generalization.png",
                           "Closed-loop success per grid condition (bars, ± s.d. over seeds) and "
                           "the open-loop control (o), per representation and training domain.")


@section("water")
def _water(ctx: Context) -> list[str]:
    return water.markdown_lines(ctx.results.get("water") or {}, ctx.files)


@section("targets")
def _targets(ctx: Context) -> list[str]:
    return targets.section(ctx.results)


@section("missing")
def _missing(ctx: Context) -> list[str]:
    not_shown = _shown(ctx, "not_shown") or []
    missing = list(ctx.results["runs"]["missing"])
    missing += [f"{g}: not shown (another config of a shown condition; report it with "
                "`--runs` on its folder)" for g in not_shown]
    problems = missing + [f for f in failed_runs(ctx.collection)
                          if not any(f in m for m in missing)]
    problems += [f"warning: {w}" for w in ctx.collection.warnings]
    return [*([f"- {p}" for p in problems] if problems else ["None."]), ""]


@section("provenance")
def _provenance(ctx: Context) -> list[str]:
    meta, complete = ctx.meta, ctx.collection.complete_runs
    train_wall = complete["wall_time_s"].dropna()
    mean_wall = float(train_wall.mean()) if len(train_wall) else None
    return [
        f"- Report command: `{meta.get('command', 'n/a')}`",
        f"- Report git commit: {meta.get('git_commit', 'n/a')}",
        f"- Report machine: {meta.get('machine', 'n/a')}",
        f"- Report generated: {meta.get('generated_at', 'n/a')}; report wall time "
        f"(collect + render): {fmt.num(meta.get('wall_time_s'), 1)} s",
        f"- Training wall time over complete runs: total {fmt.num(float(train_wall.sum()), 1)} "
        f"s, mean {fmt.num(mean_wall, 1)} s per run",
        f"- Training commits: {fmt.unique(complete['git_commit'])}",
        f"- Training machines: {fmt.unique(complete['machine'])}",
        "",
    ]


@section("calibration")
def _calibration(ctx: Context) -> list[str]:
    """Calibration of the scene (``wam.calibrate``), when the output folder holds its
    ``calibration.json`` (``meta["calibration"]``); no lines otherwise."""
    calibration = ctx.meta.get("calibration")
    if not calibration:
        return []
    lines = ["## Calibration of the scene (before any learning)", "",
             "Final total linking at the centre of the placement square "
             "(`python -m wam.calibrate`; still: 1 episode, waves: 8 phases; mean [min, "
             "max]). Upright: the scripted reference hold must reach Γ_U ≥ 2.0 on still "
             "bodies with both arms below the shoulders. Horizontal: the scripted cradle "
             f"(arms under the shoulders and the hips) must reach Γ_H > {SUCCESS_THRESHOLD:g} "
             "on still bodies.", ""]
    for title, res in (("Upright, Γ_U", calibration.get("results")),
                       ("Horizontal, Γ_H", calibration.get("horizontal"))):
        if res:
            lines += [f"{title}:", "", *markdown.calibration_table(res), ""]
    return [*lines, "![calibration](calibration_holds.png)", "",
            f"Calibration commit {calibration.get('git_commit', 'n/a')}, machine "
            f"{calibration.get('machine', 'n/a')}.", ""]


@section("reproduction")
def _reproduction(ctx: Context) -> list[str]:
    reproduction = ctx.meta.get("reproduction")
    compute = cost.markdown_lines(ctx.results.get("compute") or {})
    if not reproduction and not compute:
        return []
    lines = ["## Reproduction wall time", ""]
    if reproduction:
        lines += ["Measured, the chain as it was at its commit: "
                  f"{reproduction.get('note', '')}", "",
                  "| stage | wall time (s) |", "|---|---|",
                  *[f"| {k} | {fmt.num(v, 1)} |" for k, v in reproduction["stages"].items()],
                  ""]
        if "wall_s" in reproduction:
            wall_min = reproduction["wall_s"] / 60
            verdict = "within" if wall_min <= cost.TARGET_MIN else "over"
            lines += [f"Chain wall time {fmt.num(wall_min, 1)} min with "
                      f"{reproduction.get('jobs', 1)} processes at a time (a stage's time above "
                      "is summed over its processes; the report stage and the install are not "
                      f"in it): {verdict} the {fmt.num(cost.TARGET_MIN, 0)}-minute target.", ""]
    return [*lines, *compute]


@section("runs")
def _runs(ctx: Context) -> list[str]:
    cmds = markdown.eval_commands(ctx.collection)
    lines = ["Evaluation commands:", "", *cmds, ""] if cmds else []
    pinned = pinned_versions()
    return [*lines, *markdown.versions_sentence(ctx.collection, pinned), "Runs:", "",
            *markdown.runs_table(ctx.collection, pinned), ""]
