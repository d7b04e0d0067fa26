"""Move runs of the old layout into the folders their configs name (idempotent).

Old layout: ``<experiment>/<scenario>-<body>-<obs>-sigma<σ>/seed=<n>/`` (before issue #12 §2);
new: ``<experiment>/<run_name>/seed=<n>/`` with ``run_name`` from ``wam.runs.identity``,
computed from each run's own ``config.yaml``. A run already in its folder is left alone, so
running the migration twice changes nothing the second time; the header naming the identity
is added to a ``config.yaml`` that lacks it (comments only: the YAML is unchanged). A run whose
target folder exists already, or whose lock another process holds, is reported and not moved.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

from wam.files import atomic_write_text

from .folders import read_config, run_folders
from .identity import CONFIG_FILE, header, run_name
from .lock import LOCK_FILE, RunBusyError, run_lock

HEADER_START = "# run "


@dataclass
class Migration:
    """What ``migrate`` did: ``moved`` (old, new) pairs, runs ``in_place``, ``problems``."""

    moved: list[tuple[Path, Path]] = field(default_factory=list)
    in_place: list[Path] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)


def add_header(run_dir: Path) -> bool:
    """Prepend the identity header to a run's ``config.yaml`` unless it has one; True if added."""
    path = run_dir / CONFIG_FILE
    text = path.read_text(encoding="utf-8")
    if text.startswith(HEADER_START):
        return False
    summary = run_dir / "summary.json"
    command = json.loads(summary.read_text()).get("command") if summary.is_file() else None
    note = f"# migrated from the old layout; trained with: {command or 'unknown'}\n"
    atomic_write_text(path, header(read_config(run_dir)) + note + text)
    return True


def migrate(root: str | Path, dry_run: bool = False) -> Migration:
    """Move every run below ``root`` (any depth) into ``<experiment folder>/<run_name>/seed=<n>``.

    Args:
        root: a folder of runs in the old layout, the new one or both.
        dry_run: only report what would move.

    Returns:
        The moves, the runs already in place and the problems.
    """
    out = Migration()
    for run in run_folders(root):
        try:
            name = run_name(read_config(run))
        except Exception as err:  # noqa: BLE001 - a run we cannot read is reported, not moved
            out.problems.append(f"{run}: cannot compute its identity ({err})".splitlines()[0])
            continue
        target = run.parent.parent / name / run.name
        if run == target:
            if not dry_run:
                add_header(run)
            out.in_place.append(run)
            continue
        if target.exists():
            out.problems.append(f"{run}: {target} exists already; not moved")
            continue
        if dry_run:
            out.moved.append((run, target))
            continue
        try:
            with run_lock(run):
                target.parent.mkdir(parents=True, exist_ok=True)
                run.rename(target)
        except RunBusyError as err:
            out.problems.append(str(err))
            continue
        (target / LOCK_FILE).unlink(missing_ok=True)
        add_header(target)
        out.moved.append((run, target))
        if not any(run.parent.iterdir()):
            run.parent.rmdir()
    return out
