"""The only module of wam.report that writes files: results.json (``results``, computed once)
and each page's text and files (``page.Page``), all rendered in memory, then written atomically
(``wam.files.atomic_write_bytes``); report files of an earlier report without data now are
removed.
"""

from __future__ import annotations

import json
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from wam.files import atomic_write_bytes

from . import generalization, horizontal, provenance, summary, transport, water
from .collect import Collection
from .groups import shown
from .page import PAGES, VIDEO_PREFIX, Context
from .results import report_results
from .stats import OBS_ORDER, PaperReference, load_paper_reference

MODULES = (summary, generalization, water, transport, horizontal, provenance)
"""The pages, the main page first (``reports/README.md``, then ``reports/<name>.md``)."""
OWNED = ("README.md", *(f"{name}.md" for name in PAGES), "results.json", "table_success.md",
         "table_success.csv", "table_transport.md", "table_transport.csv", "fig*.png",
         "transport_*_frames.png", f"{VIDEO_PREFIX}*.gif")
"""The report's own files: those of them a report does not write are stale and removed."""


def _json_default(obj: Any) -> Any:
    """numpy scalars as Python numbers, paths as text; anything else is an error."""
    if hasattr(obj, "item"):
        return obj.item()
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def write_report(collection: Collection, out_dir: str | Path,
                 meta: Mapping[str, Any] | None = None, *, everything: Collection | None = None,
                 expected_obs: Sequence[str] = OBS_ORDER, expected_seeds: Sequence[int] = range(5),
                 scenario: str = "upright", body: str = "standard", sigma: float = 0.0,
                 paper: PaperReference | None = None) -> list[Path]:
    """Write every page, its figures, the tables and results.json to ``out_dir``.

    Args:
        collection: the runs of the paper's domain (``collect``).
        out_dir: the report's folder (created if absent).
        meta: the report's command, commit, machine, time, calibration and reproduction.
        everything: every run of every domain (default ``collection``), for the pages beyond
            the paper (generalisation, water, horizontal, cost).
        expected_obs, expected_seeds: the runs the report expects (missing ones are listed).
        scenario, body, sigma: the training condition compared.
        paper: the paper's numbers (default: the bundled reference).

    Returns:
        The written paths.
    """
    start, out, meta = time.perf_counter(), Path(out_dir), dict(meta or {})
    paper = load_paper_reference() if paper is None else paper
    everything = collection if everything is None else everything
    results = report_results(collection, everything, paper, meta, expected_obs, expected_seeds,
                             scenario, body, sigma)
    payload = {"results.json": (json.dumps(results, indent=2, default=_json_default,
                                           allow_nan=False) + "\n").encode()}
    meta["wall_time_s"] = float(meta.get("wall_time_s") or 0.0) + time.perf_counter() - start
    ctx = Context(shown(collection, scenario, body, sigma), everything, results, paper, meta, out)
    for module in MODULES:
        page = module.page(ctx)
        payload.update(page.files)
        payload[f"{page.name}.md"] = page.text().encode("utf-8")
    for name, data in payload.items():
        atomic_write_bytes(out / name, data)
    for pattern in OWNED:
        for old in out.glob(pattern):
            if old.name not in payload:
                old.unlink(missing_ok=True)
    return [out / name for name in payload]
