"""Set up wam on a fresh machine and run it: the README's two Quickstart commands.

    python3 tools/start.py [OVERRIDES...]   # set up .venv, then python -m wam.run OVERRIDES
    python3 tools/start.py tests [ARGS...]  # set up .venv, then the CI test session (nox -s tests)

Needs only Python >= 3.11 (standard library). Setting up creates ``.venv`` in the checkout,
installs the CPU build of torch first (``TORCH``: a bare ``torch`` requirement pulls a
multi-GB CUDA build) and then the project with its ``EXTRAS``, both constrained to the versions
of ``constraints.txt`` (those the published results were made with); it is skipped when
``.venv`` already holds an install of the same ``pyproject.toml`` and ``constraints.txt`` (a
stamp file records their hash).
``tests`` runs the noxfile's ``tests`` session in that venv (``nox --no-venv --no-install``:
the same pytest command and environment as CI's ``python3 -m nox -s tests``, without
building a second venv). ``MUJOCO_GL`` defaults to ``egl`` (offscreen rendering).
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
import venv
from collections.abc import Sequence
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
VENV = ROOT / ".venv"
TORCH = "torch==2.13.0"
EXTRAS = "dev,slurm"
CONSTRAINTS = ROOT / "constraints.txt"
"""The versions the published results were made with (every install is constrained to them)."""
STAMP = VENV / ".wam-setup"


def venv_python() -> Path:
    """The interpreter of ``.venv``."""
    return VENV / ("Scripts/python.exe" if os.name == "nt" else "bin/python")


def setup_key() -> str:
    """What an install depends on: the torch pin, the extras, ``pyproject.toml`` and
    ``constraints.txt``."""
    digest = hashlib.sha256((ROOT / "pyproject.toml").read_bytes()
                            + CONSTRAINTS.read_bytes()).hexdigest()
    return f"{TORCH} [{EXTRAS}] {digest}"


def setup() -> Path:
    """Create and fill ``.venv`` unless it is current; returns its interpreter."""
    if sys.version_info < (3, 11):  # noqa: UP036 (this script may run on an older python3)
        sys.exit(f"error: python={sys.version.split()[0]} is too old; allowed: >= 3.11")
    python = venv_python()
    if STAMP.is_file() and STAMP.read_text().strip() == setup_key() and python.exists():
        return python
    if not python.exists():
        print(f"start: creating {VENV}", flush=True)
        venv.EnvBuilder(with_pip=True).create(VENV)
    pip = [str(python), "-m", "pip", "install", "--quiet", "--disable-pip-version-check",
           "-c", str(CONSTRAINTS)]
    print(f"start: installing {TORCH} (CPU), then wam[{EXTRAS}]", flush=True)
    subprocess.run([*pip, TORCH], check=True)
    subprocess.run([*pip, "-e", f".[{EXTRAS}]"], check=True, cwd=ROOT)
    STAMP.write_text(setup_key() + "\n")
    return python


def child_env(python: Path) -> dict[str, str]:
    """The environment of the commands run in the venv (its bin first on PATH)."""
    env = dict(os.environ)
    env.setdefault("MUJOCO_GL", "egl")
    env["PATH"] = os.pathsep.join([str(python.parent), env.get("PATH", "")])
    env["VIRTUAL_ENV"] = str(VENV)
    return env


def command(python: Path, args: Sequence[str]) -> list[str]:
    """The command line for ``args``: ``tests ...`` or training overrides."""
    if args[:1] == ["tests"]:
        return [str(python), "-m", "nox", "--no-venv", "--no-install", "-s", "tests",
                *(["--", *args[1:]] if args[1:] else [])]
    return [str(python), "-m", "wam.run", *args]


def main(argv: Sequence[str] | None = None) -> int:
    """Set up, then run the job; returns its exit code."""
    args = list(sys.argv[1:] if argv is None else argv)
    python = setup()
    return subprocess.run(command(python, args), cwd=ROOT, env=child_env(python)).returncode


if __name__ == "__main__":
    sys.exit(main())
