"""Shared fixtures: running ``python -m wam.<module>`` in a subprocess and a tiny trained run."""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

import pytest
from hypothesis import settings as _hypothesis_settings

# The suite draws the same hypothesis examples on every run and machine (derandomize), so CI
# answers for the code, not for a lucky draw; run `pytest --hypothesis-profile=explore` to
# search new examples.
_hypothesis_settings.register_profile("ci", derandomize=True)
_hypothesis_settings.register_profile("explore", derandomize=False)
_hypothesis_settings.load_profile("ci")

REPO_ROOT = Path(__file__).resolve().parents[1]
TOOLS = REPO_ROOT / "tools"

# ``train=smoke`` (32 episodes) with the smallest useful PPO settings: 2 lock-step envs, one
# 10-step episode per env per rollout, so 2 episodes per update.
TINY_ARGS = (
    "train=smoke",
    "algo.n_envs=2",
    "algo.n_steps=10",
    "algo.batch_size=20",
    "algo.n_epochs=2",
    "algo.vec_env=dummy",
    "train.final_eval_episodes=4",
)
TINY_RUN_PREFIX = "upright-standard-wl-sigma0.0-"
"""The readable part of the tiny run's config folder (the rest is the config's hash)."""

Cli = Callable[..., subprocess.CompletedProcess]


def load_tool(name: str) -> ModuleType:
    """``tools/<name>.py`` imported as a module (the tools are scripts, not a package)."""
    spec = importlib.util.spec_from_file_location(f"wam_tool_{name}", TOOLS / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def subprocess_env() -> dict[str, str]:
    """The environment of the subprocesses: headless MuJoCo, Hydra's compact errors."""
    env = dict(os.environ)
    env["MUJOCO_GL"] = "egl"
    env["PYTHONHASHSEED"] = "0"
    env.pop("HYDRA_FULL_ERROR", None)
    return env


def wam_command(module: str, *args: str) -> list[str]:
    """The command line of ``python -m wam.<module> args...``."""
    return [sys.executable, "-m", f"wam.{module}", *args]


def run_cli(module: str, *args: str, timeout: float = 300,
            input: str | None = None) -> subprocess.CompletedProcess:
    """Run ``python -m wam.<module>`` from the repository root and capture its output
    (``input``: the text fed to its stdin)."""
    return subprocess.run(wam_command(module, *args), cwd=REPO_ROOT, env=subprocess_env(),
                          capture_output=True, text=True, timeout=timeout, input=input)


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Keep each test module's shared fixtures on one xdist worker.

    A test that asks for a module- or session-scoped fixture defined in its own module (say the
    trained runs of ``tests/deploy/test_deploy.py``) joins that module's ``xdist_group``, so
    ``-n 2 --dist loadgroup`` (the nox ``tests`` session) builds the fixture once rather than
    once per worker. Without ``--dist loadgroup`` the marks change nothing.
    """
    for item in items:
        module = item.nodeid.split("::")[0]
        info = getattr(item, "_fixtureinfo", None)
        if info is None:
            continue
        for name in info.names_closure:
            defs = info.name2fixturedefs.get(name) or ()
            if any(d.scope in ("module", "session") and d.baseid == module for d in defs):
                item.add_marker(pytest.mark.xdist_group(module))
                break


@pytest.fixture(scope="session")
def cli() -> Cli:
    """``cli(module, *args, timeout=...)`` runs ``python -m wam.<module>`` in a subprocess."""
    return run_cli


@dataclass(frozen=True)
class TinyRun:
    """A complete tiny training run: its runs_root, run directory and the training output."""

    runs_root: Path
    run_dir: Path
    args: tuple[str, ...]
    stdout: str
    stderr: str


def train_tiny(runs_root: Path, *extra: str) -> TinyRun:
    """Train the tiny run below ``runs_root`` (``extra`` overrides are appended)."""
    args = (f"runs_root={runs_root}", *TINY_ARGS, *extra)
    proc = run_cli("run", *args)
    assert proc.returncode == 0, proc.stderr
    return TinyRun(runs_root, printed_run_dir(proc.stdout), args, proc.stdout, proc.stderr)


def printed_run_dir(stdout: str) -> Path:
    """The run folder ``wam.run`` named in its last ``done:`` / ``skipped:`` line."""
    for line in reversed(stdout.splitlines()):
        for start in ("done: ", "complete already, skipped: "):
            if line.startswith(start):
                return Path(line.removeprefix(start).split("  ")[0])
    raise AssertionError(f"no run folder in the output: {stdout!r}")


@pytest.fixture(scope="session")
def tiny_run(tmp_path_factory: pytest.TempPathFactory) -> TinyRun:
    """The tiny run (seed 0), trained once per test session. Treat it as read-only."""
    return train_tiny(tmp_path_factory.mktemp("tiny_runs"))


@pytest.fixture(scope="session")
def tiny_args() -> tuple[str, ...]:
    """The overrides of a tiny training run (without ``runs_root``)."""
    return TINY_ARGS


@pytest.fixture(scope="session")
def train_run() -> Callable[..., TinyRun]:
    """``train_run(runs_root, *overrides)`` trains a tiny run and returns it."""
    return train_tiny


@pytest.fixture(scope="session")
def wam_cmd() -> Callable[..., list[str]]:
    """``wam_cmd(module, *args)``: the command line of ``python -m wam.<module>``."""
    return wam_command


@pytest.fixture(scope="session")
def wam_env() -> dict[str, str]:
    """The environment for ``python -m wam.<module>`` subprocesses."""
    return subprocess_env()


@pytest.fixture(scope="session")
def repo_root() -> Path:
    """The repository root (the working directory of every subprocess)."""
    return REPO_ROOT
