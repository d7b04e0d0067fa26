"""Episode videos in the report: the looping GIFs of ``protocols=[video]`` and ``video=true``.

``wam.evaluate ... protocols=[video]`` writes ``eval/videos/<condition>.gif`` and ``wam.transport
... video=true`` ``eval/videos/transport_<task>.gif``. The report embeds them by a relative link
when the runs are inside the report's folder (``reports/runs``: no second copy in git), else
copies them as ``video_<name>.gif``.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from .collect import Collection
from .evalfiles import primary_eval_dir

if TYPE_CHECKING:
    from .page import Context, Page

PREFIX = "video_"


def episode_videos(collection: Collection) -> dict[str, Path]:
    """``{name: gif}`` of every complete evaluated run, the primary evaluation's first (W+L,
    upright, standard, σ = 0, lowest seed); a name already taken is not replaced."""
    runs = collection.runs
    dirs = [Path(d) for d in runs.loc[runs["complete"] & runs["has_eval"], "eval_dir"]]
    primary = primary_eval_dir(collection)
    if primary is not None and primary in dirs:
        dirs.remove(primary)
        dirs.insert(0, primary)
    out: dict[str, Path] = {}
    for eval_dir in dirs:
        for gif in sorted((eval_dir / "videos").glob("*.gif")):
            out.setdefault(gif.stem, gif)
    return out


def add_videos(page: Page, ctx: Context, horizontal: bool) -> None:
    """Add the videos of the upright (or horizontal) episodes to ``page``, each embedded under
    its name (a relative link, or a copy among the page's files)."""
    lines = []
    out = ctx.out.resolve()
    for name, gif in episode_videos(ctx.everything).items():
        if name.startswith("horizontal") != horizontal:
            continue
        if gif.resolve().is_relative_to(out):
            target = gif.resolve().relative_to(out).as_posix()
        else:
            target = f"{PREFIX}{name}.gif"
            page.files[target] = gif.read_bytes()
        run = gif.parent.parent.parent
        where = run.relative_to(ctx.everything.root) if run.is_relative_to(
            ctx.everything.root) else run.name
        lines += [f"![{name}]({target})", "", f"*{name.replace('_', ' ')}* (`{where}`, the "
                  "first deterministic episode of the video protocol)", ""]
    if lines:
        page.lines += ["## Videos", "", *lines]
