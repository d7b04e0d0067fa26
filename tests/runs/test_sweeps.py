"""``wam.runs.sweeps``: the jobs of a sweep file."""

from __future__ import annotations

from pathlib import Path

import pytest

from wam.runs.sweeps import sweep_file_jobs


def test_jobs_of_a_sweep_file(tmp_path: Path) -> None:
    (tmp_path / "s.yaml").write_text("defaults:\n  - config\nhydra:\n  sweeper:\n    params:\n"
                                     "      seed: 0-1\n      obs: wl,pos\n")
    assert sweep_file_jobs("s", ["x=1"], tmp_path) == [
        ["seed=0", "obs=wl", "x=1"], ["seed=0", "obs=pos", "x=1"],
        ["seed=1", "obs=wl", "x=1"], ["seed=1", "obs=pos", "x=1"]]
    assert sweep_file_jobs("s", ["obs=w"], tmp_path) == [["seed=0", "obs=w"], ["seed=1", "obs=w"]]


def test_a_file_without_params_is_one_job(tmp_path: Path) -> None:
    (tmp_path / "one.yaml").write_text("experiment: one\n")
    assert sweep_file_jobs("one", ["seed=3"], tmp_path) == [["seed=3"]]


def test_the_shipped_sweeps() -> None:
    assert len(sweep_file_jobs("wide", [])) == 15
    assert sweep_file_jobs("wide", [])[:2] == [["seed=0", "obs=wl"], ["seed=0", "obs=w"]]
    with pytest.raises(FileNotFoundError):
        sweep_file_jobs("no_such_sweep", [])
