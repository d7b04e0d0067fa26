"""Issue 25's rows of the summary: the open-loop gap, the every-seed targets, the noise target
and the rows a run has only after ``protocols=[generalization,controls]``."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from wam.report import results as looks
from wam.report import stats, summary
from wam.report.collect import Collection
from wam.report.stats import load_paper_reference


def _controls(closed: list[int], opened: list[int], condition: str = "standard") -> pd.DataFrame:
    rows = [(condition, "closed", k, 1.8, s) for k, s in enumerate(closed)]
    rows += [(condition, "open", k, 1.0, s) for k, s in enumerate(opened)]
    return pd.DataFrame(rows, columns=["condition", "feed", "episode", "final_linking",
                                       "success"])


def _collection(root: Path, runs: list[tuple[str, int, str]]) -> Collection:
    frame = pd.DataFrame([{"path": p, "seed": s, "group": g, "complete": True}
                          for p, s, g in runs])
    empty = pd.DataFrame(columns=["group", "seed", "condition", "success"])
    return Collection(root, frame, empty, empty, empty, empty)


def test_controls_gap_is_closed_minus_open_over_table2_conditions() -> None:
    frame = pd.concat([_controls([1, 1, 1, 1], [1, 0, 0, 0]),           # 100 - 25 = 75
                       _controls([1, 1, 0, 0], [1, 1, 0, 0], "slim"),    # 0
                       _controls([1, 1, 1, 1], [0, 0, 0, 0], "i_body")])  # not Table II
    assert looks.controls_gap(frame) == pytest.approx(37.5)


def test_controls_by_seed_reads_each_run_of_the_group(tmp_path: Path) -> None:
    controls = pd.concat([_controls([1, 1], opened).assign(path=path, seed=seed, group=group)
                          for path, seed, group, opened in (("g/seed=0", 0, "g", [0, 0]),
                                                            ("g/seed=1", 1, "g", [1, 0]),
                                                            ("h/seed=0", 0, "h", [1, 1]))])
    # g/seed=2 is not evaluated: no value, not a zero
    col = _collection(tmp_path, [("g/seed=0", 0, "g"), ("g/seed=1", 1, "g"),
                                 ("g/seed=2", 2, "g"), ("h/seed=0", 0, "h")])
    col.controls = controls
    assert looks.controls_by_seed(col, "g") == {0: 100.0, 1: 50.0}


def test_drift_gap_is_the_mean_over_the_drift_conditions() -> None:
    seeds = pd.DataFrame({"group": "g", "seed": [0, 0, 0, 1],
                          "condition": ["i_drift", "e_drift", "i_body", "i_drift"],
                          "gap_open": [80.0, 40.0, 0.0, None]})
    assert looks.drift_by_seed(seeds, "g") == {0: 60.0}  # seed 1 has no control


def test_table2_by_seed_needs_all_four_conditions() -> None:
    rows = [("g", s, c, v) for s in (0, 1) for c, v in
            (("standard", 1.0), ("slim", 1.0), ("stout", 0.5), ("floating", 0.5))]
    rows = [r for r in rows if not (r[1] == 1 and r[2] == "floating")]
    success = pd.DataFrame(rows, columns=["group", "seed", "condition", "success"])
    assert looks.table2_by_seed(success, "g") == {0: 75.0}


def test_seed_verdict_names_the_seeds_that_miss() -> None:
    dist = stats.distribution({0: 99.0, 3: 82.8, 5: 90.2, 7: 98.0})
    assert summary.seed_verdict(dist, 98) == \
        "every seed ≥ 98 %: missed on seeds 3, 5 (82.8, 90.2 %)"
    assert summary.seed_verdict(stats.distribution({0: 99.0, 1: 98.0}), 98) == \
        "every seed ≥ 98 %: met (2 seeds)"


def _rows(protocols: dict) -> dict[str, list[str]]:
    rows = summary.claim_rows({"protocols": protocols}, load_paper_reference())
    return {r[0]: r for r in rows}


def test_summary_rows_of_issue_25() -> None:
    """Every-seed verdict beside the mean's; the noise target ≤ 5 points / ≤ 0.08 paired over
    seeds; the open-loop rows say "not evaluated" (and the command) without controls."""
    recipe = {"groups": {"wl": "recipe/x-wl"},
              "table2": {"standard": stats.distribution({0: 99.8, 1: 99.6, 2: 97.0})},
              "noise": {"success_drop": stats.paired_difference({0: 98, 1: 97, 2: 99},
                                                                {0: 96, 1: 95, 2: 96}),
                        "linking_drop": stats.paired_difference({0: 1.8, 1: 1.8, 2: 1.8},
                                                                {0: 1.6, 1: 1.6, 2: 1.7})},
              "looks": {"wl": {"table2": stats.distribution({0: 40.0, 1: 45.0}),
                               "drift": None}},
              "grid": {"wl": {"interpolation": None, "extrapolation": None, "grid": None}}}
    rows = _rows({"recipe": recipe})
    standard = rows["issue 25: Table II standard, every seed ≥ 98 %, mean ≥ 99 %"]
    assert standard[1] == "not reported; goal ≥ 99 (mean), ≥ 98 (every seed)"
    assert standard[4].endswith("every seed ≥ 98 %: missed on seed 2 (97.0 %)")
    assert standard[4].startswith("no data · mean ")
    noise = rows["noise σ = 0 → 0.3 m, drop of success (points)"]
    assert noise[1] == "not reported; goal ≤ 5" and noise[4] == "no data · met"
    gamma = rows["noise σ = 0 → 0.3 m, drop of mean final Γ_U"]
    assert "goal ≤ 0.08" in gamma[1] and gamma[4] == "no data · missed"  # drop [0.13, 0.2]
    looked = rows["issue 25: it looks, open-loop gap on Table II's conditions (points, W+L)"]
    assert looked[3].startswith("42.5 [40.0, 45.0]") and looked[4] == "no data · met"
    drift = rows["issue 25: it looks, open-loop gap on the grid's drift conditions (points, W+L)"]
    assert drift[3] == "not evaluated" and drift[4] == "no data · not evaluated"
    text = "\n".join(summary.not_evaluated({"protocols": {"recipe": recipe}}))
    assert "python -m wam.evaluate \"run_dir='<runs>/recipe'\" " \
           "\"protocols=[generalization,controls]\"" in text


def test_orderings_on_table2_and_the_grid_are_summary_rows() -> None:
    pairs = {"wl-w": {"mean": 2, "ci95": [0.5, 3], "n": 5},
             "w-pos": {"mean": 1, "ci95": [-0.5, 2], "n": 5},
             "wl-pos": {"mean": 3, "ci95": [1, 4], "n": 5}}
    verdict = stats.ordering_verdict(list(pairs.values()))
    recipe = {"groups": {}, "ordering": {"table2": {"pairs": pairs, "verdict": verdict},
                                         "grid": {"pairs": {}, "verdict": "no data"}}}
    rows = _rows({"recipe": recipe})
    assert rows["ordering W+L > W > P, Table II success (mean of the 4 conditions)"][4] == \
        "no data · tie"  # W − P's interval holds zero
    assert rows["ordering W+L > W > P, grid success (reachable conditions)"][4] == \
        "no data · no data"


def test_looks_section_per_protocol_and_obs() -> None:
    res = {"protocols": {"paper": {"looks": {"wl": {"table2": None, "drift": None}}},
                         "recipe": {"looks": {"pos": {"table2": stats.distribution(
                             {0: 1.0, 1: 3.0}), "drift": None}}}}}
    text = "\n".join(summary.looks_lines(res))
    assert "| paper protocol | W+L | not evaluated | not evaluated |" in text
    assert "| recipe | P | 2.0 [1.0, 3.0], IQM 2.0 (2 seeds) | not evaluated |" in text
    assert summary.looks_lines({"protocols": {}}) == []
