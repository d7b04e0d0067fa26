"""The project's reproduction targets and the findings on missed ones, read from data files.

``targets.yaml`` (beside this module) lists the targets; ``findings/<name>.md`` holds the cause
of a miss as far as it was found, a ``# title`` line and a paragraph, so a finding is edited
without touching Python. ``section`` renders the Targets section: every target with this
reproduction's number and verdict, and the findings of the missed ones; a miss is never hidden.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from . import fmt
from .tables import OBS_LABELS, OBS_ORDER

HERE = Path(__file__).resolve().parent
TARGETS_FILE = HERE / "targets.yaml"
FINDINGS_DIR = HERE / "findings"
PAPER_ORDER = " > ".join(OBS_LABELS[k] for k in OBS_ORDER)
"""The paper's ordering of the observation modes (Sec. V-A), as the report writes it."""


@dataclass(frozen=True)
class NumberTarget:
    """A number of ``results.json`` that must reach ``goal`` (>=)."""

    label: str
    path: tuple[str | int, ...]
    goal: float
    finding: str


@dataclass(frozen=True)
class OrderingTarget:
    """The observation modes ranked by ``training[mode][mean]`` must follow ``OBS_ORDER``."""

    label: str
    mean: str
    std: str
    scale: float
    unit: str
    digits: int
    finding: str


@dataclass(frozen=True)
class Targets:
    """The targets of ``targets.yaml``."""

    numbers: tuple[NumberTarget, ...]
    orderings: tuple[OrderingTarget, ...]

    @property
    def findings(self) -> list[str]:
        """The finding files the targets name, each once, in order of appearance."""
        names = [t.finding for t in self.numbers] + [t.finding for t in self.orderings]
        return list(dict.fromkeys(names))


def load_targets(path: Path = TARGETS_FILE) -> Targets:
    """Read a targets file.

    Args:
        path: a YAML file with the lists ``numbers`` and ``orderings`` (see ``targets.yaml``).

    Returns:
        The targets, in file order.
    """
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    numbers = tuple(NumberTarget(str(t["label"]), tuple(t["path"]), float(t["goal"]),
                                 str(t["finding"])) for t in data["numbers"])
    orderings = tuple(OrderingTarget(str(t["label"]), str(t["mean"]), str(t["std"]),
                                     float(t["scale"]), str(t["unit"]), int(t["digits"]),
                                     str(t["finding"])) for t in data["orderings"])
    return Targets(numbers, orderings)


def load_finding(name: str, folder: Path = FINDINGS_DIR) -> tuple[str, str]:
    """A finding's title and text.

    Args:
        name: its file name in ``folder``.
        folder: the findings folder.

    Returns:
        ``(title, paragraph)``: the ``# `` line without the hash, and the rest with its lines
        joined by single spaces (a markdown paragraph on one line).

    Raises:
        ValueError: the file does not start with a ``# title`` line.
    """
    lines = (folder / name).read_text(encoding="utf-8").strip().splitlines()
    if not lines or not lines[0].startswith("# "):
        raise ValueError(f"finding {name}: the first line must be '# <title>'")
    body = " ".join(line.strip() for line in lines[1:] if line.strip())
    return lines[0][2:].strip(), body


def _lookup(results: Mapping[str, Any], path: Sequence[str | int]) -> Any:
    """``results[path[0]][path[1]]...``, or None where a key or index is missing."""
    value: Any = results
    for key in path:
        try:
            value = value[key]
        except (KeyError, IndexError, TypeError):
            return None
    return value


def section(results: Mapping[str, Any], targets: Targets | None = None,
            findings: Path = FINDINGS_DIR) -> list[str]:
    """The Targets section's lines (below its heading): table, then the missed findings.

    Args:
        results: ``results.json``'s content.
        targets: the targets (default: ``targets.yaml``).
        findings: the findings folder.

    Returns:
        Markdown lines, ending with an empty line.
    """
    targets = load_targets() if targets is None else targets
    lines = ["The project's targets (the paper's numbers or better, same protocol). A missed "
             "target is reported as missed, with the cause as far as it was found (below the "
             "table), not tuned away.", "",
             "| target | goal | this reproduction | |", "|---|---|---|---|"]
    missed: list[str] = []
    for target in targets.numbers:
        value = _lookup(results, target.path)
        verdict = "no data" if value is None else ("met" if value >= target.goal else "missed")
        lines.append(f"| {target.label} | ≥ {fmt.num(target.goal)} | {fmt.num(value)} "
                     f"| {verdict} |")
        if verdict == "missed":
            missed.append(target.finding)
    training = {k: v for k, v in (results.get("training") or {}).items() if v is not None}
    for order_target in targets.orderings:
        have = [k for k in training if training[k].get(order_target.mean) is not None]
        if not have:
            continue
        order = sorted(have, key=lambda k: -training[k][order_target.mean])

        def cell(k: str, key: str, t: OrderingTarget = order_target) -> str:
            return fmt.scaled(training[k].get(key), t.scale, t.digits)

        ours = " > ".join(f"{OBS_LABELS.get(k, k)} ({cell(k, order_target.mean)} ± "
                          f"{cell(k, order_target.std)}{order_target.unit})" for k in order)
        met = order == [k for k in OBS_ORDER if k in have]
        lines.append(f"| {order_target.label} | {PAPER_ORDER} | {ours} "
                     f"| {'met' if met else 'missed'} |")
        if not met:
            missed.append(order_target.finding)
    if missed:
        lines += ["", "Missed targets, causes as far as found:", ""]
        for name in dict.fromkeys(missed):
            title, text = load_finding(name, findings)
            lines.append(f"- {title}: {text}")
    return lines + [""]
