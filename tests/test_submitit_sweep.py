"""Sweeps through submitit, the code path of ``hydra/launcher=slurm``, on one machine
(``hydra/launcher=slurm_local``)."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any

import pytest
from hydra import compose, initialize_config_dir

from wam.config import register_configs

pytest.importorskip("hydra_plugins.hydra_submitit_launcher",
                    reason="the optional 'slurm' extra is not installed")

from hydra_plugins.hydra_submitit_launcher.config import (  # noqa: E402
    LocalQueueConf,
    SlurmQueueConf,
)

CONF_DIR = Path(__file__).resolve().parents[1] / "conf"


def _launcher(name: str) -> Any:
    register_configs()
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        cfg = compose(config_name="config", overrides=[f"hydra/launcher={name}"],
                      return_hydra_config=True)
    return cfg.hydra.launcher


def test_slurm_local_composes_to_submitits_local_launcher() -> None:
    """Same submitit launcher class family and queue fields as ``slurm`` (all of the plugin's
    local fields, one CPU per job)."""
    launcher = _launcher("slurm_local")
    assert launcher._target_.endswith("submitit_launcher.LocalLauncher")
    assert set(launcher) == {f.name for f in dataclasses.fields(LocalQueueConf)}
    assert launcher.cpus_per_task == 1
    slurm = _launcher("slurm")
    assert slurm._target_.endswith("submitit_launcher.SlurmLauncher")
    assert set(launcher) <= {f.name for f in dataclasses.fields(SlurmQueueConf)}


@pytest.mark.slow
def test_three_job_sweep_through_submitit(cli: Any, tiny_args: tuple[str, ...],
                                          tmp_path: Path) -> None:
    """``seed=0-2`` as three submitit jobs: three complete runs, one submitit log folder per
    job, and ``wam.report`` collects the runs like any others."""
    root = tmp_path / "runs"
    proc = cli("run", "-m", "hydra/launcher=slurm_local", f"runs_root={root}", *tiny_args,
               "seed=0-2", timeout=900)
    assert proc.returncode == 0, proc.stderr
    runs = sorted(root.glob("default/upright-standard-wl-sigma0.0-*/seed=*"))
    assert [r.name for r in runs] == ["seed=0", "seed=1", "seed=2"]
    for run in runs:
        assert (run / "summary.json").is_file() and (run / "final_model.zip").is_file()
    logs = sorted((root / ".sweeps" / "default" / ".submitit").glob("*/*_log.out"))
    assert len(logs) == 3
    assert all("Job completed successfully" in log.read_text() for log in logs)
    out = tmp_path / "report"
    report = cli("report", "--runs", str(root), "--out", str(out), timeout=300)
    assert report.returncode == 0, report.stderr
    assert "3 complete runs" in report.stdout
    results = json.loads((out / "results.json").read_text())
    assert results["training"]["wl"]["seeds"] == [0, 1, 2]
