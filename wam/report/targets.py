"""The report's one target mechanism: ``targets.yaml`` (the summary's claims and their goals,
the horizontal hold's goal, the generalisation targets, the cost target) and ``findings/``.

A finding is a hand-written markdown file whose front matter names the run group (``group``)
and commit (``commit``) it was written for and the numbers it cites (``checks``: ``/``-separated
``results.json`` paths with the value as written). It is shown only when its group is shown and
every check still reads the same at the written precision; else it is listed as stale on the
provenance page, never shown as if it were about these runs.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

HERE = Path(__file__).resolve().parent
TARGETS_FILE = HERE / "targets.yaml"
FINDINGS_DIR = HERE / "findings"


@functools.lru_cache(maxsize=4)
def load_targets(path: Path = TARGETS_FILE) -> dict[str, Any]:
    """``targets.yaml``: ``claims`` (a list), ``horizontal``, ``generalization``, ``cost``."""
    return yaml.safe_load(path.read_text(encoding="utf-8"))


def lookup(tree: Any, path: Sequence[str | int]) -> Any:
    """``tree[path[0]][path[1]]...`` (integer text indexes lists); None where a key is missing."""
    value = tree
    for key in path:
        try:
            value = value[int(key)] if isinstance(value, list) else value[key]
        except (KeyError, IndexError, TypeError, ValueError):
            return None
    return value


def paper_value(paper: Mapping[str, Any], claim: Mapping[str, Any]) -> float | None:
    """The paper's number of a claim: the value at its one path, or the difference of two."""
    values = [lookup(paper, p) for p in claim.get("paper") or []]
    values = [v.get("mean") if isinstance(v, dict) else v for v in values]
    if not values or any(v is None for v in values):
        return None
    return float(values[0]) if len(values) == 1 else float(values[0]) - float(values[1])


def goal_of(paper: Mapping[str, Any], claim: Mapping[str, Any]) -> float | None:
    """The goal a claim's interval is compared with (``paper``: the paper's number)."""
    goal = claim.get("goal")
    return paper_value(paper, claim) if goal == "paper" else None if goal is None else float(goal)


def target(value: float, goal: float, unit: str, **extra: Any) -> dict[str, Any]:
    """A value against a ``>=`` goal: ``{value, target, met, ...extra}``."""
    return {"value": value, "target": f">= {goal:g} {unit}", **extra, "met": value >= goal}


@dataclass(frozen=True)
class Finding:
    """A hand-written text and what it was written for."""

    name: str
    title: str
    text: str
    group: str
    commit: str
    checks: dict[str, str]

    def stale(self, results: Mapping[str, Any], groups: set[str]) -> str | None:
        """Why the finding does not describe these runs (``None``: it does)."""
        if self.group not in groups:
            return f"its group {self.group} is not in this report"
        for path, written in self.checks.items():
            value = lookup(results, path.split("/"))
            digits = len(written.partition(".")[2])
            if value is None or not math.isfinite(float(value)) or \
                    f"{float(value):.{digits}f}" != written:
                return f"{path} is {value if value is None else round(float(value), digits)}, " \
                       f"it says {written}"
        return None


def load_findings(folder: Path = FINDINGS_DIR) -> list[Finding]:
    """Every finding of ``folder`` by file name (``ValueError``: no front matter or title)."""
    out = []
    for path in sorted(folder.glob("*.md")):
        _, sep, rest = path.read_text(encoding="utf-8").partition("---\n")
        front, sep2, body = rest.partition("\n---\n")
        meta = yaml.safe_load(front) if sep and sep2 else None
        lines = body.strip().splitlines()
        if not isinstance(meta, dict) or not {"group", "commit", "checks"} <= set(meta) \
                or not lines or not lines[0].startswith("# "):
            raise ValueError(f"finding {path.name}: needs front matter (group, commit, checks) "
                             "between '---' lines, then a '# title' line")
        out.append(Finding(path.stem, lines[0][2:].strip(),
                           " ".join(line.strip() for line in lines[1:] if line.strip()),
                           str(meta["group"]), str(meta["commit"]),
                           {str(k): str(v) for k, v in meta["checks"].items()}))
    return out


def findings_lines(results: Mapping[str, Any], groups: set[str],
                   findings: Sequence[Finding] | None = None, only: str | None = None) -> list[str]:
    """The findings that describe these runs (of ``only``'s group, when given), as bullets."""
    shown = [f for f in (load_findings() if findings is None else findings)
             if f.stale(results, groups) is None and (only is None or f.group == only)]
    return [*(f"- **{f.title}** (written for {f.group} at {f.commit}; its numbers checked "
              f"against this report): {f.text}" for f in shown), *([""] if shown else [])]


def stale_lines(results: Mapping[str, Any], groups: set[str],
                findings: Sequence[Finding] | None = None) -> list[str]:
    """The stale findings (not shown), each with the reason."""
    return [f"- stale finding `{f.name}` ({f.title}; written for {f.group} at {f.commit}): "
            f"{why}" for f in (load_findings() if findings is None else findings)
            if (why := f.stale(results, groups)) is not None]
