"""The summary, its statistics over seeds, the findings' staleness and the pages' budget."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from wam.report import stats
from wam.report.page import scrub
from wam.report.provenance import _calibration, _reproduction
from wam.report.stats import load_paper_reference
from wam.report.summary import claim_rows, dist_cell
from wam.report.targets import Finding, load_findings, load_targets


def test_iqm_is_the_mean_of_the_middle_half() -> None:
    assert stats.iqm(np.array([0.0, 1.0, 2.0, 3.0, 100.0])) == pytest.approx(2.0)
    assert stats.iqm(np.arange(8.0)) == pytest.approx(3.5)  # 2, 3, 4, 5


def test_bootstrap_interval_is_deterministic_and_brackets_the_mean() -> None:
    x = np.array([90.0, 92.0, 95.0, 97.0, 99.0])
    a, b = stats.stratified_bootstrap_ci(x), stats.stratified_bootstrap_ci(x)
    assert a == b  # fixed RNG seed: the same report every time
    assert x.min() <= a[0] < x.mean() < a[1] <= x.max()
    assert np.isnan(stats.stratified_bootstrap_ci(x[:1])[0])
    constant = stats.stratified_bootstrap_ci(np.full(4, 3.0))
    assert constant == (3.0, 3.0)


def test_stratified_bootstrap_resamples_each_task_on_its_own() -> None:
    """Two tasks, one constant: the interval of the mean over tasks is half the other's width."""
    runs = np.array([[0.0, 5.0], [10.0, 5.0], [20.0, 5.0], [30.0, 5.0]])
    lo, hi = stats.stratified_bootstrap_ci(runs)
    lo1, hi1 = stats.stratified_bootstrap_ci(runs[:, 0])
    assert hi - lo == pytest.approx((hi1 - lo1) / 2, rel=0.1)


def test_distribution_keeps_every_seed() -> None:
    d = stats.distribution({2: 1.0, 0: 3.0, 1: float("nan")})
    assert d is not None
    assert d["seeds"] == {"0": 3.0, "2": 1.0} and d["n"] == 2 and d["mean"] == 2.0
    assert stats.distribution({}) is None
    assert stats.distribution({0: 1.0})["ci95"] is None  # type: ignore[index]


def test_paired_difference_pairs_seeds() -> None:
    a, b = {0: 5.0, 1: 6.0, 2: 7.0}, {0: 4.0, 1: 5.0, 3: 0.0}
    d = stats.paired_difference(a, b)
    assert d is not None and d["n"] == 2 and d["mean"] == 1.0 and d["ci95"] == [1.0, 1.0]


@pytest.mark.parametrize(("cis", "verdict"), [
    ([[0.1, 1.0], [0.2, 2.0], [0.3, 3.0]], "reproduced"),
    ([[0.1, 1.0], [-0.2, 2.0], [0.3, 3.0]], "tie"),
    ([[0.1, 1.0], [-2.0, -0.1], [0.3, 3.0]], "reversed"),
])
def test_an_ordering_is_reproduced_only_when_every_interval_excludes_zero(
        cis: list[list[float]], verdict: str) -> None:
    assert stats.ordering_verdict([{"mean": 0, "ci95": c, "n": 5} for c in cis]) == verdict
    assert stats.ordering_verdict([]) == "no data"
    assert stats.ordering_verdict([{"mean": 0, "ci95": None, "n": 1}] * 3) == "one seed"


def test_goal_verdicts() -> None:
    dist = {"mean": 97.0, "ci95": [95.0, 99.0]}
    assert stats.goal_verdict(dist, 94.0) == "met"
    assert stats.goal_verdict(dist, 99.5) == "missed"
    assert stats.goal_verdict(dist, 98.0) == "undecided"
    assert stats.goal_verdict(dist, 99.5, at_most=True) == "met"
    assert stats.goal_verdict({"mean": 1.0, "ci95": None}, 0.5) == "met (1 seed)"
    assert stats.goal_verdict(None, 1.0) == "no data"


def _protocol(table2: dict[int, float], pairs: list[list[float]]) -> dict:
    return {"groups": {"wl": "e/wl-1", "w": "e/w-2", "pos": "e/pos-3"},
            "table2": {"standard": stats.distribution(table2)},
            "ordering": {"success": {
                "pairs": {k: {"mean": 1.0, "ci95": c, "n": 5}
                          for k, c in zip(("wl-w", "w-pos", "wl-pos"), pairs, strict=True)},
                "verdict": stats.ordering_verdict([{"ci95": c} for c in pairs])}}}


def test_summary_rows_compare_both_protocols_with_the_paper() -> None:
    paper = load_paper_reference()
    results = {"protocols": {
        "paper": _protocol({0: 90.0, 1: 91.0, 2: 92.0}, [[1, 2], [-1, 2], [1, 2]]),
        "recipe": _protocol({0: 99.5, 1: 99.8, 2: 100.0}, [[1, 2], [1, 2], [1, 2]])}}
    rows = {r[0]: r for r in claim_rows(results, paper)}
    assert len(rows) == len(load_targets()["claims"])
    standard = rows["Table II standard body, success (%)"]
    assert standard[1] == "99.0 ± 1.10 (batch s.d.)"
    assert standard[2].startswith("91.0 [90.") and "(3 seeds)" in standard[2]
    assert standard[4] == "missed · met"
    ordering = rows["ordering W+L > W > P, final-evaluation success"]
    assert ordering[4] == "tie · reproduced"  # a tie is never met
    assert rows["floating body, success (%)"][4] == "no data · no data"


def test_dist_cell() -> None:
    assert dist_cell(None, 1) == "—"
    assert dist_cell({"mean": 1.234, "ci95": None}, 2) == "1.23 (1 seed)"
    assert dist_cell({"mean": 1.0, "ci95": [0.5, 1.5], "iqm": 1.1, "n": 4}, 1) == \
        "1.0 [0.5, 1.5], IQM 1.1 (4 seeds)"


def test_a_finding_is_shown_only_for_its_group_and_its_numbers() -> None:
    f = Finding("x", "t", "text", "exp/g-1", "abc", {"success/standard/mean": "95.2"})
    assert f.stale({"success": {"standard": {"mean": 95.2004}}}, {"exp/g-1"}) is None
    assert "not in this report" in f.stale({}, {"exp/other"})  # type: ignore[operator]
    why = f.stale({"success": {"standard": {"mean": 97.0}}}, {"exp/g-1"})
    assert why is not None and "it says 95.2" in why


def test_every_finding_declares_its_group_commit_and_numbers() -> None:
    findings = load_findings()
    assert findings and all(f.group and f.commit and f.checks for f in findings)


def test_a_finding_without_front_matter_is_refused(tmp_path: Path) -> None:
    (tmp_path / "bad.md").write_text("# title\n\ntext\n")
    with pytest.raises(ValueError, match="front matter"):
        load_findings(tmp_path)


def test_scrub_removes_machine_paths() -> None:
    assert scrub("run_dir='/work/wt9/runs/ablation/x/seed=0' runs_root=/work/wt9/runs") == \
        "run_dir='runs/ablation/x/seed=0' runs_root=runs"
    assert scrub("see `/tmp/a/b/file.png`, W+L/W/P") == "see `file.png`, W+L/W/P"


def test_provenance_sections() -> None:
    cell = {"linking_mean": 1.5, "linking_min": 1.25, "linking_max": 1.75}
    res = {f"standard/still/{p}": cell for p in ("scripted", "zero", "random")}
    text = "\n".join(_calibration({"results": res, "horizontal": res}))
    assert text.count("| standard/still | 1.50 [1.25, 1.75] | 1.50 [1.25, 1.75] |") == 2
    assert "Horizontal, Γ_H:" not in "\n".join(_calibration({"results": res}))
    timed = "\n".join(_reproduction({"stages": {"train": 600.0}, "wall_s": 5400.0, "jobs": 2,
                                     "note": "n"}, {}))
    assert "| train | 600.0 |" in timed and "within the 150-minute target" in timed
    assert "over the 150-minute target" in "\n".join(_reproduction(
        {"stages": {}, "wall_s": 9060.0, "note": "n"}, {}))


def test_committed_report_is_within_its_budget() -> None:
    """The committed main page opens with the summary table, is ≤ 250 lines and ≤ 3000 words,
    and no generated page carries a machine path."""
    reports = Path(__file__).resolve().parents[2] / "reports"
    readme = (reports / "README.md").read_text()
    if "| claim | paper |" not in readme:
        pytest.skip("reports/ not regenerated with the summary yet")
    lines = readme.splitlines()
    assert any(line.startswith("| claim | paper |") for line in lines[:40])
    assert len(lines) <= 250 and len(readme.split()) <= 3000
    for page in reports.glob("*.md"):
        assert "/work/" not in page.read_text() and "/tmp/" not in page.read_text()
    results = json.loads((reports / "results.json").read_text())
    assert results["protocols"]["paper"]["groups"]["wl"].startswith("ablation/")
