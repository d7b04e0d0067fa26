"""Tests of ``wam.report.cost`` (the compute the runs recorded) and of the evaluation calls
``wam.provenance.eval_calls`` reads from ``eval/meta.json``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from wam.provenance import eval_calls
from wam.report import provenance
from wam.report.collect import collect


def _run(root: Path, experiment: str, name: str, train_s: float, meta: object | None) -> Path:
    run = root / experiment / name / "seed=0"
    run.mkdir(parents=True)
    (run / "config.yaml").write_text(f"experiment: {experiment}\nseed: 0\n")
    (run / "summary.json").write_text(json.dumps({"wall_time_s": train_s}))
    if meta is not None:
        (run / "eval").mkdir()
        (run / "eval" / "meta.json").write_text(json.dumps(meta))
    return run


def test_eval_calls_of_old_new_missing_and_broken_files(tmp_path: Path) -> None:
    old = {"command": "python -m wam.evaluate a", "wall_time_s": 3.0}
    assert eval_calls(tmp_path) == []
    (tmp_path / "meta.json").write_text(json.dumps(old))
    assert eval_calls(tmp_path) == [old]  # a file from before `calls`: one call
    new = {**old, "command": "b", "calls": [old, {"command": "b", "wall_time_s": 5.0}]}
    (tmp_path / "meta.json").write_text(json.dumps(new))
    assert [c["command"] for c in eval_calls(tmp_path)] == ["python -m wam.evaluate a", "b"]
    (tmp_path / "meta.json").write_text("{not json")
    assert eval_calls(tmp_path) == []
    (tmp_path / "meta.json").write_text("[1, 2]")
    assert eval_calls(tmp_path) == []


def test_recorded_compute_sums_per_experiment(tmp_path: Path) -> None:
    _run(tmp_path, "wide", "a", 100.0, {"wall_time_s": 30.0, "calls": [
        {"wall_time_s": 10.0}, {"wall_time_s": 30.0}]})
    _run(tmp_path, "wide", "b", 50.0, {"wall_time_s": 7.0})
    _run(tmp_path, "ablation", "c", 20.0, None)
    _run(tmp_path, "ablation", "d", float("nan"), {"wall_time_s": None})
    (tmp_path / "ablation" / "e" / "seed=0").mkdir(parents=True)  # no config, no summary
    table = provenance.recorded_compute(collect(tmp_path, domain=None)).set_index("experiment")
    assert table.loc["wide"].to_dict() == {"runs": 2, "train_s": 150.0, "eval_s": 47.0,
                                           "eval_calls": 3}
    assert table.loc["ablation"].to_dict() == {"runs": 2, "train_s": 20.0, "eval_s": 0.0,
                                               "eval_calls": 1}
    res = provenance.compute(collect(tmp_path, domain=None))
    assert res["total_s"] == pytest.approx(217.0)
    lines = provenance.compute_lines(res)
    assert "| wide | 2 | 2.5 | 0.8 | 3 |" in lines
    assert any(line.startswith("Total 3.6 min serial, within the 150-minute target")
               for line in lines)


def test_recorded_compute_without_runs(tmp_path: Path) -> None:
    assert provenance.recorded_compute(collect(tmp_path, domain=None)).empty
    assert provenance.compute(collect(tmp_path, domain=None)) == {}
    assert provenance.compute_lines({}) == []


def test_over_the_target_is_said(tmp_path: Path) -> None:
    _run(tmp_path, "wide", "a", 151 * 60.0, None)
    res = provenance.compute(collect(tmp_path, domain=None))
    assert any("over the 150-minute target" in line for line in provenance.compute_lines(res))
