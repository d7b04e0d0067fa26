"""The evaluation files shown from single runs: the primary evaluation folder (Fig. 4, Fig. 7,
videos), its matrices and holds, and the rendered transport frames."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from .collect import Collection, _read_json

TRANSPORT_FRAMES = re.compile(r"^transport_(?P<task>[^_/]+)_frames\.png$")
"""Frames written by ``wam.transport``; ``<task>`` is ``drag`` or ``lift`` (the lift at the
default self-support, the one the report shows) or, for a lift at another self-support,
``lift-full`` / ``lift-ss<percent>``."""


def primary_eval_dir(collection: Collection) -> Path | None:
    """The evaluation directory used for single-run figures (Fig. 4, Fig. 7).

    Preference: complete upright/standard/W+L/σ=0 run with eval/, lowest seed; otherwise the first
    complete run with eval/ in path order.
    """
    runs = collection.complete_runs
    runs = runs[runs["has_eval"]]
    if runs.empty:
        return None
    score = (
        (runs["obs"] != "wl").astype(int) * 8
        + (runs["scenario"] != "upright").astype(int) * 4
        + (runs["body"] != "standard").astype(int) * 2
        + (~np.isclose(runs["sigma"].astype(float), 0.0)).astype(int)
    )
    best = runs.assign(_score=score.to_numpy()).sort_values(["_score", "seed", "path"]).iloc[0]
    return collection.root / best["path"] / "eval"


def load_matrices(eval_dir: Path) -> dict[str, np.ndarray] | None:
    """Arrays of ``eval/matrices.npz`` (W_U, L_U, Γ at first/final step), or None if absent."""
    path = eval_dir / "matrices.npz"
    if not path.exists():
        return None
    with np.load(path) as data:
        return {k: np.asarray(data[k]) for k in data.files}


def transport_frames(collection: Collection) -> dict[str, Path]:
    """Rendered transport frames to show per task: {task: eval/transport_<task>_frames.png}
    (for the lift: the default self-support's; frames of other supports are not shown).

    Only runs with transport rows for that task count; among them the run preferred by
    :func:`primary_eval_dir` (W+L, upright, standard, σ = 0, lowest seed) wins, then path order.
    """
    transport = collection.transport
    if transport.empty:
        return {}
    primary = primary_eval_dir(collection)
    out: dict[str, Path] = {}
    for task in dict.fromkeys(transport["task"]):
        paths = sorted(set(transport.loc[transport["task"] == task, "path"]))
        dirs = [collection.root / p / "eval" for p in paths]
        if primary is not None and primary in dirs:
            dirs.remove(primary)
            dirs.insert(0, primary)
        for eval_dir in dirs:
            png = eval_dir / f"transport_{task}_frames.png"
            if TRANSPORT_FRAMES.match(png.name) and png.is_file():
                out[str(task)] = png
                break
    return out


def load_holds(eval_dir: Path) -> dict[str, dict] | None:
    """Contents of ``eval/holds.json`` ({condition: {linking, image}}), or None if absent."""
    path = eval_dir / "holds.json"
    if not path.exists():
        return None
    return _read_json(path)
