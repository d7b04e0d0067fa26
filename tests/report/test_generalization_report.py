"""The generalisation results across runs (``wam.report.generalization``)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from wam.report.collect import collect
from wam.report.figures import generalization_bars
from wam.report.generalization import (
    collect_generalization,
    generalization_table,
    ordering,
    per_seed,
    seed_means,
)
from wam.report.page import png as png_of


def fake_run(root: Path, name: str, obs: str, domain: str, seed: int,
             success: dict[str, tuple[list[int], list[int] | None]]) -> Path:
    """A complete run folder with a generalization.csv: per condition the closed-loop
    successes and (optionally) the open-loop ones on the first episodes."""
    run = root / name / f"seed={seed}"
    (run / "eval").mkdir(parents=True)
    (run / "config.yaml").write_text(yaml.safe_dump(
        {"experiment": name.split("/")[0], "obs": {"name": obs}, "domain": {"name": domain},
         "seed": seed}))
    (run / "summary.json").write_text(json.dumps({"seed": seed}))
    rows = []
    for condition, (closed, opened) in success.items():
        rows += [(condition, "extrapolation", "closed", k, 2.0 * s, s)
                 for k, s in enumerate(closed)]
        rows += [(condition, "extrapolation", "open", k, 1.0, s)
                 for k, s in enumerate(opened or [])]
    pd.DataFrame(rows, columns=["condition", "kind", "feed", "episode", "final_linking",
                                "success"]).to_csv(run / "eval" / "generalization.csv", index=False)
    return run


@pytest.fixture()
def root(tmp_path: Path) -> Path:
    fake_run(tmp_path, "wide/a", "wl", "wide", 0, {"c1": ([1, 1, 1, 0], [1, 0]),
                                                  "c2": ([1, 1, 0, 0], None)})
    fake_run(tmp_path, "wide/a", "wl", "wide", 1, {"c1": ([1, 1, 0, 0], None),
                                                  "c2": ([1, 0, 0, 0], None)})
    fake_run(tmp_path, "wide/b", "pos", "wide", 0, {"c1": ([1, 0, 0, 0], None),
                                                   "c2": ([0, 0, 0, 0], None)})
    fake_run(tmp_path, "wide/b", "pos", "wide", 1, {"c1": ([1, 1, 0, 0], None),
                                                   "c2": ([0, 0, 0, 0], None)})
    fake_run(tmp_path, "deep/nested/paper", "wl", "paper", 0, {"c1": ([0, 0, 0, 0], None),
                                                              "c2": ([0, 0, 0, 0], None)})
    incomplete = fake_run(tmp_path, "wide/c", "w", "wide", 0, {"c1": ([1, 1, 1, 1], None)})
    (incomplete / "summary.json").unlink()
    return tmp_path


def test_collect_reads_configs_at_any_depth_and_skips_incomplete(root: Path) -> None:
    frame = collect_generalization(collect(root, domain=None))
    groups = set(zip(frame["domain"], frame["obs"], frame["seed"], strict=True))
    assert groups == {("wide", "wl", 0), ("wide", "wl", 1), ("wide", "pos", 0),
                      ("wide", "pos", 1), ("paper", "wl", 0)}


def test_table_means_and_sds_over_seeds(root: Path) -> None:
    table = generalization_table(collect_generalization(collect(root, domain=None))).set_index(
        ["condition", "domain", "obs"])
    row = table.loc[("c1", "wide", "wl")]
    assert row["n"] == 2
    assert row["closed_mean"] == pytest.approx(62.5)          # 75 % and 50 %
    assert row["closed_sd"] == pytest.approx(np.std([75, 50], ddof=1))
    assert row["open_mean"] == 50.0 and row["n_controls"] == 1
    assert row["gap_open_mean"] == 50.0                          # closed on eps 0-1: 100 %
    assert "open_mean" not in table.columns or np.isnan(table.loc[("c2", "wide", "wl"),
                                                                  "open_mean"])


def test_ordering_pairs_seeds(root: Path) -> None:
    result = ordering(seed_means(collect_generalization(collect(root, domain=None)), set()), "wide")
    # wl: seed 0 (75 + 50) / 2 = 62.5, seed 1 (50 + 25) / 2 = 37.5
    assert result["mean"]["wl"]["mean"] == pytest.approx(50.0)
    pair = result["pairs"]["wl-pos"]
    # per seed: wl (62.5, 37.5) vs pos (12.5, 25) -> diffs 50, 12.5
    assert pair["mean"] == pytest.approx(31.25) and pair["n"] == 2
    assert pair["ci95"][0] >= 12.5 - 1e-9 and pair["ci95"][1] <= 50 + 1e-9
    assert result["verdict"] == "no data"  # no W: the ordering of three is not measured


def test_seed_means_leave_out_of_reach_conditions(root: Path) -> None:
    """A condition out of reach counts in no mean: wl seed 0 is then c1's 75 %, not
    (75 + 50) / 2."""
    means = seed_means(collect_generalization(collect(root, domain=None)), {"c2"})
    wl0 = means[(means["base_obs"] == "wl") & (means["seed"] == 0)
                & (means["trained"] == "wide")].set_index("kind")
    assert wl0.loc["extrapolation", "success"] == pytest.approx(75.0)
    assert wl0.loc["grid", "conditions"] == 1


def test_reach_of_marks_no_searched_hold_out_of_reach(tmp_path: Path) -> None:
    """Out of reach only where a search was made and no hold passes; a scripted miss without
    a search is ``not searched``; a searched hold above the threshold is reachable."""
    from wam.report.generalization import reach_of

    reachable = pd.DataFrame({"condition": ["a", "b", "c", "d"], "kind": "extrapolation",
                              "scripted_linking": [2.0, 0.3, 0.9, 1.1]})  # eval/reachable.csv
    cal = {"grid_reach": {"b": {"searched": 1.47}, "c": {"searched": 2.2}, "d": {"searched": None}}}
    reach = reach_of(reachable, cal).set_index("condition")["reach"]
    assert reach.to_dict() == {"a": "reachable", "b": "out of reach", "c": "reachable",
                               "d": "not searched"}


def test_per_seed_has_one_row_per_run_and_condition(root: Path) -> None:
    seeds = per_seed(collect_generalization(collect(root, domain=None)))
    assert len(seeds) == 10


def test_figure_is_drawn(root: Path) -> None:
    frame = collect_generalization(collect(root, domain=None))
    png = png_of(generalization_bars(generalization_table(frame)))
    assert png[:4] == b"\x89PNG"


def test_results_and_markdown_lines(root: Path) -> None:
    """``results`` gathers the grid, the orderings and the targets; the section shows a row per
    condition × group, a finding per group and the targets with their verdicts."""
    from wam.report.generalization import markdown_lines, results

    res = results(collect(root, domain=None))
    assert {(r["condition"], r["domain"], r["obs"]) for r in res["grid"]} == {
        (c, d, o) for c in ("c1", "c2") for d, o in (("wide", "wl"), ("wide", "pos"),
                                                     ("paper", "wl"))}
    assert set(res["ordering"]) == {"wide", "wide/extrapolation", "paper", "paper/extrapolation"}
    wl = {m["kind"]: m for m in res["means"] if m["trained"] == "wide" and m["obs"] == "wl"}
    assert wl["extrapolation"]["mean"] == pytest.approx(50.0)
    assert wl["extrapolation"]["seeds"] == {"0": 62.5, "1": 37.5}
    ext = res["targets"]["extrapolation_mean"]
    assert ext["value"] == pytest.approx(50.0) and ext["met"] is False
    text = "\n".join(markdown_lines(res))
    assert "| c1 | extrapolation | wide | W+L | 2 | 62 ± 18 | 50 |" in text
    assert ("- W+L trained by `wide`: 50 % on the reachable extrapolation conditions "
            "(worst c2: 38 %)") in text
    assert "| extrapolation_mean | 50.0 | >= 90 % | 2 | missed |" in text
    assert markdown_lines({})[0].startswith("- No run has a generalisation evaluation")


@pytest.mark.parametrize(("gap", "text"), [(-0.3, "0"), (0.4, "0"), (-2.4, "-2"), (86.6, "87")])
def test_gaps_are_whole_points_without_a_signed_zero(gap: float, text: str) -> None:
    from wam.report.generalization import _points

    assert _points(gap) == text


def test_table2_of_every_seed_per_domain(tmp_path: Path) -> None:
    """Each training domain gets its Table II over seeds; the paper domain's horizontal runs
    (their own conditions) are not in it."""
    from wam.report.generalization import markdown_lines, results, table2_by_seed

    for name, scenario, domain, seed, cond, wins in (
            ("ablation/a", "upright", "paper", 0, "standard", 4),
            ("ablation/a", "upright", "paper", 1, "standard", 2),
            ("horizontal/h", "horizontal", "paper", 0, "horizontal", 1),
            ("wide/a", "upright", "wide", 0, "standard", 3)):
        run = fake_run(tmp_path, name, "wl", domain, seed, {"c1": ([1, 0], None)})
        cfg = yaml.safe_load((run / "config.yaml").read_text())
        (run / "config.yaml").write_text(yaml.safe_dump({**cfg, "scenario": {"name": scenario}}))
        pd.DataFrame({"episode": [1], "timesteps": [10], "reward_mean": [0.0],
                      "reward_sum": [0.0], "final_linking": [1.0], "success": [0],
                      "wall_time": [0.1]}).to_csv(run / "episodes.csv", index=False)
        pd.DataFrame({"condition": cond, "batch": 0, "episode": range(4), "final_linking": 2.0,
                      "success": [1] * wins + [0] * (4 - wins)}).to_csv(
            run / "eval" / "success.csv", index=False)
    paper = table2_by_seed(collect(tmp_path, domain=None), "paper")
    assert sorted(zip(paper["seed"], paper["condition"], paper["success"], strict=True)) == [
        (0, "standard", 100.0), (1, "standard", 50.0)]
    res = results(collect(tmp_path, domain=None))
    assert [(r["obs"], r["condition"], r["mean"], r["count"]) for r in res["table2_paper"]] == [
        ("wl", "standard", 75.0, 2)]
    assert [(r["mean"], r["count"]) for r in res["table2_wide"]] == [(75.0, 1)]
    text = "\n".join(markdown_lines(res))
    assert "Table II conditions for the `paper` policies" in text
    assert "Table II conditions for the `wide` policies" in text
    assert text.count("each seed 1 × 4 episodes") == 2  # the budget the runs' rows show


def test_noise_cost_sentence() -> None:
    from wam.report.generalization import noise_cost_sentence

    rows = [{"obs": o, "sigma": s, "linking": 1.7, "success": v}
            for o, pairs in (("pos", ((0.0, 96.6), (0.3, 94.2))),
                             ("wl", ((0.0, 98.4), (0.1, 96.0), (0.3, 80.6))))
            for s, v in pairs]
    assert noise_cost_sentence(rows) == (
        "σ = 0.3 m costs the `wide` policies, in success (mean over seeds): "
        "W+L 17.8 points (98.4 → 80.6 %), P 2.4 points (96.6 → 94.2 %).")


def test_searched_holds_come_from_the_calibration(root: Path) -> None:
    """``results`` maps the calibration's ``grid_reach`` onto the grid (absent: not searched);
    a condition where no searched hold passes stays in the grid table, marked out of reach, and
    is left out of the extrapolation means and targets, and the page says so."""
    from wam.report.generalization import markdown_lines, results

    calibration = {"grid_reach": {"c1": {"searched": None}, "c2": {"searched": 1.2}}}
    res = results(collect(root, domain=None), calibration)
    by = {(r["condition"], r["obs"], r["domain"]): r["searched_linking"] for r in res["grid"]}
    assert by[("c1", "wl", "wide")] is None and by[("c2", "pos", "wide")] == 1.2
    assert res["out_of_reach"] == ["c2"]
    text = "\n".join(markdown_lines(res))
    assert "| c2 | extrapolation | wide | W+L | 2 | 38 ± 18 | – | – | – | – | 1.20 (out of " \
        "reach) |" in text
    assert "Out of reach: c2 (best searched hold Γ 1.20 ≤ 1.5)" in text
    assert "e over the reachable conditions: c2 (out of reach, see above)" in text
    # the wide W+L extrapolation mean and target over c1 only: seeds 75 and 50
    assert res["targets"]["extrapolation_mean"]["value"] == pytest.approx(62.5)
    wl = {m["kind"]: m for m in res["means"] if m["trained"] == "wide" and m["obs"] == "wl"}
    assert wl["extrapolation"]["mean"] == pytest.approx(62.5)
    assert wl["extrapolation"]["conditions"] == 1
    assert "`python tools/placement_edges.py reports/runs/wide`." in text
    # a hold found everywhere (or no calibration): nothing left out
    for cal in (None, {"grid_reach": {"c2": {"searched": 1.8}}}):
        res = results(collect(root, domain=None), cal)
        assert res["out_of_reach"] == [] and "Out of reach:" not in "\n".join(
            markdown_lines(res))
