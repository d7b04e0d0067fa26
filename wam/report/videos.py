"""Episode videos in the report: the looping GIFs of ``protocols=[video]`` and ``video=true``.

``wam.evaluate ... protocols=[video]`` writes ``eval/videos/<condition>.gif`` (each body,
floating; or horizontal) and ``wam.transport ... video=true`` ``eval/videos/transport_<task>.gif``.
The report embeds them: by a relative link when the runs are inside the report's folder
(``reports/runs``, no second copy in git), else copied as ``video_<name>.gif``; the MP4s stay in
the run folder.
"""

from __future__ import annotations

from pathlib import Path

from .collect import Collection
from .evalfiles import primary_eval_dir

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


def markdown_lines(links: dict[str, str]) -> list[str]:
    """The videos section: each GIF (name → link relative to the report) embedded with its
    name (none: how to make them)."""
    if not links:
        return ["- No episode videos: `python -m wam.evaluate run_dir=... \"protocols=[video]\"`"
                " and `python -m wam.transport run_dir=... video=true`.", ""]
    lines = ["Deterministic episodes of the shipped paper-protocol policies, every simulated "
             "substep sampled at 15 frames per second (GIFs at half that rate; the MP4s are in "
             "the runs' `eval/videos/`), Γ and the step drawn on each frame.", ""]
    for name, link in links.items():
        lines += [f"![{name}]({link})", "", f"*{name.replace('_', ' ')}*", ""]
    return lines
