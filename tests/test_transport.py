"""Tests of the transport protocol (``wam.protocols.transport_protocol``) and its command line
``python -m wam.transport``; the scene's physics is tested in ``tests/sim``."""

from __future__ import annotations

import math
import shutil
import subprocess
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pandas as pd
import pytest

from wam.config import TransportSettings, output_stem
from wam.envs.domain import Domain
from wam.envs.holding import HoldingEnv
from wam.protocols.transport_protocol import CSV_COLUMNS, LEGACY_COLUMNS, fill_water, write_csv
from wam.report.transport import TRANSPORT_FRAMES
from wam.sim.scene import Scene
from wam.sim.transport_scene import LIFT_SELF_SUPPORT, TransportScene
from wam.sim.water import WaterParams

COLUMNS = CSV_COLUMNS
Cli = Callable[..., subprocess.CompletedProcess]


def quoted(path: Path) -> str:
    """A path as a quoted Hydra value (run directories contain ``=``)."""
    return f"'{path}'"


def test_env_builds_its_scene_with_the_factory() -> None:
    factory = TransportScene.factory("lift", 0.1, 0.4)
    env = HoldingEnv(body="standard", scene_factory=factory)
    assert isinstance(env.scene, TransportScene)
    assert (env.scene.task, env.scene.lift_gravcomp, env.scene.lift_self_support) == \
        ("lift", 0.1, 0.4)
    assert type(HoldingEnv(body="standard").scene) is Scene


def test_env_rebuilds_a_new_body_with_the_factory() -> None:
    env = HoldingEnv(body="standard", domain=Domain(body={"height": (1.6, 1.9)}),
                     scene_factory=TransportScene.factory("drag"))
    first = env.scene
    env.reset(seed=0)
    assert env.scene is not first and isinstance(env.scene, TransportScene)
    assert env.scene.humanoid == env._scene_body


def test_factory_checks_before_compiling() -> None:
    with pytest.raises(ValueError, match="task='fly'"):
        TransportScene.factory("fly")
    with pytest.raises(ValueError, match="exceeds 1"):
        TransportScene.factory("lift", 0.6, 0.5)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"task": "fly"}, "task='fly' is not known; allowed: drag, lift"),
    ({"episodes": 0}, "episodes=0 must be an integer >= 1"),
    ({"episodes": 2.0}, "episodes=2.0 must be an integer >= 1"),
    ({"lift_self_support": 1.5}, "lift_self_support=1.5 out of range"),
    ({"lift_squeeze": -0.1}, "lift_squeeze=-0.1 out of range"),
])
def test_settings_refuse_bad_values(kwargs: dict[str, Any], message: str) -> None:
    with pytest.raises(ValueError, match=message.replace("(", r"\(")):
        TransportSettings(**kwargs)


def test_settings_stem_and_recorded_support() -> None:
    assert TransportSettings().stem == "transport_drag"
    assert math.isnan(TransportSettings().self_support)
    lift = TransportSettings(task="lift", lift_self_support=0.0)
    assert lift.stem == "transport_lift-full" and lift.self_support == 0.0
    assert TransportSettings(water="buoyant").stem == "transport_drag-buoyant"
    assert TransportSettings(water="anchor").stem == "transport_drag"
    assert TransportSettings(task="lift", lift_self_support=0.0,
                             water="buoyant").stem == "transport_lift-full-buoyant"
    assert TransportSettings(task="cradle", water="buoyant").stem == "transport_cradle"


def test_write_csv_keeps_a_drag_in_each_water(tmp_path: Path) -> None:
    path = tmp_path / "transport.csv"
    write_csv(path, _rows("drag", 0))
    write_csv(path, _rows("drag", 1, water="buoyant"))
    write_csv(path, _rows("drag", 2))  # a rerun replaces only the rows of its own water
    frame = pd.read_csv(path)
    assert sorted(zip(frame["water"], frame["episode"], strict=True)) == [
        ("anchor", 2), ("buoyant", 1)]


def test_write_csv_fills_the_water_of_a_file_without_it(tmp_path: Path) -> None:
    path = tmp_path / "transport.csv"
    old = pd.DataFrame([{**dict.fromkeys(LEGACY_COLUMNS[2], 0), "task": task, "episode": k,
                         "self_support": math.nan} for k, task in enumerate(("drag", "cradle"))])
    old.to_csv(path, index=False)
    write_csv(path, _rows("drag", 5, water="buoyant"), run_water="anchor")
    frame = pd.read_csv(path)
    assert list(frame.columns) == list(COLUMNS)
    assert sorted(zip(frame["task"], frame["water"], frame["episode"], strict=True)) == [
        ("cradle", "buoyant", 1), ("drag", "anchor", 0), ("drag", "buoyant", 5)]
    write_csv(path, _rows("drag", 6), run_water="anchor")  # replaces the filled-in anchor drag
    frame = pd.read_csv(path)
    assert sorted(zip(frame["task"], frame["water"], frame["episode"], strict=True)) == [
        ("cradle", "buoyant", 1), ("drag", "anchor", 6), ("drag", "buoyant", 5)]


def test_fill_water_keeps_recorded_values() -> None:
    frame = pd.DataFrame({"task": ["drag", "lift", "cradle"],
                          "water": ["buoyant", math.nan, math.nan]})
    assert fill_water(frame, "anchor")["water"].tolist() == ["buoyant", "anchor", "buoyant"]
    assert fill_water(frame.drop(columns="water"), "buoyant")["water"].tolist() == [
        "buoyant", "buoyant", "buoyant"]


def _rows(task: str, episode: int, self_support: float = math.nan,
          water: str = "anchor") -> pd.DataFrame:
    return pd.DataFrame([{**dict.fromkeys(COLUMNS, 0), "task": task, "episode": episode,
                          "self_support": self_support, "water": water}], columns=list(COLUMNS))


def _stored(path: Path) -> list[tuple[str, int, float]]:
    frame = pd.read_csv(path)
    assert list(frame.columns) == list(COLUMNS)
    return sorted(zip(frame["task"], frame["episode"], frame["self_support"].fillna(-1),
                      strict=True))


def test_write_csv_keeps_other_tasks(tmp_path: Path) -> None:
    path = tmp_path / "transport.csv"
    write_csv(path, _rows("drag", 0))
    write_csv(path, _rows("lift", 0, 0.5))
    write_csv(path, _rows("drag", 1))
    assert _stored(path) == [("drag", 1, -1), ("lift", 0, 0.5)]


def test_write_csv_keeps_both_lift_supports(tmp_path: Path) -> None:
    path = tmp_path / "transport.csv"
    write_csv(path, _rows("drag", 0))
    write_csv(path, _rows("lift", 0, 0.5))
    write_csv(path, _rows("lift", 1, 0.0))
    assert _stored(path) == [("drag", 0, -1), ("lift", 0, 0.5), ("lift", 1, 0.0)]
    write_csv(path, _rows("lift", 2, 0.5))  # a rerun at the default replaces only its rows
    write_csv(path, _rows("drag", 3))
    assert _stored(path) == [("drag", 3, -1), ("lift", 1, 0.0), ("lift", 2, 0.5)]


def test_write_csv_reads_a_file_without_self_support(tmp_path: Path) -> None:
    path = tmp_path / "transport.csv"
    legacy = pd.DataFrame([{**dict.fromkeys(LEGACY_COLUMNS[0], 0), "task": task, "episode": k}
                           for k, task in enumerate(("drag", "lift"))])
    legacy.to_csv(path, index=False)
    write_csv(path, _rows("drag", 5))
    assert _stored(path) == [("drag", 5, -1), ("lift", 1, -1)]
    write_csv(path, _rows("lift", 6, 0.0))  # a lift of unknown load gives way to any new lift
    assert _stored(path) == [("drag", 5, -1), ("lift", 6, 0.0)]


def test_write_csv_keeps_a_file_without_the_cradle_columns(tmp_path: Path) -> None:
    path = tmp_path / "transport.csv"
    old = pd.DataFrame([{**dict.fromkeys(LEGACY_COLUMNS[1], 0), "task": "drag", "episode": 0,
                         "self_support": math.nan}])
    old.to_csv(path, index=False)
    write_csv(path, _rows("cradle", 1))
    frame = pd.read_csv(path)
    assert list(frame.columns) == list(COLUMNS)
    assert frame["task"].tolist() == ["drag", "cradle"]


@pytest.mark.parametrize(("task", "support", "stem"), [
    ("drag", math.nan, "transport_drag"), ("lift", LIFT_SELF_SUPPORT, "transport_lift"),
    ("lift", 0.0, "transport_lift-full"), ("lift", 0.6, "transport_lift-ss60"),
])
def test_output_stem(task: str, support: float, stem: str) -> None:
    assert output_stem(task, support) == stem
    assert TRANSPORT_FRAMES.match(f"{stem}_frames.png")


def copy_run(tiny_run: Any, tmp_path: Path) -> Path:
    """A copy of the tiny run (config, policy, summary) that a test may write ``eval/`` into."""
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    for name in ("config.yaml", "final_model.zip", "summary.json"):
        shutil.copy(tiny_run.run_dir / name, run_dir / name)
    return run_dir


def test_cli_writes_transport_csv(tiny_run: Any, cli: Cli, tmp_path: Path) -> None:
    run_dir = copy_run(tiny_run, tmp_path)
    proc = cli("transport", f"run_dir={quoted(run_dir)}", "task=drag", "episodes=2",
               "bodies=[standard]", timeout=120)
    assert proc.returncode == 0, proc.stderr
    frame = pd.read_csv(run_dir / "eval" / "transport.csv")
    assert list(frame.columns) == list(COLUMNS)
    assert len(frame) == 2 and set(frame["task"]) == {"drag"} and set(frame["body"]) == {"standard"}
    assert set(frame["held"]) <= {0, 1} and set(frame["gamma_success"]) <= {0, 1}
    assert frame["robot_displacement"].dropna().between(0.98, 1.02).all()
    assert "standard:" in proc.stdout and "corr(Γ_U, held)" in proc.stdout
    assert (run_dir / "eval" / "transport_drag.png").exists()
    frames = run_dir / "eval" / "transport_drag_frames.png"
    assert frames.exists() or "warning: cannot render" in proc.stderr
    assert not list((run_dir / "eval").glob(".*tmp"))


def test_cli_bad_task_exits_2(cli: Cli, tmp_path: Path) -> None:
    proc = cli("transport", f"run_dir={quoted(tmp_path)}", "task=fly", timeout=60)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: task='fly'") and "drag, lift" in lines[0]


@pytest.mark.repeat
def test_cli_lift_records_the_self_support(tiny_run: Any, cli: Cli, tmp_path: Path) -> None:
    run_dir = copy_run(tiny_run, tmp_path)
    proc = cli("transport", f"run_dir={quoted(run_dir)}", "task=lift", "episodes=1",
               "bodies=[standard]", "lift_self_support=0.6", timeout=120)
    assert proc.returncode == 0, proc.stderr
    frame = pd.read_csv(run_dir / "eval" / "transport.csv")
    assert list(frame.columns) == list(COLUMNS)
    assert frame["task"].tolist() == ["lift"] and frame["self_support"].tolist() == [0.6]
    assert "self-support 0.6" in proc.stdout
    assert (run_dir / "eval" / "transport_lift-ss60.png").exists()
    frames = run_dir / "eval" / "transport_lift-ss60_frames.png"
    assert frames.exists() or "warning: cannot render" in proc.stderr
    assert not (run_dir / "eval" / "transport_lift_frames.png").exists()


def test_cli_bad_lift_shares_exit_2(cli: Cli, tmp_path: Path) -> None:
    proc = cli("transport", f"run_dir={quoted(tmp_path)}", "task=lift", "lift_self_support=0.8",
               "lift_gravcomp=0.5", timeout=60)
    assert proc.returncode == 2
    assert proc.stderr.strip().startswith("error: lift_self_support + lift_gravcomp = 1.3")


@pytest.mark.repeat
def test_cli_cradle_needs_buoyant_water(tiny_run: Any, cli: Cli, tmp_path: Path) -> None:
    run_dir = copy_run(tiny_run, tmp_path)
    proc = cli("transport", f"run_dir={quoted(run_dir)}", "task=cradle", "episodes=1",
               "bodies=[standard]", timeout=120)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "needs buoyant water" in lines[0] and "water=buoyant" in lines[0]
    assert "this run's is env.water=anchor" in lines[0]
    assert not (run_dir / "eval" / "transport.csv").exists()
    proc = cli("transport", f"run_dir={quoted(run_dir)}", "water=sea", timeout=60)
    assert proc.returncode == 2 and proc.stderr.strip().startswith("error: water='sea'")


@pytest.mark.repeat
def test_cli_cradle_records_the_arm_load(tiny_run: Any, cli: Cli, tmp_path: Path) -> None:
    run_dir = copy_run(tiny_run, tmp_path)
    proc = cli("transport", f"run_dir={quoted(run_dir)}", "task=cradle", "water=buoyant",
               "episodes=1", "bodies=[standard]", "frames=false", timeout=120)
    assert proc.returncode == 0, proc.stderr
    frame = pd.read_csv(run_dir / "eval" / "transport.csv")
    assert frame["task"].tolist() == ["cradle"]
    # negative down to −reserve: a person pushed under carries more than their weight (the
    # share is a ratio of float sums: the bound holds to rounding, 1e-12)
    assert -WaterParams().reserve - 1e-12 <= frame["arm_share"].iloc[0] <= 1.0
    assert 0.0 <= frame["torque_share"].iloc[0] <= 1.0 + 1e-6


@pytest.mark.repeat
def test_cli_takes_a_shipped_policy_by_name(cli: Cli) -> None:
    proc = cli("transport", "run_dir=nonesuch", timeout=60)
    assert proc.returncode == 2
    line = proc.stderr.strip()
    assert line.startswith("error: policy='nonesuch'") and "horizontal-paper-wl-seed2" in line
    # resolved to the shipped horizontal run (buoyant), refused before anything is written
    proc = cli("transport", "run_dir=horizontal-paper-wl-seed2", "task=cradle", "water=anchor",
               timeout=120)
    assert proc.returncode == 2
    assert "water=anchor was given" in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1
