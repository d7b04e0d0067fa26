"""The Quickstart bootstrap ``tools/start.py`` (standard library only)."""

from __future__ import annotations

import ast
import re
import sys
from pathlib import Path
from types import ModuleType

import pytest
from conftest import load_tool

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def start() -> ModuleType:
    return load_tool("start")


def test_start_uses_the_standard_library_only() -> None:
    """It runs before anything is installed: every import is from the standard library."""
    tree = ast.parse((REPO / "tools" / "start.py").read_text())
    names = {a.name.split(".")[0] for node in ast.walk(tree) if isinstance(node, ast.Import)
             for a in node.names}
    names |= {node.module.split(".")[0] for node in ast.walk(tree)
              if isinstance(node, ast.ImportFrom) and node.module}
    assert names <= set(sys.stdlib_module_names) | {"__future__"}


def test_commands(start: ModuleType) -> None:
    py = Path("/v/bin/python")
    assert start.command(py, []) == [str(py), "-m", "wam.run"]
    assert start.command(py, ["seed=3"]) == [str(py), "-m", "wam.run", "seed=3"]
    assert start.command(py, ["tests"]) == [str(py), "-m", "nox", "--no-venv", "--no-install",
                                            "-s", "tests"]
    assert start.command(py, ["tests", "-k", "onnx"])[-3:] == ["--", "-k", "onnx"]
    env = start.child_env(py)
    assert env["PATH"].split(":")[0] == "/v/bin" and "MUJOCO_GL" in env


def test_start_installs_what_the_nox_sessions_install(start: ModuleType) -> None:
    """Same torch pin and extras as the noxfile, so ``start.py tests`` runs CI's session in
    an environment CI would build."""
    noxfile = (REPO / "noxfile.py").read_text()
    assert re.search(r'TORCH = "([^"]+)"', noxfile).group(1) == start.TORCH
    assert f'".[{start.EXTRAS}]"' in noxfile
    # both constrain to the published results' versions, torch and the project alike
    assert start.CONSTRAINTS == REPO / "constraints.txt"
    assert 'CONSTRAINED = ("-c", "constraints.txt")' in noxfile
    assert "session.install(TORCH, *CONSTRAINED)" in noxfile
    assert f'session.install("-e", ".[{start.EXTRAS}]", *CONSTRAINED)' in noxfile


def test_setup_is_skipped_when_the_stamp_matches(start: ModuleType, tmp_path: Path,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    venv = tmp_path / ".venv"
    (venv / "bin").mkdir(parents=True)
    (venv / "bin" / "python").write_text("")
    monkeypatch.setattr(start, "VENV", venv)
    monkeypatch.setattr(start, "STAMP", venv / ".wam-setup")
    calls: list[list[str]] = []
    monkeypatch.setattr(start.subprocess, "run", lambda cmd, **kw: calls.append(cmd))
    (venv / ".wam-setup").write_text(start.setup_key() + "\n")
    assert start.setup() == venv / "bin" / "python" and calls == []
    (venv / ".wam-setup").write_text("torch==0 [x] old\n")
    start.setup()
    assert [c[-1] for c in calls] == [start.TORCH, f".[{start.EXTRAS}]"]
    assert all(["-c", str(start.CONSTRAINTS)] == c[c.index("-c"):c.index("-c") + 2]
               for c in calls)
    assert (venv / ".wam-setup").read_text().strip() == start.setup_key()


def test_setup_key_follows_the_constraints(start: ModuleType, tmp_path: Path,
                                           monkeypatch: pytest.MonkeyPatch) -> None:
    """A venv installed under other pins is reinstalled: the key hashes constraints.txt."""
    pins = tmp_path / "constraints.txt"
    pins.write_text("mujoco==4.0.1\n")
    monkeypatch.setattr(start, "CONSTRAINTS", pins)
    before = start.setup_key()
    pins.write_text("mujoco==4.2.0\n")
    assert start.setup_key() != before
