"""The user's flow (issue 26, item 1): after a sweep, ``python -m wam.report --runs DIR`` runs
the evaluations the paper's figures lack (``wam.report.evaluate_missing``) and writes DIR's
report to ``DIR/report``, never to the committed ``reports/`` unless asked."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from wam.report.__main__ import REPORTS, default_out, main
from wam.report.evaluate_missing import (
    BUDGETS,
    Budget,
    budget_line,
    missing,
    parse_budget,
    plan,
    wanted_protocols,
)

PAPER, QUICK = BUDGETS["paper"], BUDGETS["quick"]
ALL = ("success", "floating", "noise", "pictures")


def _eval_dir(tmp_path: Path, *calls: dict, files: tuple[str, ...] = ()) -> Path:
    """An ``eval/`` with ``files`` (a trailing ``/``: a folder) and ``meta.json`` of ``calls``."""
    out = tmp_path / "eval"
    out.mkdir(parents=True, exist_ok=True)
    for name in files:
        (out / name.rstrip("/")).mkdir() if name.endswith("/") else (out / name).write_text("x")
    if calls:
        (out / "meta.json").write_text(json.dumps({**calls[-1], "calls": list(calls)}))
    return out


def _call(protocols: list[str], batches: int = 5, episodes: int = 100) -> dict:
    return {"protocols": protocols, "batches": batches, "episodes": episodes}


PICTURES = ("holds.json", "holds/", "matrices.npz")


def test_nothing_evaluated_everything_is_missing(tmp_path: Path) -> None:
    assert missing(tmp_path / "eval", ALL, PAPER) == ALL


def test_an_evaluation_at_the_budget_or_more_is_cached(tmp_path: Path) -> None:
    eval_dir = _eval_dir(tmp_path, _call(list(ALL)),
                         files=("success.csv", "noise.csv", *PICTURES))
    assert missing(eval_dir, ALL, PAPER) == ()
    assert missing(eval_dir, ALL, QUICK) == ()  # 5 x 100 serves a quick look


def test_a_smaller_budget_is_redone_except_the_pictures(tmp_path: Path) -> None:
    eval_dir = _eval_dir(tmp_path, _call(list(ALL), 1, 20),
                         files=("success.csv", "noise.csv", *PICTURES))
    assert missing(eval_dir, ALL, QUICK) == ()
    assert missing(eval_dir, ALL, PAPER) == ("success", "floating", "noise")
    assert missing(eval_dir, ["noise"], Budget(5, 20)) == ()  # noise: episodes per sigma only


def test_success_and_floating_run_together(tmp_path: Path) -> None:
    """A later call of ``success`` alone rewrote success.csv without the floating rows."""
    eval_dir = _eval_dir(tmp_path, _call(["success", "floating"]), _call(["success"]),
                         files=("success.csv",))
    assert missing(eval_dir, ["success", "floating"], PAPER) == ("success", "floating")
    assert missing(eval_dir, ["success"], PAPER) == ()
    later = _eval_dir(tmp_path / "b", _call(["success", "floating"]), _call(["noise"]),
                      files=("success.csv", "noise.csv"))
    assert missing(later, ["success", "floating", "noise"], PAPER) == ()  # noise kept the csv


def test_files_recorded_but_gone_are_missing(tmp_path: Path) -> None:
    eval_dir = _eval_dir(tmp_path, _call(list(ALL)), files=("success.csv", "holds.json"))
    assert missing(eval_dir, ALL, PAPER) == ("noise", "pictures")


def test_protocols_that_do_not_run_on_the_scenario_are_never_missing(tmp_path: Path) -> None:
    assert missing(tmp_path / "eval", ALL, PAPER, "horizontal") == ("success", "pictures")


def _runs(rows: list[tuple[str, int]], scenario: str = "upright") -> pd.DataFrame:
    return pd.DataFrame([{"path": f"x/upright-standard-{obs}-sigma0.0-hash/seed={seed}",
                          "obs": obs, "seed": seed, "scenario": scenario, "body": "standard",
                          "sigma": 0.0} for obs, seed in rows])


def test_which_runs_need_what() -> None:
    runs = _runs([("wl", 1), ("wl", 0), ("w", 0), ("pos", 0)])
    wanted = wanted_protocols(runs)
    wl0, wl1 = (f"x/upright-standard-wl-sigma0.0-hash/seed={s}" for s in (0, 1))
    assert wanted[wl0] == ALL
    assert wanted[wl1] == ("success", "floating", "noise")
    assert wanted["x/upright-standard-w-sigma0.0-hash/seed=0"] == ("success", "floating")
    assert wanted_protocols(runs, scenario="horizontal") == {}


def test_plan_skips_runs_without_a_model(tmp_path: Path) -> None:
    runs = _runs([("wl", 0), ("w", 0)])
    (tmp_path / runs["path"][0]).mkdir(parents=True)
    (tmp_path / runs["path"][0] / "final_model.zip").write_text("x")
    todo, without_model = plan(tmp_path, runs, QUICK)
    assert [(e.run, e.protocols) for e in todo] == [(runs["path"][0], ALL)]
    assert without_model == [runs["path"][1]]
    line = budget_line(tmp_path, runs, QUICK, 1)
    assert "budget 1 × 20" in line and "1 evaluation run by this report" in line


def test_parse_budget() -> None:
    assert parse_budget("paper") == Budget(5, 100) and parse_budget("quick") == Budget(1, 20)
    assert parse_budget("2x50") == Budget(2, 50)
    for bad in ("fast", "0x10", "2x"):
        with pytest.raises(ValueError):
            parse_budget(bad)


def test_default_out_and_the_committed_report(tmp_path: Path, capsys) -> None:
    assert default_out(REPORTS / "runs") == REPORTS
    assert default_out(tmp_path) == tmp_path / "report"
    inside = REPORTS / "runs" / "ablation"
    if inside.is_dir():
        assert main(["--runs", str(inside)]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "--out reports" in err[0]
        assert not (inside / "report").exists()
    assert main(["--runs", str(tmp_path), "--budget", "lots"]) == 2


@pytest.mark.slow
def test_user_flow_end_to_end(tmp_path: Path) -> None:
    """A tiny obs=wl,w,pos x seeds 0-1 sweep, then the report command with the quick budget:
    every paper figure and Table II, then a second report that evaluates nothing."""
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    runs = tmp_path / "runs"
    subprocess.run([sys.executable, "-m", "wam.run", "-m", "obs=wl,w,pos", "seed=0,1",
                    "train=smoke", "train.episodes=8", "algo.n_envs=2", "algo.n_steps=10",
                    "algo.batch_size=20", "algo.n_epochs=1", "train.final_eval_episodes=2",
                    "train.progress=false", "experiment=flow", f"runs_root={runs}"],
                   check=True, env=env, cwd=tmp_path, capture_output=True)
    report = [sys.executable, "-m", "wam.report", "--runs", str(runs / "flow"), "--budget",
              "quick", "--n-envs", "2"]
    first = subprocess.run(report, env=env, cwd=tmp_path, capture_output=True, text=True)
    assert first.returncode == 0, first.stderr[-2000:]
    assert "[report] 6 evaluation(s) missing at budget 1 × 20" in first.stdout
    assert "[report] evaluation 6/6 done" in first.stdout
    out = runs / "flow" / "report"
    for name in ("fig6a_reward.png", "fig6b_online_eval.png", "fig8_noise.png",
                 "fig4_heatmaps.png", "fig7_holds.png", "table_success.md", "README.md"):
        assert (out / name).is_file(), name
    page = (out / "README.md").read_text()
    assert "budget 1 × 20" in page and "No noise evaluation" not in page
    assert "No pictures" not in page and "No Table II data" not in page
    again = subprocess.run(report, env=env, cwd=tmp_path, capture_output=True, text=True)
    assert again.returncode == 0 and "0 evaluation(s) missing" in again.stdout
