"""Tests for the ``range`` Hydra sweeper plugin (hydra_plugins/wam_range_sweeper)."""

from __future__ import annotations

import importlib
import json
import os
import subprocess
import sys
from collections import Counter
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]
if str(REPO_ROOT) not in sys.path:
    sys.path.insert(0, str(REPO_ROOT))
rs = importlib.import_module("hydra_plugins.wam_range_sweeper.range_sweeper")
OBS = ["wl", "w", "pos"]

APP = """\
import json
from pathlib import Path

import hydra
from omegaconf import DictConfig


@hydra.main(config_path="conf", config_name="config", version_base="1.3")
def main(cfg: DictConfig) -> None:
    line = json.dumps({"obs": cfg.obs, "seed": cfg.seed}) + "\\n"
    with open(Path(__file__).parent / "calls.jsonl", "a") as fh:
        fh.write(line)


if __name__ == "__main__":
    main()
"""

CONFIG = """\
defaults:
  - override hydra/sweeper: range
  - _self_

obs: wl
seed: 0
"""


@pytest.mark.parametrize(
    ("given", "expected"),
    [
        ("seed=0-4", "seed=0,1,2,3,4"),
        ("seed=0-2,7", "seed=0,1,2,7"),
        ("seed=7,0-2", "seed=7,0,1,2"),
        ("seed=3-3", "seed=3"),
        ("seed=1-2,5-6", "seed=1,2,5,6"),
        ("+new=0-1", "+new=0,1"),
        ("++new=0-1", "++new=0,1"),
        ("group@pkg=0-1", "group@pkg=0,1"),
        ("seed=010-012", "seed=10,11,12"),
    ],
)
def test_expand_ranges_expands(given: str, expected: str) -> None:
    assert rs.expand_ranges([given]) == [expected]


@pytest.mark.parametrize(
    "given",
    [
        "obs=wl,w,pos",
        "name=run-1",
        "date=2024-01-01",
        "x=-1",
        "x=1-",
        "x=-1-3",
        "lr=1e-3",
        "x=1.5-2",
        "seed=range(0,3)",
        "seed=choice(0,1)",
        "x=glob(a*)",
        "x=[0-1,2]",
        "x={a:0-1}",
        "x='0-4'",
        'x="0-4"',
        "x=${oc.env:A,0-1}",
        "~key",
        "~key=0-4",
        "key=",
        "seed=0",
    ],
)
def test_expand_ranges_leaves_alone(given: str) -> None:
    assert rs.expand_ranges([given]) == [given]


def test_expand_ranges_keeps_order_and_other_overrides() -> None:
    given = ["obs=wl,w,pos", "seed=0-2", "name=run-1", "+x=1"]
    assert rs.expand_ranges(given) == ["obs=wl,w,pos", "seed=0,1,2", "name=run-1", "+x=1"]


@pytest.mark.parametrize("given", ["seed=4-0", "seed=0-2,9-8"])
def test_expand_ranges_descending_raises(given: str) -> None:
    with pytest.raises(ValueError, match="Descending range") as info:
        rs.expand_ranges([given])
    assert isinstance(info.value, rs.RangeOverrideError)
    message = str(info.value)
    assert given in message
    assert "a <= b" in message
    assert "\n" not in message


def test_sweeper_params_are_expanded() -> None:
    sweeper = rs.RangeSweeper(max_batch_size=None, params={"seed": "0-2", "obs": "w"})
    assert sweeper._parse_config() == ["seed=0,1,2", "obs=w"]


def test_config_is_registered() -> None:
    from hydra.core.config_store import ConfigStore

    node = ConfigStore.instance().load("hydra/sweeper/range.yaml").node
    assert node._target_ == "hydra_plugins.wam_range_sweeper.range_sweeper.RangeSweeper"
    assert set(node.keys()) == {"_target_", "max_batch_size", "params"}


@pytest.fixture
def app(tmp_path: Path) -> Path:
    """A tiny Hydra app that appends the ``obs``/``seed`` it receives to calls.jsonl."""
    (tmp_path / "conf").mkdir()
    (tmp_path / "conf" / "config.yaml").write_text(CONFIG)
    script = tmp_path / "app.py"
    script.write_text(APP)
    return script


def run_app(
    script: Path, *args: str
) -> tuple[subprocess.CompletedProcess, list[tuple[str, object]]]:
    """Run the app in a subprocess with the repo root on PYTHONPATH; return result and calls."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(REPO_ROOT), env.get("PYTHONPATH", "")) if p)
    env.pop("HYDRA_FULL_ERROR", None)
    proc = subprocess.run(
        [sys.executable, str(script), *args],
        cwd=script.parent,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    calls_file = script.parent / "calls.jsonl"
    calls: list[tuple[str, object]] = []
    if calls_file.exists():
        for line in calls_file.read_text().splitlines():
            record = json.loads(line)
            calls.append((record["obs"], record["seed"]))
    return proc, calls


def _expected_pairs(seeds: list[int]) -> Counter:
    return Counter((obs, seed) for obs in OBS for seed in seeds)


def test_end_to_end_range_sweep(app: Path) -> None:
    proc, calls = run_app(app, "-m", "obs=wl,w,pos", "seed=0-4")
    assert proc.returncode == 0, proc.stderr
    assert len(calls) == 15
    assert Counter(calls) == _expected_pairs([0, 1, 2, 3, 4])
    assert all(type(seed) is int for _, seed in calls)


def test_end_to_end_range_in_comma_list(app: Path) -> None:
    proc, calls = run_app(app, "-m", "obs=w", "seed=0-2,7")
    assert proc.returncode == 0, proc.stderr
    assert sorted(calls) == [("w", 0), ("w", 1), ("w", 2), ("w", 7)]


def test_end_to_end_stock_range_function_still_works(app: Path) -> None:
    proc, calls = run_app(app, "-m", "seed=range(0,3)")
    assert proc.returncode == 0, proc.stderr
    assert sorted(calls) == [("wl", 0), ("wl", 1), ("wl", 2)]


def test_end_to_end_basic_sweeper_does_not_expand(app: Path) -> None:
    proc, calls = run_app(app, "-m", "hydra/sweeper=basic", "obs=wl,w,pos", "seed=0-4")
    assert proc.returncode == 0, proc.stderr
    assert len(calls) == 3
    assert {seed for _, seed in calls} == {"0-4"}


def test_end_to_end_descending_range_fails_with_one_line(app: Path) -> None:
    proc, calls = run_app(app, "-m", "seed=4-0")
    assert proc.returncode != 0
    assert calls == []
    assert "Descending range '4-0' in override 'seed=4-0'" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_end_to_end_joblib_launcher(app: Path) -> None:
    proc, calls = run_app(
        app,
        "-m",
        "hydra/launcher=joblib",
        "hydra.launcher.n_jobs=2",
        "obs=wl,w,pos",
        "seed=0-4",
    )
    assert proc.returncode == 0, proc.stderr
    assert len(calls) == 15
    assert Counter(calls) == _expected_pairs([0, 1, 2, 3, 4])
    assert all(type(seed) is int for _, seed in calls)


def test_sweep_jobs_are_the_jobs_the_sweep_launches_in_order(app: Path) -> None:
    """``sweep_jobs`` (what ``wam.reproduce`` starts one process per job from) must expand a
    sweep exactly as Hydra does: params first, an argument replacing the param of its key."""
    params = {"seed": "0-1", "obs": "wl,w"}
    (app.parent / "conf" / "config.yaml").write_text(
        CONFIG + "hydra:\n  sweeper:\n    params:\n      seed: 0-1\n      obs: wl,w\n")
    proc, calls = run_app(app, "-m", "seed=3-4")
    assert proc.returncode == 0, proc.stderr
    jobs = rs.sweep_jobs(params, ["seed=3-4"])
    assert jobs == [["seed=3", "obs=wl"], ["seed=3", "obs=w"], ["seed=4", "obs=wl"],
                    ["seed=4", "obs=w"]]
    assert [(job[1].split("=")[1], int(job[0].split("=")[1])) for job in jobs] == calls
    assert rs.sweep_jobs({"obs": "wl"}, ["runs_root=/tmp/x"]) == [["obs=wl", "runs_root=/tmp/x"]]
