"""Do two runs roots hold the same runs? (docs/reproducibility.md)

    python -m wam.analysis.compare_runs reports/runs runs   # published against retrained

For every complete run present below both roots at the same relative path (the path holds the
config's hash, so the same config and seed): the final success and mean final Γ of each, the
MuJoCo version each recorded, and whether the two ``episodes.csv`` are identical in every
column but the wall time, or from which episode they differ. A Markdown table on stdout.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pandas as pd

from wam.commands import ArgumentParser

IGNORED = ("wall_time",)
"""Columns of ``episodes.csv`` that differ between identical runs (the machine's timing)."""


def first_difference(a: pd.DataFrame, b: pd.DataFrame) -> int | None:
    """The first episode at which two ``episodes.csv`` differ (over their common episodes and
    columns, ``IGNORED`` aside), or None if they agree on all of them."""
    columns = [c for c in a.columns if c in b.columns and c not in IGNORED]
    n = min(len(a), len(b))
    differs = (a[columns].iloc[:n].to_numpy() != b[columns].iloc[:n].to_numpy()).any(axis=1)
    hits = differs.nonzero()[0]
    return int(a["episode"].iloc[hits[0]]) if len(hits) else None


def compare(left: Path, right: Path) -> pd.DataFrame:
    """One row per complete run below both roots (see the module docstring)."""
    rows = []
    for summary in sorted(left.rglob("summary.json")):
        rel = summary.parent.relative_to(left)
        other = right / rel / "summary.json"
        if not other.exists():
            continue
        a, b = json.loads(summary.read_text()), json.loads(other.read_text())
        diff = first_difference(pd.read_csv(summary.parent / "episodes.csv"),
                                pd.read_csv(other.parent / "episodes.csv"))
        rows.append({"run": str(rel), "success_left": 100 * a["success_rate"],
                     "success_right": 100 * b["success_rate"],
                     "linking_left": a["final_linking_mean"],
                     "linking_right": b["final_linking_mean"],
                     "mujoco_left": a.get("versions", {}).get("mujoco", "n/a"),
                     "mujoco_right": b.get("versions", {}).get("mujoco", "n/a"),
                     "first_difference": diff})
    return pd.DataFrame(rows)


def main(argv: list[str] | None = None) -> int:
    """Print the table of the runs below both roots (see the module docstring).

    Args:
        argv: the arguments (default ``sys.argv[1:]``).

    Returns:
        The exit code: 0, or 2 for a bad argument or no run below both roots.
    """
    parser = ArgumentParser(prog="python -m wam.analysis.compare_runs",
                            description=__doc__.split("\n")[0])
    parser.add_argument("left", type=Path)
    parser.add_argument("right", type=Path)
    args = parser.parse_args(argv)
    table = compare(args.left, args.right)
    if table.empty:
        print(f"error: no complete run below both {args.left} and {args.right}; give two runs "
              "roots that hold the same config folders", file=sys.stderr)
        return 2
    print("| run | success (%) | final Γ | MuJoCo | episodes.csv |\n|---|---|---|---|---|")
    for r in table.itertuples():
        same = "identical" if pd.isna(r.first_difference) else \
            f"differs from episode {int(r.first_difference)}"
        print(f"| `{r.run}` | {r.success_left:.0f} / {r.success_right:.0f} | "
              f"{r.linking_left:.3f} / {r.linking_right:.3f} | {r.mujoco_left} / "
              f"{r.mujoco_right} | {same} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
