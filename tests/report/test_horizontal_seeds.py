"""Issue #28: the horizontal recipe over every seed beside the shipped policy (a fixture made
of the shipped run copied as five seeds with perturbed success)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pandas as pd
import pytest
import yaml

from wam.report import collect, write_report

SHIPPED = (Path(__file__).resolve().parents[2] / "reports" / "runs"
           / "horizontal_buoyant_perceive_envs16" / "horizontal-standard-wl-sigma0.0-16b8cead"
           / "seed=2")


def _copy(run: Path, to: Path, experiment: str | None = None, seed: int | None = None,
          drop: int = 0) -> None:
    (to / "eval").mkdir(parents=True)
    for name in ("summary.json", "episodes.csv", "online_eval.csv"):
        if (run / name).exists():
            shutil.copy(run / name, to / name)
    config = yaml.safe_load((run / "config.yaml").read_text())
    summary = json.loads((run / "summary.json").read_text())
    if experiment is not None:
        config["experiment"], config["seed"], summary["seed"] = experiment, seed, seed
        summary["wall_time_s"] = 3600.0 * (1 + seed)
    (to / "config.yaml").write_text(yaml.safe_dump(config))
    (to / "summary.json").write_text(json.dumps(summary))
    success = pd.read_csv(run / "eval" / "success.csv")
    success.loc[success.index[:drop], "success"] = 0  # the first `drop` episodes fail
    success.to_csv(to / "eval" / "success.csv", index=False)


@pytest.mark.skipif(not SHIPPED.is_dir(), reason="the shipped horizontal run is not there")
def test_seeds_are_a_distribution_beside_the_shipped_policy(tmp_path: Path) -> None:
    root = tmp_path / "runs"
    _copy(SHIPPED, root / "horizontal_buoyant_perceive_envs16" / "h" / "seed=2")
    for seed in range(5):
        _copy(SHIPPED, root / "horizontal_seeds" / "h" / f"seed={seed}", "horizontal_seeds",
              seed, drop=50 * seed)
    everything = collect(root, domain=None)
    write_report(collect(root), tmp_path / "out", everything=everything)
    res = json.loads((tmp_path / "out" / "results.json").read_text())
    shipped = res["success"]["horizontal"]
    published = pd.read_csv(SHIPPED / "eval" / "success.csv")
    standard_rows = published[published["condition"] == "horizontal"]
    by_batch = 100 * standard_rows.groupby("batch")["success"].mean()
    assert shipped["mean"] == pytest.approx(by_batch.mean())  # the shipped policy's own row stays
    assert res["groups"]["success"]["horizontal"].startswith("horizontal_buoyant_perceive_envs16/")
    seeds = res["horizontal_seeds"]
    assert seeds["seeds"] == [0, 1, 2, 3, 4]
    assert set(seeds["conditions"]) == {"horizontal", "horizontal-slim", "horizontal-stout"}
    standard = seeds["conditions"]["horizontal"]
    assert standard["n"] == 5 and standard["ci95"] is not None and "iqm" in standard
    episodes = everything.success[everything.success["condition"] == "horizontal"]
    per = episodes[episodes["experiment"] == "horizontal_seeds"].groupby("seed")["success"]
    assert standard["seeds"] == {str(s): pytest.approx(100 * v) for s, v in per.mean().items()}
    assert seeds["wall_time_s"] == {str(s): 3600.0 * (1 + s) for s in range(5)}
    assert seeds["total_wall_time_s"] == 3600.0 * 15
    page = (tmp_path / "out" / "horizontal.md").read_text()
    readme = (tmp_path / "out" / "README.md").read_text()
    for text in (page, readme):
        assert "| condition | shipped policy | over seeds | per seed |" in text
        assert f"| horizontal | {by_batch.mean():.1f} ± {by_batch.std(ddof=0):.2f} | " in text
        assert f"0: {standard['seeds']['0']:.1f}, 1: {standard['seeds']['1']:.1f}" in text
    cost = (tmp_path / "out" / "provenance.md").read_text()
    assert "seed 0 60.0 min, seed 1 120.0 min" in cost and "900.0 min in all" in cost
    assert "horizontal_seeds/h" not in cost.split("## Missing or failed runs")[1].split("##")[0]


def test_without_seeds_nothing_is_added(tmp_path: Path) -> None:
    from wam.report import horizontal, summary

    assert horizontal.seeds_lines({"success": {}}) == []
    assert horizontal.results(collect(tmp_path, domain=None)) == {}
    assert "Over every seed" not in "\n".join(summary.horizontal_line(
        {"success": {"horizontal": {"mean": 97.4, "std": 1.36}}}))


def test_reach_lines_count_the_heights_with_a_cradle() -> None:
    from wam.report.horizontal import reach_lines

    calibration = {"cradle_reach": {
        "linking_ref": 1.5, "git_commit": "abc1234",
        "stout": {"-0.04": {"searched": 0.9}, "+0.00": {"searched": 1.62},
                  "+0.04": {"searched": 1.7}}}}
    results = {"horizontal_seeds": {"conditions": {"horizontal-stout": {
        "mean": 1.1, "ci95": [0.2, 2.2], "iqm": 0.9, "n": 5, "seeds": {}}}}}
    lines = reach_lines(calibration, results)
    row = next(line for line in lines if line.startswith("| horizontal-stout"))
    assert "| 2 of 3 | 0.90–1.70 |" in row and "1.1 [0.2, 2.2]" in row
    assert "abc1234" in lines[0]
    assert reach_lines({}, results) == []
