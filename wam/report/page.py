"""What every page of the report is made of: the ``Context`` a page reads, the ``Page`` it
returns (its markdown lines and its files), and the markdown helpers the pages share.

A page is one module with a function ``page(ctx) -> Page``: it takes the grouped runs and the
numbers of ``results.json`` (computed once, ``results``) and returns its text and figures;
``write`` writes them. No page reads a run folder on its own.
"""

from __future__ import annotations

import io
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure

from .collect import Collection
from .paper import PaperReference

DPI = 200
PAGES = {"generalization": "Generalisation", "water": "The person in water",
         "transport": "Transport after holding", "horizontal": "The horizontal hold",
         "provenance": "Cost and provenance"}
"""The pages beyond the paper: ``reports/<name>.md`` and its title (the main page links them)."""


@dataclass(frozen=True)
class Context:
    """Everything a page may show.

    Attributes:
        collection: the runs as the paper's sections show them (``groups.shown``).
        everything: every run collected (all domains), for the pages beyond the paper.
        results: the content of ``results.json``.
        paper: the paper's reference numbers.
        meta: the report command, commit, machine, calibration and reproduction timings.
        out: the report's folder (links to files inside it are relative).
    """

    collection: Collection
    everything: Collection
    results: Mapping[str, Any]
    paper: PaperReference
    meta: Mapping[str, Any]
    out: Path


@dataclass
class Page:
    """A page's text (``lines``, without its title) and the files it shows (name → bytes)."""

    name: str
    title: str
    lines: list[str]
    files: dict[str, bytes] = field(default_factory=dict)

    def figure(self, name: str, fig: Figure | bytes | None, caption: str) -> None:
        """Add a figure (a Figure, PNG bytes, or None: nothing) with its caption."""
        if fig is None:
            return
        self.files[name] = png(fig) if isinstance(fig, Figure) else fig
        self.lines += [f"![{Path(name).stem.replace('_', ' ')}]({name})", "", caption, ""]

    def text(self) -> str:
        """The page as markdown, machine paths removed."""
        return scrub("\n".join([f"# {self.title}", "", *self.lines]).rstrip() + "\n")


def png(fig: Figure) -> bytes:
    """The figure as PNG bytes at the report's resolution."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI)
    return buf.getvalue()


def table(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> list[str]:
    """A markdown table's lines, closed by an empty line."""
    return ["| " + " | ".join(header) + " |", "|" + "---|" * len(header),
            *("| " + " | ".join(str(c) for c in row) + " |" for row in rows), ""]


_ABSOLUTE = re.compile(r"(?<![\w.~])/(?:[\w.=+@-]+/)+")
"""An absolute folder path (``/work/x/runs/``): the machine's, never the reader's."""


def scrub(text: str) -> str:
    """``text`` without machine paths: an absolute path keeps only what follows its last
    ``runs/`` (``runs/...``) or, without one, its last component."""
    def short(match: re.Match[str]) -> str:
        path = match.group(0)
        head, sep, tail = path.rpartition("/runs/")
        return f"runs/{tail}" if sep else ""
    return _ABSOLUTE.sub(short, text)


def link(name: str, title: str | None = None) -> str:
    """A markdown link to a page beyond the paper."""
    return f"[{title or PAGES[name]}]({name}.md)"
