"""The only module of wam.report that writes files: figures, tables, results.json, README.md.

Every output is rendered in memory first and then written with ``wam.files.atomic_write_bytes``,
so a reader never sees a half-written report file.
"""

from __future__ import annotations

import io
import json
import math
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import pandas as pd
from matplotlib.figure import Figure

from wam.files import atomic_write_bytes

from .collect import (
    Collection,
    failed_runs,
    load_holds,
    load_matrices,
    primary_eval_dir,
    transport_frames,
)
from .figures import fig4_heatmaps, fig6a_reward, fig6b_online_eval, fig7_holds, fig8_noise
from .paper import PaperReference, load_paper_reference
from .tables import (
    CONDITIONS,
    OBS_LABELS,
    OBS_ORDER,
    SMOOTH_WINDOW,
    results_dict,
    select_runs,
    success_table,
    transport_table,
)

DPI = 200
FIGURE_FILES = (
    "fig6a_reward.png",
    "fig6b_online_eval.png",
    "fig8_noise.png",
    "fig4_heatmaps.png",
    "fig7_holds.png",
)
TABLE_FILES = (
    "table_success.md",
    "table_success.csv",
    "table_transport.md",
    "table_transport.csv",
)
TRANSPORT_COMMAND = "python -m wam.transport run_dir=... task=drag"
LIFT_COMMANDS = "`task=lift` and `task=lift lift_self_support=0`"


def _png(fig: Figure) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI)
    return buf.getvalue()


def _f(x: Any, digits: int = 2) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "n/a"
    return f"{x:.{digits}f}"


def _ci(lo: Any, hi: Any) -> str:
    if lo is None or hi is None or not (math.isfinite(lo) and math.isfinite(hi)):
        return "no CI (single sample)"
    return f"95 % CI {lo:.2f} to {hi:.2f}"


def _s(x: Any) -> str:
    """Text cell; missing values (None/NaN) become a dash."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "–"
    return str(x)


def success_markdown(table: pd.DataFrame) -> str:
    """Markdown version of the success table (mean ± s.d. in %)."""
    lines = [
        "| Condition | This reproduction (%) | Batches | Episodes | Paper (%) |",
        "|---|---|---|---|---|",
    ]
    for r in table.itertuples():
        if math.isfinite(r.paper_mean):
            paper = f"{r.paper_mean:.1f}" + (
                f" ± {r.paper_std:.2f}" if math.isfinite(r.paper_std) else " (text only)"
            )
        else:
            paper = "not reported"
        lines.append(
            f"| {r.condition} | {r.mean:.1f} ± {r.std:.2f} | {r.n_batches} | {r.n_episodes} "
            f"| {paper} |"
        )
    return "\n".join(lines) + "\n"


def _pct(x: Any) -> str:
    return "n/a" if x is None or not math.isfinite(x) else f"{x:.1f}"


def _corr_txt(x: Any) -> str:
    return "n/a" if x is None or not math.isfinite(x) else f"{x:+.2f}"


def transport_markdown(table: pd.DataFrame) -> str:
    """Markdown version of the transport table (rates in %); the Task column is the label, so
    a lift names its self-support."""
    lines = [
        "| Task | Body | Episodes | Γ-success (%) | Physical hold (%) "
        "| Held given Γ-success (%) | corr(Γ_U, held) |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in table.itertuples():
        lines.append(
            f"| {r.label} | {r.body} | {r.n} | {_pct(r.gamma_success_pct)} | {_pct(r.held_pct)} "
            f"| {_pct(r.held_given_gamma_pct)} | {_corr_txt(r.corr_linking_held)} |"
        )
    return "\n".join(lines) + "\n"


def _load_clause(label: str, self_support_pct: float | None) -> str:
    """Who carries the person's weight in a lift ('' for other tasks)."""
    if not label.startswith("lift"):
        return ""
    if self_support_pct is None:
        return "the load was not recorded (a transport.csv from before the self_support column); "
    if self_support_pct == 0:
        return "the person carries none of their weight, Baxter's arms carry all of it; "
    return f"the person carries {self_support_pct:g} % of their weight on their own legs; "


def _transport_sentences(results: Mapping) -> list[str]:
    """One sentence per task (a lift per self-support): its load, and the share of
    Γ-successful holds that held physically, per body."""
    out = []
    for label, bodies in results["transport"].items():
        load = _load_clause(label, next(iter(bodies.values()))["self_support_pct"])
        parts = []
        for i, (body, r) in enumerate(bodies.items()):
            given = r["held_given_gamma_pct"]
            if given is None:
                head = "no hold was Γ-successful"
            elif i == 0:
                head = f"{given:.0f} % of the Γ-successful holds also held physically"
            else:
                head = f"{given:.0f} %"
            parts.append(
                f"{head} ({body}; Γ-success {r['gamma_success_pct']:.0f} % vs physical hold "
                f"{r['held_pct']:.0f} % of {r['n']} episodes, corr(Γ_U, held) = "
                f"{_corr_txt(r['corr_linking_held'])})"
            )
        out.append(f"- {label}: {load}{', '.join(parts)}.")
    return out


def _transport_section(
    collection: Collection,
    results: Mapping,
    figures: Sequence[str],
    frames: Mapping[str, Path],
) -> list[str]:
    lines = ["## Transport after holding (beyond the paper)", ""]
    if not results["transport"]:
        return [
            *lines,
            "No transport data (no eval/transport.csv in any complete run); run "
            f"`{TRANSPORT_COMMAND}` (and {LIFT_COMMANDS}) first.",
            "",
        ]
    paths = sorted(set(collection.transport["path"]))
    table = transport_table(collection.transport)
    loads = ", ".join(
        dict.fromkeys(
            label.removeprefix("lift (").removesuffix(")")
            for label in table.loc[table["task"] == "lift", "label"]
        )
    )
    lines += [
        "The paper shows transport only qualitatively (rendered frames, no numbers) and asked "
        "for a better way to show the hold. Here every deterministic hold of the trained policy "
        "(`python -m wam.transport`) is followed by a transport of the released person and "
        "scored twice: Γ-success = final Γ_U > 1.5 after the holding steps; physical hold = "
        "drag: the torso followed ≥ 80 % of the robot's 1 m retreat and stayed between the arms; "
        "lift: the torso rose ≥ 10 cm, lost seat contact and stayed between the arms. The lift "
        "is scored per load, the share of their weight the person carries on their own legs "
        "while being helped up (`lift_self_support`; Baxter's arms carry the rest): at the "
        "default self-support and at full weight (`lift_self_support=0`, all of it on the arms)"
        + (f"; lifts here: {loads}" if loads else "")
        + ". Rates are over all episodes; 'held given Γ-success' is the share of the "
        "Γ-successful holds that also held physically; corr = Pearson (point-biserial) "
        "correlation of final Γ_U with holding (n/a when either is constant). Files: "
        "`table_transport.md`, `table_transport.csv`. Runs: "
        + ", ".join(f"`{p}`" for p in paths)
        + ".",
        "",
    ]
    if "table_transport.md" in figures:
        lines += [transport_markdown(table), ""]
    lines += [*_transport_sentences(results), ""]
    for task, png in frames.items():
        name = f"transport_{task}_frames.png"
        if name in figures:
            src = png.parent
            if src.is_relative_to(collection.root):
                src = src.relative_to(collection.root)
            load = " at the default self-support" if task == "lift" else ""
            lines += [
                f"![transport {task}]({name})",
                "",
                f"Rendered frames of the first {task} episode (first body){load}, from `{src}`.",
                "",
            ]
    return lines


def _success_sentences(results: Mapping, paper: PaperReference) -> list[str]:
    out = []
    for cond, r in results["success"].items():
        ref = paper["success"].get(cond)
        if ref is None:
            ref_txt = "paper: no number (qualitative only)"
        elif ref.get("std") is None:
            ref_txt = f"paper {ref['mean']:.1f} % ({ref.get('note', 'no s.d.')}, no s.d.)"
        else:
            ref_txt = f"paper {ref['mean']:.1f} ± {ref['std']:.1f} %"
        if r is None:
            out.append(f"- {cond}: no data (not evaluated) — {ref_txt}.")
        else:
            diff = "" if ref is None else f"difference {r['mean'] - ref['mean']:+.1f} points; "
            out.append(
                f"- {cond}: {r['mean']:.1f} ± {r['std']:.1f} % vs {ref_txt}; {diff}"
                f"{r['n_batches']} batches, {r['n_episodes']} episodes."
            )
    return out


def _reward_sentences(results: Mapping) -> list[str]:
    training = {k: v for k, v in results["training"].items() if v is not None}
    finals = {
        k: v["final_reward_smoothed"]
        for k, v in training.items()
        if v.get("final_reward_smoothed") is not None
    }
    out = []
    for k, v in finals.items():
        rate = training[k]["success_rate_mean"]
        out.append(
            f"- {OBS_LABELS.get(k, k)}: smoothed reward mean at the last episode r = {_f(v, 3)} "
            f"({training[k]['n_seeds']} seeds; training success rate "
            f"{_f(None if rate is None else 100 * rate, 1)} %)."
        )
    if len(finals) >= 2:
        ranking = sorted(finals, key=lambda k: -finals[k])
        ours = " > ".join(OBS_LABELS.get(k, k) for k in ranking)
        paper_rank = [k for k in OBS_ORDER if k in finals]
        verdict = "matches" if ranking == paper_rank else "differs from"
        out.append(
            f"- Ordering at the last episode: {ours}; this {verdict} the paper's ordering "
            f"({' > '.join(OBS_LABELS[k] for k in paper_rank)}; Sec. V-A: W+L converges after "
            "about 600 episodes, W is worse, P fails). The paper's Fig. 6a data are not in its "
            "LaTeX source, so only the ordering is compared."
        )
    return out or ["- No training data."]


def _nearest(episodes: Sequence[int], target: int) -> int:
    return min(range(len(episodes)), key=lambda i: abs(episodes[i] - target))


def _online_sentences(results: Mapping, paper: PaperReference) -> list[str]:
    ref = paper["online_eval"]
    out = []
    for obs, r in results["online_eval"].items():
        if r is None:
            out.append(f"- {OBS_LABELS.get(obs, obs)}: no data.")
            continue
        ep = r["episodes"][-1]
        text = (
            f"- {OBS_LABELS.get(obs, obs)}: {_f(r['linking'][-1])} at episode {ep} "
            f"({_ci(r['lower'][-1], r['upper'][-1])}, {r['n_seeds']} seeds)"
        )
        if obs == "wl":
            i = _nearest(ref["episodes"], ep)
            j = _nearest(ref["band_episodes"], ep)
            text += (
                f" vs paper W+L {ref['linking'][i]:.2f} at episode {ref['episodes'][i]} "
                f"(95 % CI {ref['band_lower'][j]:.2f}–{ref['band_upper'][j]:.2f})"
            )
        out.append(text + ".")
    return out


def _noise_sentences(results: Mapping, paper: PaperReference) -> list[str]:
    out = []
    for key, mean in results["noise"].items():
        ref = paper["noise"].get(key)
        ref_txt = (
            f"paper {ref['linking'][-1]:.2f} (band {ref['lower'][-1]:.2f}–{ref['upper'][-1]:.2f})"
            if ref
            else "paper: not reported"
        )
        if mean is None:
            out.append(f"- σ = {key} m: no data (not evaluated) — {ref_txt}.")
            continue
        ci = results["noise_ci95"][key]
        out.append(
            f"- σ = {key} m: {GAMMA_TXT} at step {ci['steps'][-1]} = {_f(mean[-1])} "
            f"({_ci(ci['lower'][-1], ci['upper'][-1])}, n = {ci['n']} episodes) vs {ref_txt}."
        )
    return out


GAMMA_TXT = "Γ_U"


def _runs_table(collection: Collection) -> list[str]:
    lines = [
        "| Run | Status | Commit | Machine | Train wall time (s) | Eval wall time (s) |",
        "|---|---|---|---|---|---|",
    ]
    for r in collection.runs.itertuples():
        lines.append(
            f"| `{r.path}` | {r.status} | {_s(r.git_commit)} | {_s(r.machine)} "
            f"| {_f(r.wall_time_s, 1)} | {_f(r.eval_wall_time_s, 1)} |"
        )
    return lines


def _eval_commands(collection: Collection) -> list[str]:
    runs = collection.runs[collection.runs["eval_command"].notna()]
    return [
        f"- `{r.path}`: `{r.eval_command}` (commit {_s(r.eval_git_commit)}, machine "
        f"{_s(r.eval_machine)}, {_f(r.eval_wall_time_s, 1)} s)"
        for r in runs.itertuples()
    ]


def _unique(values: pd.Series) -> str:
    return ", ".join(sorted({str(v) for v in values.dropna()})) or "n/a"


def build_readme(
    collection: Collection,
    results: Mapping,
    paper: PaperReference,
    figures: Sequence[str],
    meta: Mapping[str, Any],
    eval_dir: Path | None,
    matrices: Mapping | None,
    holds: Mapping | None,
    frames: Mapping[str, Path] | None = None,
) -> str:
    """README.md text: every figure/table with generated comparison sentences and provenance."""
    cond = results["condition"]
    runs = results["runs"]
    train_wall = collection.complete_runs["wall_time_s"].dropna()
    lines = [
        "# Reproduction report: Yuan et al., ICRA 2019",
        "",
        "Generated automatically by `wam.report`; every sentence below is filled in from the "
        "numbers in `results.json` (placeholders for the discussion, not hand-written claims). "
        f"Paper numbers: {paper.get('source')}.",
        "",
        f"Training condition compared: scenario `{cond['scenario']}`, body `{cond['body']}`, "
        f"training noise σ = {cond['sigma']}. Runs: {runs['found']} of {runs['expected']} "
        f"expected runs complete ({runs['complete_total']} complete run directories in total).",
        "",
    ]

    lines += ["## Fig. 6a — training reward", ""]
    if "fig6a_reward.png" in figures:
        lines += [
            "![Fig. 6a](fig6a_reward.png)",
            "",
            "Reward mean per step of every episode, each run smoothed with a "
            f"{SMOOTH_WINDOW}-point centred rolling mean, then averaged over seeds; "
            "band = ±1 sample s.d. over seeds.",
            "",
        ]
    lines += [*_reward_sentences(results), ""]

    lines += ["## Fig. 6b — online evaluation", ""]
    if "fig6b_online_eval.png" in figures:
        lines += [
            "![Fig. 6b](fig6b_online_eval.png)",
            "",
            "Mean final Γ_U of the deterministic policy vs training episode (log x); band = 95 % "
            "Student-t confidence interval of the mean over seeds. Dashed: paper W+L with its "
            "95 % CI band.",
            "",
        ]
    lines += [*_online_sentences(results, paper), ""]

    lines += ["## Fig. 8 — perception noise", ""]
    if "fig8_noise.png" in figures:
        lines += [
            "![Fig. 8](fig8_noise.png)",
            "",
            "Γ_U after each step for each perception-noise σ (m); band = 95 % Student-t CI of the "
            "mean over episodes. Right panel: the paper's curves and bands. Note that the paper's "
            "bands (half-width ≈ 0.57 at step 10, 100 episodes) are symmetric about the mean and "
            "far wider than a CI of the mean over 100 episodes; they look like ±1.96 s.d. of "
            "single episodes, so band widths are not directly comparable.",
            "",
        ]
    lines += [*_noise_sentences(results, paper), ""]

    lines += ["## Fig. 4 — Writhe matrix and Laplacian coordinates", ""]
    if "fig4_heatmaps.png" in figures and matrices is not None:
        g0 = matrices.get("linking_first")
        g1 = matrices.get("linking_final")
        lines += [
            "![Fig. 4](fig4_heatmaps.png)",
            "",
            f"W_U (20×14) and L_U (38×3) at the first and final step of one episode of "
            f"`{eval_dir}`; colour scales shared per row. Γ_U rises from "
            f"{_f(None if g0 is None else float(g0))} to {_f(None if g1 is None else float(g1))} "
            "(paper Fig. 4 shows the same qualitative increase; it gives no numbers).",
            "",
        ]
    else:
        lines += ["- No eval/matrices.npz found.", ""]

    lines += ["## Fig. 7 — example holds", ""]
    if "fig7_holds.png" in figures and holds:
        lines += ["![Fig. 7](fig7_holds.png)", "", f"Rendered final holds from `{eval_dir}`.", ""]
        examples = paper.get("holds_examples", {})
        for c, h in holds.items():
            ref = examples.get(c)
            ref_txt = (
                f"paper examples Γ_U = {', '.join(f'{v:.1f}' for v in ref)}"
                if ref
                else "paper: qualitative only"
            )
            lines.append(f"- {c}: Γ_U = {_f(h.get('linking'))} ({ref_txt}).")
        lines.append("")
    else:
        lines += ["- No eval/holds.json found.", ""]

    lines += ["## Table II — success rates", ""]
    lines += [
        "Success = final Γ_U > 1.5 after 10 steps. Per condition: mean ± population s.d. "
        "(ddof = 0, the estimator that reproduces the paper's values) of the per-batch success "
        "rate. Files: `table_success.md`, `table_success.csv`.",
        "",
    ]
    if "table_success.md" in figures:
        lines += [success_markdown(success_table(collection.success, paper)), ""]
    lines += [*_success_sentences(results, paper), ""]
    nulls = [c for c in CONDITIONS if results["success"].get(c) is None]
    if nulls:
        lines += [f"Null in results.json (no data): {', '.join(nulls)}.", ""]

    lines += _transport_section(collection, results, figures, frames or {})
    lines += _targets_section(results)

    lines += ["## Missing or failed runs", ""]
    problems = list(runs["missing"])
    problems += [f for f in failed_runs(collection) if not any(f in m for m in runs["missing"])]
    problems += [f"warning: {w}" for w in collection.warnings]
    lines += [f"- {p}" for p in problems] if problems else ["None."]
    lines.append("")

    lines += ["## Provenance", ""]
    lines += [
        f"- Report command: `{meta.get('command', 'n/a')}`",
        f"- Report git commit: {meta.get('git_commit', 'n/a')}",
        f"- Report machine: {meta.get('machine', 'n/a')}",
        f"- Report generated: {meta.get('generated_at', 'n/a')}; report wall time "
        f"(collect + render): {_f(meta.get('wall_time_s'), 1)} s",
        f"- Training wall time over complete runs: total {_f(float(train_wall.sum()), 1)} s, "
        f"mean {_f(float(train_wall.mean()) if len(train_wall) else None, 1)} s per run",
        f"- Training commits: {_unique(collection.complete_runs['git_commit'])}",
        f"- Training machines: {_unique(collection.complete_runs['machine'])}",
        "",
    ]
    lines += _stage_sections(meta)
    cmds = _eval_commands(collection)
    if cmds:
        lines += ["Evaluation commands:", "", *cmds, ""]
    lines += ["Runs:", "", *_runs_table(collection), ""]
    return "\n".join(lines)


TARGETS = (
    ("success, standard (%)", ("success", "standard", "mean"), 99.0),
    ("success, slim (%)", ("success", "slim", "mean"), 98.0),
    ("success, stout (%)", ("success", "stout", "mean"), 95.0),
    ("success, floating (%)", ("success", "floating", "mean"), 100.0),
    ("success, horizontal (%)", ("success", "horizontal", "mean"), 95.0),
    ("mean final Γ_U, σ = 0 m", ("noise", "0.0", -1), 1.78),
    ("mean final Γ_U, σ = 0.3 m", ("noise", "0.3", -1), 1.70),
    ("online eval Γ_U by 2000 episodes (W+L)", ("online_eval", "wl", "linking", -1), 1.9),
)
"""The project's reproduction targets (the paper's numbers or better, same protocol)."""

MISSED_NOTES = {
    "success, standard (%)": (
        "the failures are holds whose final Γ_U ends just under 1.5 at an unlucky wave phase: "
        "the body keeps bobbing inside a closed hold, and Γ_U of one hold changes with the phase "
        "(see the scripted hold's range over phases in the calibration table). Tried: action "
        "scale, controller timing, placement of the square, a learning rate annealed to 0 "
        "(adopted: `algo.lr_schedule=linear`)."),
    "success, slim (%)": "as for the standard body (same policy, same failure mode).",
    "success, stout (%)": (
        "as for the standard body; the wider torso also leaves the arms less room to close "
        "under the shoulders."),
    "success, floating (%)": (
        "the policies act nearly open-loop — one learned motion for the upright bobbing body — "
        "and the floating body leans back and rolls (`motion.tilt_pitch`, `motion.tilt_roll`), "
        "so the same motion sometimes closes too shallow a hold. Training on random tilts would "
        "make floating part of the training distribution; not done, to keep the paper's "
        "protocol (training on the upright standard body only)."),
    "success, horizontal (%)": (
        "the waves: they move the lying body up and down across its axis, and a hold from "
        "below cannot follow it — when the body rises it lifts off the arms and Γ_H drops "
        "(the scripted cradle passes 1.5 on every still body but not in waves, see the "
        "horizontal calibration table); a policy trained on a still lying body "
        "(`motion=still`) does far better. Tried: the body's placement (x, y, z), the lying "
        "arms' abduction, the square's size, pressing the arms up at the end of the hold."),
    "mean final Γ_U, σ = 0 m": (
        "the final Γ_U of a hold in waves is bounded by what the hold keeps while the body bobs "
        "inside it; the scripted reference hold's mean over wave phases (calibration table) is "
        "of the same size."),
    "mean final Γ_U, σ = 0.3 m": (
        "the noise barely changes the policy's actions (it acts nearly open-loop), so this "
        "follows the σ = 0 number."),
    "online eval Γ_U by 2000 episodes (W+L)": (
        "as for the σ = 0 Γ_U: one deterministic episode per seed at each point, bounded by the "
        "hold in waves."),
    "ordering": (
        "the learned policies act nearly open-loop (fed their first observation at every step "
        "they keep almost the same success), so what the observation encodes matters little "
        "and seed noise decides the ordering; the Laplacian coordinates of the simulated "
        "skeleton also sit on exact Delaunay ties (`env.laplacian_graph`)."),
}
"""Causes found for each target when it is missed (shown under the targets table only then)."""


def _scaled(value: float | None, scale: float, digits: int) -> str:
    """``value × scale`` formatted with ``digits`` decimals (n/a for None)."""
    return _f(None if value is None else scale * value, digits)


def _targets_section(results: Mapping) -> list[str]:
    """Each target with this reproduction's number and whether it is met; never hides a miss."""
    lines = ["## Targets", "", "The project's targets (the paper's numbers or better, same "
             "protocol). A missed target is reported as missed, with the cause as far as it "
             "was found (below the table), not tuned away.", "",
             "| target | goal | this reproduction | |", "|---|---|---|---|"]
    missed: list[str] = []
    for label, path, goal in TARGETS:
        value: Any = results
        for key in path:
            try:
                value = value[key]
            except (KeyError, IndexError, TypeError):
                value = None
                break
        verdict = "no data" if value is None else ("met" if value >= goal else "missed")
        lines.append(f"| {label} | ≥ {_f(goal)} | {_f(value)} | {verdict} |")
        if verdict == "missed":
            missed.append(label)
    training = {k: v for k, v in (results.get("training") or {}).items() if v is not None}
    rows = (("ablation ordering of reward curves (mean reward over training ± s.d. over seeds)",
             "reward_curve_mean", "reward_curve_std", 1.0, "", 2),
            ("ablation ordering by final success (± s.d. over seeds)", "success_rate_mean",
             "success_rate_std", 100.0, " %", 1))
    for label, mean_key, std_key, scale, unit, digits in rows:
        have = [k for k in training if training[k].get(mean_key) is not None]
        if not have:
            continue
        order = sorted(have, key=lambda k: -training[k][mean_key])
        ours = " > ".join(
            f"{OBS_LABELS.get(k, k)} ({_scaled(training[k].get(mean_key), scale, digits)} ± "
            f"{_scaled(training[k].get(std_key), scale, digits)}{unit})" for k in order)
        met = order == [k for k in OBS_ORDER if k in have]
        lines.append(f"| {label} | W+L > W > P | {ours} | {'met' if met else 'missed'} |")
        if not met and "ordering" not in missed:
            missed.append("ordering")
    if missed:
        lines += ["", "Missed targets, causes as far as found:", ""]
        lines += [f"- {'ablation ordering' if k == 'ordering' else k}: {MISSED_NOTES[k]}"
                  for k in missed]
    return lines + [""]


def _calibration_table(res: Mapping[str, Any]) -> list[str]:
    """Markdown rows of one scenario's calibration: body/motion × policy."""
    lines = ["| body / motion | scripted hold | zero action | random |", "|---|---|---|---|"]
    for key in sorted({k.rsplit("/", 1)[0] for k in res}):
        cells = [f"{_f(res[f'{key}/{p}']['linking_mean'])} "
                 f"[{_f(res[f'{key}/{p}']['linking_min'])}, "
                 f"{_f(res[f'{key}/{p}']['linking_max'])}]"
                 for p in ("scripted", "zero", "random")]
        lines.append(f"| {key} | " + " | ".join(cells) + " |")
    return lines


def _stage_sections(meta: Mapping[str, Any]) -> list[str]:
    """Calibration (``wam.calibrate``) and reproduction timing (``wam.reproduce``), when the
    output folder holds their ``calibration.json`` / ``reproduction.json``."""
    lines: list[str] = []
    calibration = meta.get("calibration")
    if calibration:
        lines += ["## Calibration of the scene (before any learning)", "",
                  "Final total linking at the centre of the placement square "
                  "(`python -m wam.calibrate`; still: 1 episode, waves: 8 phases; mean [min, "
                  "max]). Upright: the scripted reference hold must reach Γ_U ≥ 2.0 on still "
                  "bodies with both arms below the shoulders. Horizontal: the scripted cradle "
                  "(arms under the shoulders and the hips) must reach Γ_H > 1.5 on still bodies.",
                  ""]
        tables = (("Upright, Γ_U", calibration.get("results")),
                  ("Horizontal, Γ_H", calibration.get("horizontal")))
        for title, res in tables:
            if res:
                lines += [f"{title}:", "", *_calibration_table(res), ""]
        lines += ["![calibration](calibration_holds.png)", "",
                  f"Calibration commit {calibration.get('git_commit', 'n/a')}, machine "
                  f"{calibration.get('machine', 'n/a')}.", ""]
    reproduction = meta.get("reproduction")
    if reproduction:
        lines += ["## Reproduction wall time", "",
                  f"{reproduction.get('note', '')}", "", "| stage | wall time (s) |", "|---|---|"]
        lines += [f"| {k} | {_f(v, 1)} |" for k, v in reproduction["stages"].items()]
        lines.append("")
    return lines


def _json_default(obj: Any) -> Any:
    if hasattr(obj, "item"):
        return obj.item()
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def write_report(
    collection: Collection,
    out_dir: str | Path,
    meta: Mapping[str, Any] | None = None,
    *,
    expected_obs: Sequence[str] = OBS_ORDER,
    expected_seeds: Sequence[int] = range(5),
    scenario: str = "upright",
    body: str = "standard",
    sigma: float = 0.0,
    paper: PaperReference | None = None,
) -> list[Path]:
    """Write figures with data, the tables, results.json and README.md to ``out_dir``.

    Rendered transport frames (``eval/transport_<task>_frames.png``; for the lift the default
    self-support's) are copied as ``transport_<task>_frames.png``.

    Report files from an earlier run that no longer have data are removed so the directory
    always matches README.md. Returns the written paths.
    """
    start = time.perf_counter()
    out = Path(out_dir)
    meta = dict(meta or {})
    paper = load_paper_reference() if paper is None else paper
    results = results_dict(collection, paper, expected_obs, expected_seeds, scenario, body, sigma)

    eval_dir = primary_eval_dir(collection)
    matrices = load_matrices(eval_dir) if eval_dir else None
    holds = load_holds(eval_dir) if eval_dir else None
    episodes = select_runs(collection.episodes, scenario, body, sigma)
    online = select_runs(collection.online_eval, scenario, body, sigma)

    builders: dict[str, Callable[[], Figure]] = {}
    if not episodes.empty:
        builders["fig6a_reward.png"] = lambda: fig6a_reward(episodes)
    if not online.empty:
        builders["fig6b_online_eval.png"] = lambda: fig6b_online_eval(online, paper)
    if not collection.noise.empty:
        builders["fig8_noise.png"] = lambda: fig8_noise(collection.noise, paper)
    if matrices is not None:
        builders["fig4_heatmaps.png"] = lambda: fig4_heatmaps(matrices)
    if holds and eval_dir is not None:
        builders["fig7_holds.png"] = lambda: fig7_holds(holds, eval_dir)
    payload: dict[str, bytes] = {name: _png(build()) for name, build in builders.items()}

    table = success_table(collection.success, paper)
    if not table.empty:
        payload["table_success.csv"] = table.to_csv(index=False, float_format="%.4f").encode()
        payload["table_success.md"] = success_markdown(table).encode()
    ttable = transport_table(collection.transport)
    if not ttable.empty:
        payload["table_transport.csv"] = ttable.to_csv(index=False, float_format="%.4f").encode()
        payload["table_transport.md"] = transport_markdown(ttable).encode()
    frames = transport_frames(collection)
    for task, png in frames.items():
        payload[f"transport_{task}_frames.png"] = png.read_bytes()
    payload["results.json"] = (
        json.dumps(results, indent=2, default=_json_default, allow_nan=False) + "\n"
    ).encode()
    meta["wall_time_s"] = float(meta.get("wall_time_s") or 0.0) + time.perf_counter() - start
    readme = build_readme(
        collection, results, paper, list(payload), meta, eval_dir, matrices, holds, frames
    )
    payload["README.md"] = readme.encode("utf-8")

    written = []
    for name, data in payload.items():
        atomic_write_bytes(out / name, data)
        written.append(out / name)
    for stale in (*FIGURE_FILES, *TABLE_FILES):
        if stale not in payload:
            (out / stale).unlink(missing_ok=True)
    for old in out.glob("transport_*_frames.png"):
        if old.name not in payload:
            old.unlink(missing_ok=True)
    return written
