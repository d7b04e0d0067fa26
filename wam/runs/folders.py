"""Finding run folders by what they are (their config), never by their folder names."""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import yaml

from .identity import CONFIG_FILE, lookup, normalised

_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
"""libyaml's safe loader where PyYAML was built with it (about ten times faster: the chain and the
report read every run's config), else the pure-Python one; both build the same plain data."""

SKIPPED_PARTS = (".sweeps", "checkpoints", "eval", "tb")
"""Folders below which no run lives (Hydra's sweep bookkeeping, a run's own subfolders)."""


def run_folders(root: str | Path) -> list[Path]:
    """Every run folder (a folder with ``config.yaml``) at ``root`` or at any depth below it.

    Args:
        root: a runs root, an experiment's folder, a config folder or a run folder.

    Returns:
        The run folders, sorted.
    """
    root = Path(root)
    found = [p.parent for p in root.rglob(CONFIG_FILE) if p.is_file()]
    return sorted(p for p in found
                  if not any(part in SKIPPED_PARTS for part in p.relative_to(root).parts))


def load_yaml(text: str) -> Any:
    """``text`` parsed as YAML by the safe loader (plain data only; ``yaml.YAMLError`` if bad).

    Args:
        text: a YAML document.

    Returns:
        Its mappings, lists and scalars, as ``yaml.safe_load`` gives them.
    """
    return yaml.load(text, Loader=_LOADER)  # a safe loader: plain data only


def read_config(run_dir: Path) -> dict[str, Any]:
    """A run's ``config.yaml`` as plain data (``ValueError``: unreadable, one line)."""
    try:
        data = load_yaml((run_dir / CONFIG_FILE).read_text(encoding="utf-8")) or {}
    except (OSError, yaml.YAMLError) as err:
        raise ValueError(f"{run_dir / CONFIG_FILE}: unreadable ({err})") from None
    if not isinstance(data, dict):
        raise ValueError(f"{run_dir / CONFIG_FILE}: not a mapping")
    return data


def matching_runs(root: str | Path, where: Mapping[str, Any]) -> Iterator[Path]:
    """The complete runs below ``root`` whose config has every ``dotted.key: value`` of ``where``
    (keys read from the config with the legacy defaults filled in, e.g. ``domain.name``)."""
    for run in run_folders(root):
        if not (run / "summary.json").is_file():
            continue
        tree = read_config(run)
        if any(lookup(tree, k) is None for k in where):  # an old config: legacy values
            tree = normalised(tree)
        if all(lookup(tree, k) == v for k, v in where.items()):
            yield run


def find_run(root: str | Path, where: Mapping[str, Any]) -> Path:
    """The one complete run below ``root`` that ``matching_runs`` finds.

    Raises:
        LookupError: none, or more than one (one line naming ``where`` and the candidates).
    """
    found = list(matching_runs(root, where))
    if len(found) != 1:
        what = ", ".join(f"{k}={v}" for k, v in where.items())
        raise LookupError(f"{len(found)} complete runs with {what} below {root}"
                          + (f": {', '.join(map(str, found))}" if found else ""))
    return found[0]
