"""A BasicSweeper that also understands inclusive integer ranges ``a-b``.

``seed=0-4`` becomes ``seed=0,1,2,3,4`` and ``seed=0-2,7`` becomes
``seed=0,1,2,7`` before Hydra's stock override parser sees the overrides, so
everything else (comma lists, ``range()``, ``choice()``, ``glob()``, plain
``key=value`` overrides, ``+``/``++``/``~`` prefixes) behaves exactly as with
the BasicSweeper. Only a top-level comma-separated element that matches
``^\\d+-\\d+$`` as a whole is expanded; elements inside brackets, function
calls, quotes or interpolations are left alone.

Select it with ``- override hydra/sweeper: range`` in the primary config's
defaults list.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
from hydra.core.config_store import ConfigStore
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.errors import CompactHydraException

_RANGE_RE = re.compile(r"^(\d+)-(\d+)$")
_OPENERS = "([{"
_CLOSERS = ")]}"
_QUOTES = "'\""


class RangeOverrideError(CompactHydraException, ValueError):
    """An override holds a range ``a-b`` that cannot be expanded (``a > b``).

    Being a CompactHydraException, Hydra reports it as one line without a
    traceback.
    """


def _split_top_level(value: str) -> list[str]:
    """Split ``value`` on commas that are outside quotes, brackets and parentheses."""
    parts: list[str] = []
    buf: list[str] = []
    depth = 0
    quote: str | None = None
    i = 0
    while i < len(value):
        ch = value[i]
        if ch == "\\" and i + 1 < len(value):
            buf.append(value[i : i + 2])
            i += 2
            continue
        if quote is not None:
            if ch == quote:
                quote = None
        elif ch in _QUOTES:
            quote = ch
        elif ch in _OPENERS:
            depth += 1
        elif ch in _CLOSERS:
            depth = max(depth - 1, 0)
        elif ch == "," and depth == 0:
            parts.append("".join(buf))
            buf = []
            i += 1
            continue
        buf.append(ch)
        i += 1
    parts.append("".join(buf))
    return parts


def _expand_one(override: str) -> str:
    """Expand the integer ranges of a single override string."""
    key, sep, value = override.partition("=")
    if not sep or not value or key.lstrip().startswith("~"):
        return override
    elements = _split_top_level(value)
    out: list[str] = []
    changed = False
    for element in elements:
        match = _RANGE_RE.match(element.strip())
        if match is None:
            out.append(element)
            continue
        start, stop = int(match.group(1)), int(match.group(2))
        if start > stop:
            raise RangeOverrideError(
                f"Descending range '{element.strip()}' in override '{override}': "
                "only ranges a-b of non-negative integers with a <= b are allowed "
                f"(e.g. {key.strip()}={stop}-{start}), alone or in a comma list."
            )
        out.extend(str(n) for n in range(start, stop + 1))
        changed = True
    if not changed:
        return override
    return f"{key}={','.join(out)}"


def expand_ranges(overrides: list[str]) -> list[str]:
    """Return ``overrides`` with every top-level ``a-b`` element expanded to ``a,...,b``.

    Overrides without a range are returned unchanged (same string). Raises
    RangeOverrideError (a ValueError) for a descending range such as ``4-0``.
    """
    return [_expand_one(override) for override in overrides]


def sweep_jobs(params: dict[str, Any], arguments: list[str]) -> list[list[str]]:
    """The overrides of every job the sweeper launches, in launch order.

    Exactly the sweeper's own expansion (``RangeSweeper.sweep``): ``hydra.sweeper.params``
    first, then the command-line ``arguments`` (an argument replaces a parameter of the same
    key, in the parameter's place), ranges expanded, the cartesian product in order. So a
    caller (``wam.reproduce``) can start each job as its own process and get the same runs as
    one ``-m`` sweep.

    Args:
        params: ``hydra.sweeper.params`` of a sweep (key to value string).
        arguments: command-line overrides.

    Returns:
        One list of ``key=value`` overrides per job.

    Raises:
        RangeOverrideError: a descending range.
    """
    overrides = expand_ranges([f"{k}={v}" for k, v in params.items()] + list(arguments))
    parsed = OverridesParser.create().parse_overrides(overrides)
    return [list(job) for job in BasicSweeper.split_arguments(parsed, None)[0]]


@dataclass
class RangeSweeperConf:
    """Config of the range sweeper; same fields as the BasicSweeper's."""

    _target_: str = "hydra_plugins.wam_range_sweeper.range_sweeper.RangeSweeper"
    max_batch_size: int | None = None
    params: dict[str, str] | None = None


ConfigStore.instance().store(
    group="hydra/sweeper", name="range", node=RangeSweeperConf, provider="wam"
)


class RangeSweeper(BasicSweeper):
    """BasicSweeper with integer range expansion (``seed=0-4``)."""

    def _parse_config(self) -> list[str]:
        """Overrides from ``hydra.sweeper.params``, with ranges expanded."""
        return expand_ranges(super()._parse_config())

    def sweep(self, arguments: list[str]) -> Any:
        """Expand ranges in the command-line overrides, then sweep as BasicSweeper."""
        return super().sweep(expand_ranges(list(arguments)))
