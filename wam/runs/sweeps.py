"""The jobs of a sweep file: what ``python -m wam.run --config-dir sweeps --config-name NAME -m``
launches, one override list per job, so a chain (``wam.reproduce``) can start each job as its
own process and get the same runs."""

from __future__ import annotations

from pathlib import Path

import yaml

from hydra_plugins.wam_range_sweeper.range_sweeper import sweep_jobs

SWEEPS = Path(__file__).resolve().parents[2] / "sweeps"
"""The sweep files (``sweeps/<name>.yaml``)."""


def sweep_file_jobs(name: str, arguments: list[str], folder: Path = SWEEPS) -> list[list[str]]:
    """The overrides of every job of ``<folder>/<name>.yaml`` run with ``arguments``, in launch
    order (the range sweeper's own expansion of the file's ``hydra.sweeper.params``).

    Args:
        name: the sweep's config name.
        arguments: command-line overrides (one replaces a swept key).
        folder: where the sweep files are.

    Returns:
        One list of ``key=value`` overrides per job.

    Raises:
        FileNotFoundError: no such sweep file.
    """
    sweep = yaml.safe_load((folder / f"{name}.yaml").read_text()) or {}
    params = ((sweep.get("hydra") or {}).get("sweeper") or {}).get("params") or {}
    return sweep_jobs({str(k): str(v) for k, v in params.items()}, arguments)
