"""The transport page (beyond the paper): Γ-success against a physical hold after the robot
drags or lifts the person (``python -m wam.transport``), and the rendered frames."""

from __future__ import annotations

import pandas as pd

from . import fmt, groups
from .evalfiles import transport_frames
from .page import Context, Page, table
from .tables import SUCCESS_THRESHOLD
from .transport_stats import transport_table

COMMAND = "python -m wam.transport run_dir=RUN task=drag"


def table_lines(ttable: pd.DataFrame) -> list[str]:
    """The transport table (``transport_stats.transport_table``) as markdown, rates in %."""
    return table(["task", "body", "episodes", "Γ-success (%)", "physical hold (%)",
                  "held given Γ-success (%)", "corr(Γ, held)"],
                 [[r.label, r.body, r.n, fmt.pct(r.gamma_success_pct), fmt.pct(r.held_pct),
                   fmt.pct(r.held_given_gamma_pct), fmt.corr(r.corr_linking_held)]
                  for r in ttable.itertuples()])


def page(ctx: Context) -> Page:
    """The transport page: the table, one generated sentence per task, the frames."""
    col = ctx.collection
    p = Page("transport", "Transport after holding (beyond the paper)", [])
    if col.transport.empty:
        p.lines += [f"No transport data: `{COMMAND}` (and `task=lift`, `task=cradle`).", ""]
        return p
    shown = groups.names(list(((ctx.results.get("groups") or {}).get("transport") or {})
                              .values()))
    ttable = transport_table(col.transport)
    p.lines += [f"Runs: {shown}. The paper shows transport only as pictures. Each deterministic "
                "hold is followed by a transport and scored twice: Γ-success = final Γ > "
                f"{SUCCESS_THRESHOLD:g} after the holding steps; physical hold = drag: the torso "
                "followed ≥ 80 % of the robot's 1 m retreat between the arms; lift and cradle: "
                "the torso rose ≥ 10 cm, off the seat, between the arms. A lift is scored per "
                "self-support (the share of the weight on the person's own legs; full weight: "
                "all on the arms). corr = point-biserial correlation of final Γ with holding. "
                "Files: `table_transport.md`, `table_transport.csv`.", "",
                *table_lines(ttable)]
    for label, g in ttable.groupby("label", sort=False):
        given = ", ".join(f"{r.body} {fmt.pct(r.held_given_gamma_pct)} %" for r in g.itertuples())
        p.lines.append(f"- {label}: held given Γ-success {given}; physical hold "
                       f"{fmt.pct(g['held_pct'].min())}–{fmt.pct(g['held_pct'].max())} % "
                       f"against Γ-success {fmt.pct(g['gamma_success_pct'].min())}–"
                       f"{fmt.pct(g['gamma_success_pct'].max())} %.")
    p.lines.append("")
    for task, png in transport_frames(col).items():
        rows = col.transport[(col.transport["task"] == task)
                             & (col.transport["path"] == str(png.parent.parent
                                                             .relative_to(col.root)))]
        first = rows.sort_values("episode").head(1)
        held = "held" if len(first) and int(first["held"].iloc[0]) else "not held"
        body = first["body"].iloc[0] if len(first) else "?"
        load = " at the default self-support" if task == "lift" else ""
        p.figure(f"transport_{task}_frames.png", png.read_bytes(),
                 f"{task}{load}: frames of the first episode ({body} body, episode 0: "
                 f"{held}), the one `wam.transport` renders, not a chosen example.")
    return p
