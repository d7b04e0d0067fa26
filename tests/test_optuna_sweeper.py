"""The Hydra Optuna sweeper plugs into ``wam.run`` beside the default range sweeper: its
``interval(a,b)`` search ranges are checked at both ends before anything runs, and a sweep
maximises the final evaluation's success rate that ``wam.run.main`` returns."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from wam.cli import CommandLineError, precheck
from wam.config import Config, register_configs, validate

pytest.importorskip("hydra_plugins.hydra_optuna_sweeper", reason="hydra-optuna-sweeper missing")
register_configs()
REPO = Path(__file__).resolve().parents[1]
TINY = ["train=smoke", "train.episodes=8", "algo.n_envs=2", "algo.n_steps=10",
        "algo.batch_size=20", "algo.n_epochs=1", "train.final_eval_episodes=2",
        "train.progress=false", "algo.vec_env=dummy"]


def test_an_interval_is_checked_at_both_ends() -> None:
    precheck(["-m", "hydra/sweeper=optuna", "algo.learning_rate=interval(1e-4,1e-3)"], "config",
             Config, validate)
    with pytest.raises(CommandLineError, match=r"algo.learning_rate=-1.0 is not allowed"):
        precheck(["-m", "hydra/sweeper=optuna", "algo.learning_rate=interval(-1,1e-3)"],
                 "config", Config, validate)
    with pytest.raises(CommandLineError, match=r"algo.learning_rate=2.0 is not allowed"):
        precheck(["-m", "hydra/sweeper=optuna", "algo.learning_rate=interval(1e-4,2)"],
                 "config", Config, validate)


def test_the_range_sweeper_stays_the_default() -> None:
    precheck(["-m", "seed=0-4", "obs=wl,w"], "config", Config, validate)


@pytest.mark.slow
def test_an_optuna_sweep_trains_and_reports_the_best_value(tmp_path: Path) -> None:
    out = subprocess.run(
        [sys.executable, "-m", "wam.run", "-m", "hydra/sweeper=optuna",
         "hydra.sweeper.n_trials=2", "hydra.sweeper.direction=maximize",
         "algo.learning_rate=interval(1e-4,1e-3)", f"runs_root={tmp_path}", *TINY],
        cwd=REPO, capture_output=True, text=True, timeout=600,
        env={**os.environ, "MUJOCO_GL": "egl"})
    assert out.returncode == 0, out.stderr[-2000:]
    assert "Best value:" in out.stdout + out.stderr
    assert len(list((tmp_path / "default").glob("*/seed=0/summary.json"))) == 2
