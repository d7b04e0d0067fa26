"""Automation: tests, lint, benchmarks, the report and the full reproduction.

Every session installs the CPU build of torch first (a bare ``torch`` requirement would pull a
multi-GB CUDA build), then the project with its ``dev`` extra.
"""

from __future__ import annotations

import os

import nox

nox.options.sessions = ["tests"]
nox.options.default_venv_backend = "venv"
nox.options.reuse_existing_virtualenvs = True
nox.options.download_python = "never"

TORCH = "torch==2.13.0"
CONSTRAINED = ("-c", "constraints.txt")
ENV = {"MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl"), "PYTHONHASHSEED": "0"}


def _install(session: nox.Session) -> None:
    """Install CPU torch, then the project, its development tools and the slurm launcher, at
    the versions the published results were made with (``constraints.txt``)."""
    session.install(TORCH, *CONSTRAINED)
    session.install("-e", ".[dev,slurm]", *CONSTRAINED)


@nox.session
def tests(session: nox.Session) -> None:
    """The default test suite (fast tests; slow ones are in the ``slow`` session), on two
    worker processes (pytest-xdist: the machine's two cores). ``--dist loadgroup`` keeps the
    tests that share a module's trained runs on one worker (``tests/conftest.py`` groups them),
    so those runs are trained once, not once per worker."""
    _install(session)
    session.run("pytest", "-q", "-p", "no:cacheprovider", "-n", "2", "--dist", "loadgroup",
                *session.posargs, env=ENV)


@nox.session
def slow(session: nox.Session) -> None:
    """Long end-to-end tests (resume after signals, full evaluation protocols, sweeps through
    optuna and submitit) and the repeats, on two workers as ``tests``."""
    _install(session)
    session.run("pytest", "-q", "-p", "no:cacheprovider", "-m", "slow or repeat", "-n", "2",
                "--dist", "loadgroup", *session.posargs, env=ENV)


@nox.session
def repeats(session: nox.Session) -> None:
    """The end-to-end paths the default suite covers once, run again for the other scenes, CLI
    commands and options (``pytest -m repeat``). CI runs it after ``tests``, so keeping the
    default suite short drops no assertion from CI."""
    _install(session)
    session.run("pytest", "-q", "-p", "no:cacheprovider", "-m", "repeat", "-n", "2", "--dist",
                "loadgroup", *session.posargs, env=ENV)


@nox.session
def lint(session: nox.Session) -> None:
    """Static checks with ruff."""
    session.install("ruff>=0.5")
    session.run("ruff", "check", "wam", "hydra_plugins", "tests", "benchmarks", "noxfile.py")


@nox.session
def typecheck(session: nox.Session) -> None:
    """Static types with mypy on ``wam/`` (settings in pyproject.toml's ``[tool.mypy]``)."""
    _install(session)
    session.run("mypy", *session.posargs)


@nox.session
def bench(session: nox.Session) -> None:
    """Speed figures (printed, never asserted): topology (numpy and numba), env step, policy,
    deploy, ONNX, and the chain with one and two processes at a time."""
    _install(session)
    session.install("numba>=0.59")
    for script in sorted(os.listdir("benchmarks")):
        if script.startswith("bench_") and script.endswith(".py"):
            session.run("python", f"benchmarks/{script}", env=ENV)


@nox.session
def report(session: nox.Session) -> None:
    """Regenerate reports/ (figures, tables, results.json, README) from the committed runs in
    reports/runs; ``-- --runs DIR`` makes DIR's report in DIR/report, evaluating what its
    figures lack (``python -m wam.report --help``: ``--budget quick``, ``--no-evaluate``)."""
    _install(session)
    args = session.posargs or ["--runs", "reports/runs", "--out", "reports"]
    session.run("python", "-m", "wam.report", *args, env=ENV)


@nox.session
def reproduce(session: nox.Session) -> None:
    """The whole chain from scratch: training sweep, evaluations, report, with stage timings.
    ``nox -s reproduce -- --preset smoke`` runs it on a tiny budget in a scratch folder."""
    _install(session)
    session.run("python", "-m", "wam.reproduce", *session.posargs, env=ENV)


@nox.session
def check_tables(session: nox.Session) -> None:
    """CI reproduction: re-evaluate the committed policies and compare with reports/results.json,
    then run the smoke chain end to end."""
    _install(session)
    session.run("python", "-m", "wam.reproduce", "--check", env=ENV)
    session.run("python", "-m", "wam.reproduce", "--preset", "smoke", env=ENV)
