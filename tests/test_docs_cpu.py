"""docs/reproducibility.md's comparison across CPUs: every row of its table, recomputed from the
evaluations published from the earlier machine (docs/diagnosis_runs/cpu_earlier) and the ones
republished from this machine (reports/runs)."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

REPO = Path(__file__).resolve().parents[1]
EARLIER = REPO / "docs" / "diagnosis_runs" / "cpu_earlier"
PUBLISHED = REPO / "reports" / "runs"
DOC = (REPO / "docs" / "reproducibility.md").read_text()
RUNS = {
    "ablation W+L seed 0": "ablation/upright-standard-wl-sigma0.0-b8f3df94/seed=0",
    "`wide` W+L seed 0": "wide/upright-standard-wl-sigma0.0-80a50337/seed=0",
    "horizontal seed 2":
        "horizontal_buoyant_perceive_envs16/horizontal-standard-wl-sigma0.0-16b8cead/seed=2",
}
FILES = {"success.csv": ["condition", "batch", "episode"],
         "generalization.csv": ["condition", "kind", "feed", "episode"]}
LABELS = {"generalization.csv": "grid + controls"}


def row(label: str, run: str, name: str) -> str:
    """The doc's table row of one run's file: episodes, how many differ in final Γ, success
    flips, the largest Γ change (the format the doc uses)."""
    a = pd.read_csv(EARLIER / run / name)
    b = pd.read_csv(PUBLISHED / run / "eval" / name)
    m = a.merge(b, on=FILES[name], suffixes=("_a", "_b"))
    assert len(m) == len(a) == len(b), "the two evaluations must hold the same episodes"
    gap = (m["final_linking_a"] - m["final_linking_b"]).abs()
    flips = int((m["success_a"] != m["success_b"]).sum())
    what = LABELS.get(name) or ("Table II + floating" if "floating" in set(a["condition"])
                                else "Table II")
    return (f"| {label}, {what} | {len(m)} | {int((gap > 0).sum())} | {flips} | "
            f"{gap.max():.3f} |")


CASES = [(label, run, name) for label, run in RUNS.items() for name in FILES
         if (EARLIER / run / name).exists()]


@pytest.mark.parametrize(("label", "run", "name"), CASES)
def test_every_row_of_the_cpu_table_is_recomputed(label: str, run: str, name: str) -> None:
    assert row(label, run, name) in DOC


def test_the_largest_move_of_a_table_ii_row() -> None:
    """The doc's "Table II moves by at most X points": the largest change of a condition's
    success rate between the two evaluations of any of the runs."""
    moves = []
    for run in RUNS.values():
        a = pd.read_csv(EARLIER / run / "success.csv").groupby("condition")["success"].mean()
        b = pd.read_csv(PUBLISHED / run / "eval" / "success.csv").groupby("condition")["success"]
        moves.append(float((100 * (a - b.mean())).abs().max()))
    assert f"at most {max(moves):.1f} points" in DOC


@pytest.mark.parametrize("run", RUNS.values())
def test_the_two_evaluations_are_the_commits_the_doc_names(run: str) -> None:
    """The earlier evaluation is f1e50ac's (its machine's CPU never recorded); the republished
    one's recorded commit (the working tree's when the call ended) is named in the doc."""
    earlier = json.loads((EARLIER / run / "meta.json").read_text())
    now = json.loads((PUBLISHED / run / "eval" / "meta.json").read_text())
    assert all("cpu" not in call for call in earlier["calls"])
    assert any(c["git_commit"].startswith("f1e50ac") for c in earlier["calls"])
    last = [c for c in now["calls"] if "success" in c["protocols"]][-1]
    assert f"`{last['git_commit']}`" in DOC  # the call that wrote success.csv, as recorded
    assert "87e96ae" in DOC and "f1e50ac" in DOC
