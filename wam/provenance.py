"""Where a result came from: git commit, machine, package versions, the evaluation calls that
wrote a run's ``eval/`` folder (files: ``wam.files``)."""

from __future__ import annotations

import json
import os
import platform
import re
import subprocess
from importlib import metadata
from pathlib import Path
from typing import Any

PACKAGES = ("wam", "numpy", "scipy", "mujoco", "gymnasium", "stable-baselines3", "sb3-contrib",
            "torch", "hydra-core", "pandas", "matplotlib")
CONSTRAINTS = Path(__file__).resolve().parent.parent / "constraints.txt"
"""The pinned versions of a checkout (``pip install -c constraints.txt``; not in a wheel)."""


def _normalised(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def pinned_versions(path: Path = CONSTRAINTS) -> dict[str, str]:
    """Package (normalised name) → version of every ``name==version`` line of a pip
    constraints file; ``{}`` when there is no such file.

    Raises:
        ValueError: a line that is not ``name==version`` (naming it and its number).
    """
    if not path.is_file():
        return {}
    out = {}
    for number, line in enumerate(path.read_text().splitlines(), 1):
        line = line.split("#")[0].strip()
        if not line:
            continue
        match = re.fullmatch(r"([A-Za-z0-9][A-Za-z0-9_.-]*)\s*==\s*([^\s;]+)", line)
        if match is None:
            raise ValueError(f"{path.name}:{number}: {line!r} is not allowed; allowed: "
                             "name==version")
        out[_normalised(match.group(1))] = match.group(2)
    return out


def off_pins(recorded: dict[str, str], pinned: dict[str, str]) -> dict[str, tuple[str, str]]:
    """The packages of ``PACKAGES`` (``wam`` aside) that a run's recorded ``versions`` do not
    have at the pinned version (a local label such as torch's ``+cpu`` aside; an unpinned
    package is not compared): name → (recorded, or ``not recorded``, and the pin)."""
    out = {}
    for name in PACKAGES[1:]:
        pin = pinned.get(_normalised(name))
        version = str(recorded.get(name, "not recorded"))
        if pin is not None and version.split("+")[0] != pin:
            out[name] = (version, pin)
    return out


OUTPUT_DIRS = ("reports",)
"""Tracked folders the pipeline writes its results into: uncommitted changes there do not make
a checkout ``+dirty`` (the chain rewrites ``reports/runs`` while it trains, from the same code)."""


def git_commit(root: Path | None = None) -> str:
    """The checkout's commit, ``+dirty`` when it has uncommitted changes outside
    ``OUTPUT_DIRS`` (to the code, configs or docs that made a number), or ``unknown``.

    Args:
        root: the checkout (default: the one this package is in).
    """
    root = root or Path(__file__).resolve().parent.parent
    outside = [".", *(f":(exclude){d}" for d in OUTPUT_DIRS)]
    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=root, check=True,
                                capture_output=True, text=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no", "--",
                                *outside], cwd=root, check=True, capture_output=True,
                               text=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return commit + ("+dirty" if dirty.strip() else "")


def machine() -> str:
    """A one-line description of this machine."""
    cores, python = os.cpu_count(), platform.python_version()
    return f"{platform.node()} {platform.machine()} {cores} cores, Python {python}"


SIMD_FLAGS = ("sse2", "sse4_2", "avx", "avx2", "fma", "avx512f", "avx512bw", "avx512vl",
              "avx512_vnni", "amx_tile", "neon", "asimd", "sve")
"""The instruction-set extensions that change which kernels numpy, MuJoCo and torch run (and so
the last bits of a sum): recorded when the CPU has them."""


def _cpuinfo() -> tuple[str, set[str]]:
    """The CPU model name and feature flags from ``/proc/cpuinfo`` (Linux; empty elsewhere)."""
    model, flags = "", set[str]()
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        return model, flags
    for line in text.splitlines():
        key, _, value = line.partition(":")
        key = key.strip().lower()
        if key in ("model name", "hardware", "cpu model") and not model:
            model = value.strip()
        elif key in ("flags", "features") and not flags:
            flags = set(value.split())
    return model, flags


def cpu() -> dict[str, str]:
    """The CPU a run's numbers were computed on: model, architecture, the SIMD extensions it
    has (``SIMD_FLAGS``) and the kernels torch dispatches to (``torch`` capability), so that two
    runs that differ in the last bits can be told apart by their machines, and the kernel pins
    in effect (``wam.KERNEL_PINS``: ``name=value`` each, or ``none``)."""
    from wam import KERNEL_PINS

    model, flags = _cpuinfo()
    pins = [f"{key}={os.environ[key]}" for key in KERNEL_PINS if key in os.environ]
    out = {"model": model or platform.processor() or "unknown", "arch": platform.machine(),
           "simd": " ".join(f for f in SIMD_FLAGS if f in flags) or "unknown",
           "kernel_pins": " ".join(pins) or "none"}
    try:
        import torch

        out["torch_capability"] = str(torch.backends.cpu.get_cpu_capability())
    except (ImportError, AttributeError):
        pass
    return out


def versions() -> dict[str, str]:
    """Installed versions of the packages that decide the numbers."""
    out = {}
    for name in PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def eval_calls(eval_dir: Path) -> list[dict[str, Any]]:
    """The evaluation calls recorded in ``<eval_dir>/meta.json``, oldest first.

    ``meta.json``'s top-level fields describe the latest call (what readers have always used);
    ``calls`` lists every call that wrote into the folder, so a run evaluated in several
    calls (the grid, then the Table II conditions) keeps every command, commit and wall time.
    A file from before ``calls`` existed is one call; none or an unreadable file, no call.

    Args:
        eval_dir: a run's ``eval/`` folder.

    Returns:
        The calls (each with ``command``, ``protocols``, ``git_commit``, ``machine``,
        ``wall_time_s``, ...).
    """
    try:
        meta = json.loads((eval_dir / "meta.json").read_text())
    except (OSError, ValueError):
        return []
    if not isinstance(meta, dict):
        return []
    calls = meta.get("calls")
    if isinstance(calls, list):
        return [c for c in calls if isinstance(c, dict)]
    return [{k: v for k, v in meta.items() if k != "calls"}]
