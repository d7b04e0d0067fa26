"""The only module of wam.report that writes files: figures, tables, results.json, README.md.

What goes into them is decided elsewhere: the statistics in ``tables``, the figures in
``figures``, the markdown tables in ``markdown`` and README.md in ``readme`` (its template and
sections), the targets in ``targets.yaml`` and the findings in ``findings/``.

Every output is rendered in memory first and then written with ``wam.files.atomic_write_bytes``,
so a reader never sees a half-written report file.
"""

from __future__ import annotations

import io
import json
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import pandas as pd
from matplotlib.figure import Figure

from wam.files import atomic_write_bytes

from . import cost, generalization, videos, water
from .collect import Collection
from .evalfiles import load_holds, load_matrices, primary_eval_dir, transport_frames
from .figures import fig4_heatmaps, fig6a_reward, fig6b_online_eval, fig7_holds, fig8_noise
from .groups import shown
from .markdown import success_markdown, transport_markdown
from .paper import PaperReference, load_paper_reference
from .readme import Context, build_readme
from .results import results_dict
from .tables import OBS_ORDER, select_runs, success_table
from .transport_stats import transport_table

DPI = 200
FIGURE_FILES = (
    "fig6a_reward.png",
    "fig6b_online_eval.png",
    "fig8_noise.png",
    "fig4_heatmaps.png",
    "fig7_holds.png",
    "fig_generalization.png",
    *water.FIGURES,
)
TABLE_FILES = (
    "table_success.md",
    "table_success.csv",
    "table_transport.md",
    "table_transport.csv",
)


def _png(fig: Figure) -> bytes:
    """The figure as PNG bytes at the report's resolution."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI)
    return buf.getvalue()


def _json_default(obj: Any) -> Any:
    """numpy scalars as Python numbers, paths as text; anything else is an error."""
    if hasattr(obj, "item"):
        return obj.item()
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def write_report(
    collection: Collection,
    out_dir: str | Path,
    meta: Mapping[str, Any] | None = None,
    *,
    expected_obs: Sequence[str] = OBS_ORDER,
    expected_seeds: Sequence[int] = range(5),
    scenario: str = "upright",
    body: str = "standard",
    sigma: float = 0.0,
    paper: PaperReference | None = None,
) -> list[Path]:
    """Write figures with data, the tables, results.json and README.md to ``out_dir``.

    Rendered transport frames (``eval/transport_<task>_frames.png``; for the lift the default
    self-support's) are copied as ``transport_<task>_frames.png``.

    Report files from an earlier run that no longer have data are removed so the directory
    always matches README.md. Returns the written paths.
    """
    start = time.perf_counter()
    out = Path(out_dir)
    meta = dict(meta or {})
    paper = load_paper_reference() if paper is None else paper
    collection = shown(collection, scenario, body, sigma)
    results = results_dict(collection, paper, expected_obs, expected_seeds, scenario, body, sigma)

    eval_dir = primary_eval_dir(collection)
    matrices = load_matrices(eval_dir) if eval_dir else None
    holds = load_holds(eval_dir) if eval_dir else None
    episodes = select_runs(collection.episodes, scenario, body, sigma)
    online = select_runs(collection.online_eval, scenario, body, sigma)

    builders: dict[str, Callable[[], Figure]] = {}
    if not episodes.empty:
        builders["fig6a_reward.png"] = lambda: fig6a_reward(episodes)
    if not online.empty:
        builders["fig6b_online_eval.png"] = lambda: fig6b_online_eval(online, paper)
    if not collection.noise.empty:
        builders["fig8_noise.png"] = lambda: fig8_noise(collection.noise, paper)
    if matrices is not None:
        builders["fig4_heatmaps.png"] = lambda: fig4_heatmaps(matrices)
    if holds and eval_dir is not None:
        builders["fig7_holds.png"] = lambda: fig7_holds(holds, eval_dir)
    payload: dict[str, bytes] = {name: _png(build()) for name, build in builders.items()}

    table = success_table(collection.success, paper)
    if not table.empty:
        payload["table_success.csv"] = table.to_csv(index=False, float_format="%.4f").encode()
        payload["table_success.md"] = success_markdown(table).encode()
    ttable = transport_table(collection.transport)
    if not ttable.empty:
        payload["table_transport.csv"] = ttable.to_csv(index=False, float_format="%.4f").encode()
        payload["table_transport.md"] = transport_markdown(ttable).encode()
    video_links: dict[str, str] = {}
    for name, gif in videos.episode_videos(collection).items():
        if gif.resolve().is_relative_to(out.resolve()):  # reports/runs/...: link, no copy
            video_links[name] = gif.resolve().relative_to(out.resolve()).as_posix()
        else:
            video_links[name] = f"{videos.PREFIX}{name}.gif"
            payload[video_links[name]] = gif.read_bytes()
    frames = transport_frames(collection)
    for task, png in frames.items():
        payload[f"transport_{task}_frames.png"] = png.read_bytes()
    results["generalization"] = generalization.results(collection.root,
                                                        meta.get("calibration"))
    if results["generalization"]:
        grid = pd.DataFrame(results["generalization"]["grid"])
        payload["fig_generalization.png"] = generalization.figure_png(grid)
    results["water"] = water.results(collection.root, meta.get("calibration"))
    results["compute"] = cost.results(collection.root)
    online = water.online_table(collection.root)
    if not online.empty:
        payload[water.FIGURES[0]] = _png(water.online_figure(online))
    horizontal_holds = water.horizontal_holds(collection.root)
    if horizontal_holds is not None:
        payload[water.FIGURES[1]] = _png(fig7_holds(*horizontal_holds))
    payload["results.json"] = (
        json.dumps(results, indent=2, default=_json_default, allow_nan=False) + "\n"
    ).encode()
    meta["wall_time_s"] = float(meta.get("wall_time_s") or 0.0) + time.perf_counter() - start
    readme = build_readme(
        Context(collection, results, paper, list(payload), meta, eval_dir, matrices, holds,
                frames, video_links)
    )
    payload["README.md"] = readme.encode("utf-8")

    written = []
    for name, data in payload.items():
        atomic_write_bytes(out / name, data)
        written.append(out / name)
    for stale in (*FIGURE_FILES, *TABLE_FILES):
        if stale not in payload:
            (out / stale).unlink(missing_ok=True)
    for old in out.glob(f"{videos.PREFIX}*.gif"):
        if old.name not in payload:
            old.unlink(missing_ok=True)
    for old in out.glob("transport_*_frames.png"):
        if old.name not in payload:
            old.unlink(missing_ok=True)
    return written
