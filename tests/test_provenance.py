"""``wam.provenance.git_commit``: the commit that made a number, dirty only for code changes."""

from __future__ import annotations

import subprocess
from pathlib import Path

from wam.provenance import OUTPUT_DIRS, git_commit


def _git(root: Path, *args: str) -> str:
    return subprocess.run(["git", *args], cwd=root, check=True, capture_output=True,
                          text=True).stdout.strip()


def test_changed_outputs_keep_the_commit_clean_changed_code_does_not(tmp_path: Path) -> None:
    _git(tmp_path, "init", "-q")
    (tmp_path / "code.py").write_text("x = 1\n")
    (tmp_path / OUTPUT_DIRS[0]).mkdir()
    (tmp_path / OUTPUT_DIRS[0] / "table.csv").write_text("a\n1\n")
    _git(tmp_path, "add", ".")
    _git(tmp_path, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "one")
    head = _git(tmp_path, "rev-parse", "--short", "HEAD")
    assert git_commit(tmp_path) == head
    (tmp_path / OUTPUT_DIRS[0] / "table.csv").write_text("a\n2\n")   # a result rewritten
    (tmp_path / "untracked.txt").write_text("scratch\n")
    assert git_commit(tmp_path) == head
    (tmp_path / "code.py").write_text("x = 2\n")                      # the code changed
    assert git_commit(tmp_path) == head + "+dirty"


def test_outside_a_checkout_the_commit_is_unknown(tmp_path: Path) -> None:
    assert git_commit(tmp_path) == "unknown"
