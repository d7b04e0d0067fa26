"""Every seed of a runs folder, one row each: the numbers a claim over seeds is made of.

    python -m wam.analysis.seeds reports/runs/recipe            # a Markdown table on stdout

For every complete run with an evaluation below the folder (``eval/success.csv``), grouped by
observation: Table II success (%) per condition (standard, slim, stout, floating), the mean
final Γ on the standard body, the perception-noise cost at σ = 0.3 m (success points and mean
final Γ lost against σ = 0, ``eval/noise.csv``; success there is final Γ > ``SUCCESS_LINKING``)
and the open-loop gap (closed − open success points, mean over Table II's conditions,
``eval/controls.csv``); a dash where a run lacks that evaluation. Then one line per observation
with the mean over its seeds. docs/recipe.md quotes this table, and a test regenerates it.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path

import pandas as pd

from wam.commands import ArgumentParser, runs_folder
from wam.config import load_run_config

CONDITIONS = ("standard", "slim", "stout", "floating")
"""Table II's conditions and the floating body, in the table's order."""
SUCCESS_LINKING = 1.5
"""Γ_ref: an episode holds when its final Γ exceeds it (the env's ``linking_ref``)."""
COLUMNS = ("obs", "seed", *CONDITIONS, "Γ standard", "noise −pts", "noise −Γ", "open-loop gap")
OBS_ORDER = ("wl", "w", "pos")


def seed_row(run: Path) -> dict[str, object]:
    """One run's row (``COLUMNS``; ``None`` where an evaluation is missing)."""
    cfg = load_run_config(run / "config.yaml")
    row: dict[str, object] = {"obs": str(cfg.obs.name), "seed": int(cfg.seed)}
    success = pd.read_csv(run / "eval" / "success.csv")
    by = success.groupby("condition")
    for c in CONDITIONS:
        row[c] = 100.0 * by["success"].mean()[c] if c in by.groups else None
    row["Γ standard"] = by["final_linking"].mean().get("standard")
    row["noise −pts"] = row["noise −Γ"] = row["open-loop gap"] = None
    noise_file = run / "eval" / "noise.csv"
    if noise_file.exists():
        noise = pd.read_csv(noise_file)
        final = noise[noise["step"] == noise["step"].max()].groupby("sigma")["linking"]
        held = final.apply(lambda s: 100.0 * (s > SUCCESS_LINKING).mean())
        if 0.0 in held.index and 0.3 in held.index:
            row["noise −pts"] = held[0.0] - held[0.3]
            row["noise −Γ"] = final.mean()[0.0] - final.mean()[0.3]
    controls_file = run / "eval" / "controls.csv"
    if controls_file.exists():
        controls = pd.read_csv(controls_file)
        rates = controls.pivot_table(index="condition", columns="feed", values="success")
        row["open-loop gap"] = 100.0 * float((rates["closed"] - rates["open"]).mean())
    return row


def seed_table(root: Path) -> pd.DataFrame:
    """The rows of every evaluated run below ``root``, by observation (W+L, W, P) and seed."""
    runs = sorted(p.parent.parent for p in root.rglob("eval/success.csv")
                  if (p.parent.parent / "config.yaml").exists())
    frame = pd.DataFrame([seed_row(r) for r in runs], columns=list(COLUMNS))
    order = {o: i for i, o in enumerate(OBS_ORDER)}
    frame["_o"] = frame["obs"].map(lambda o: order.get(o, len(order)))
    return frame.sort_values(["_o", "seed"]).drop(columns="_o").reset_index(drop=True)


def _cell(value: object, digits: int) -> str:
    if value is None or (isinstance(value, float) and pd.isna(value)):
        return "–"
    return f"{value:.{digits}f}" if isinstance(value, float) else str(value)


def markdown(frame: pd.DataFrame) -> str:
    """The table as Markdown: every seed, then the mean over each observation's seeds."""
    digits = {"Γ standard": 2, "noise −Γ": 2}
    lines = ["| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    for _, r in frame.iterrows():
        lines.append("| " + " | ".join(_cell(r[c], digits.get(c, 1)) for c in COLUMNS) + " |")
    for obs, g in frame.groupby("obs", sort=False):
        means = [_cell(pd.to_numeric(g[c]).mean() if g[c].notna().any() else None,
                       digits.get(c, 1)) for c in COLUMNS[2:]]
        lines.append(f"| {obs} | mean of {len(g)} | " + " | ".join(means) + " |")
    return "\n".join(lines) + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    """The command line; returns the exit code (2: no evaluated run; a path that is not a folder
    exits with 2 in the argument parser)."""
    p = ArgumentParser(prog="python -m wam.analysis.seeds", description=__doc__.split("\n")[0])
    p.add_argument("runs", type=runs_folder, help="a folder of runs (e.g. reports/runs/recipe)")
    args = p.parse_args(list(sys.argv[1:] if argv is None else argv))
    frame = seed_table(args.runs)
    if frame.empty:
        print(f"error: no evaluated run (eval/success.csv) below {args.runs}; evaluate first: "
              f"python -m wam.evaluate \"run_dir='{args.runs}'\"", file=sys.stderr)
        return 2
    print(markdown(frame), end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
