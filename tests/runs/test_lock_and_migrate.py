"""The run lock, finding runs by config, and the migration of the old layout."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from wam.runs.__main__ import main as runs_main
from wam.runs.folders import find_run, matching_runs, read_config, run_folders
from wam.runs.identity import run_name
from wam.runs.lock import RunBusyError, run_lock
from wam.runs.migrate import migrate

REPO = Path(__file__).resolve().parents[2]
PUBLISHED = REPO / "reports" / "runs"


def test_a_held_lock_refuses_a_second_holder(tmp_path: Path) -> None:
    with run_lock(tmp_path):
        with pytest.raises(RunBusyError, match=r"in use by another process \(pid \d+\)"):
            with run_lock(tmp_path):
                pass
    with run_lock(tmp_path):  # released
        pass


def test_a_lock_of_a_killed_process_is_free(tmp_path: Path) -> None:
    code = ("import os, sys; from pathlib import Path; from wam.runs.lock import run_lock\n"
            f"with run_lock(Path({str(tmp_path)!r})): os._exit(9)\n")
    assert subprocess.run([sys.executable, "-c", code], cwd=REPO).returncode == 9
    with run_lock(tmp_path):
        pass


def _old_layout(root: Path) -> list[Path]:
    """Config and summary of three committed runs, copied into the old folder layout, plus a
    second config filed in the same old folder (the 24-episode run seed 1)."""
    made = []
    for exp, obs, seed in (("ablation", "wl", 0), ("ablation", "wl", 1), ("wide", "w", 0)):
        src = next(matching_runs(PUBLISHED, {"experiment": exp, "obs.name": obs,
                                             "seed": seed}))
        dest = root / exp / f"upright-standard-{obs}-sigma0.0" / f"seed={seed}"
        dest.mkdir(parents=True)
        text = "".join(line + "\n" for line in (src / "config.yaml").read_text().splitlines()
                       if not line.startswith("#"))
        (dest / "config.yaml").write_text(text)
        shutil.copy2(src / "summary.json", dest / "summary.json")
        made.append(dest)
    other = made[1] / "config.yaml"
    other.write_text(other.read_text().replace("episodes: 2000", "episodes: 24"))
    return made


def test_migration_moves_old_runs_into_their_configs_folders(tmp_path: Path) -> None:
    _old_layout(tmp_path)
    result = migrate(tmp_path)
    assert not result.problems and len(result.moved) == 3
    runs = run_folders(tmp_path)
    assert len(runs) == 3 and len({r.parent for r in runs}) == 3  # seed 1 is another config
    for run in runs:
        assert run.parent.name == run_name(read_config(run))
        assert run.parent.parent.parent == tmp_path
        assert (run / "config.yaml").read_text().startswith("# run ")
        assert "trained with: python -m wam.run" in (run / "config.yaml").read_text()
    assert sorted(p.name for p in (tmp_path / "ablation").iterdir()) == sorted(
        {r.parent.name for r in runs if "ablation" in r.parts})
    before = {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()}
    again = migrate(tmp_path)
    assert (again.moved, again.problems, len(again.in_place)) == ([], [], 3)
    assert {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()} == before


def test_migration_leaves_a_taken_target_and_a_busy_run(tmp_path: Path) -> None:
    made = _old_layout(tmp_path)
    target = made[0].parent.parent / run_name(read_config(made[0])) / made[0].name
    target.mkdir(parents=True)
    with run_lock(made[2]):
        result = migrate(tmp_path)
    assert len(result.moved) == 1 and len(result.problems) == 2
    assert made[0].is_dir() and made[2].is_dir()
    assert any("exists already" in p for p in result.problems)
    assert any("in use by another process" in p for p in result.problems)


def test_migrate_cli(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    _old_layout(tmp_path)
    assert runs_main(["migrate", str(tmp_path), "--dry-run"]) == 0
    assert "3 would move" in capsys.readouterr().out
    assert len(run_folders(tmp_path)) == 3 and migrate(tmp_path, dry_run=True).moved
    assert runs_main(["migrate", str(tmp_path)]) == 0
    assert capsys.readouterr().out.splitlines()[-1] == "3 moved, 0 in place already, 0 not moved"
    with pytest.raises(SystemExit) as exit_info:
        runs_main(["migrate", str(tmp_path / "nope")])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "error: argument path: " in err and "is not a folder" in err


def test_find_run_by_config() -> None:
    run = find_run(PUBLISHED, {"experiment": "wide", "obs.name": "wl", "seed": 0})
    assert json.loads((run / "summary.json").read_text())["obs"] == "wl"
    assert read_config(run)["domain"]["name"] == "wide"
    with pytest.raises(LookupError, match=r"^5 complete runs with experiment=ablation"):
        find_run(PUBLISHED, {"experiment": "ablation", "obs.name": "wl"})
    with pytest.raises(LookupError, match=r"^0 complete runs"):
        find_run(PUBLISHED, {"experiment": "nope"})
