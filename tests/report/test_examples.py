"""Examples by rule in the report: Fig. 7 and its caption from ``holds.json``'s rule and each
example's ``why``, an old ``holds.json`` (no rule) still drawn and called centre-placed, the
videos' and the transport strips' captions from their records."""

from __future__ import annotations

import json
from pathlib import Path
from types import SimpleNamespace

import matplotlib.image as mpimg
import numpy as np
import pandas as pd

from wam.report.figures import fig7_holds
from wam.report.page import holds_caption, load_holds, video_why
from wam.report.transport import strip_caption

RULE = "per condition, 3 deterministic episodes (seeds 7–9); shown: the first, the worst held"


def _image(path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    mpimg.imsave(path, np.zeros((12, 9, 3)))


def _holds(ev: Path) -> None:
    examples = {"standard": [("random", "random placement, seed 7: Γ 1.83 held"),
                             ("worst-held", "worst held of 3: Γ 1.52"),
                             ("failed", "failed (1 of 3 failed): Γ 0.90")],
                "slim": [("random", "random placement, seed 7: Γ 1.70 held; also the worst "
                                    "held of 3")]}
    conditions = {}
    for cond, picks in examples.items():
        rows = []
        for kind, why in picks:
            name = cond if kind == "random" else f"{cond}-{kind}"
            _image(ev / "holds" / f"{name}.png")
            rows.append({"kind": kind, "why": why, "linking": 1.0,
                         "image": f"holds/{name}.png"})
        conditions[cond] = {"drawn": 3, "held": 3 - (cond == "standard"),
                            "failed": int(cond == "standard"), "examples": rows}
    (ev / "holds.json").write_text(json.dumps({
        "rule": RULE, "conditions": conditions,
        "matrices": {"condition": "standard", "why": examples["standard"][0][1]}}))


def test_fig7_rows_and_caption_come_from_the_rule(tmp_path: Path) -> None:
    _holds(tmp_path)
    holds = load_holds(tmp_path)
    assert holds is not None
    fig = fig7_holds(holds, tmp_path)
    labels = [ax.get_xlabel() for ax in fig.axes]
    assert len(labels) == 4  # standard's three examples, slim's one; the empty cells removed
    assert labels[0].startswith("standard\nrandom placement, seed 7:")
    assert any("worst held of 3" in lbl for lbl in labels)
    assert any("failed (1 of 3" in lbl for lbl in labels)
    caption = holds_caption(holds, "Final holds")
    assert RULE in caption and "standard: 2 of 3 held; slim: 3 of 3 held" in caption
    assert "centre" not in caption


def test_old_holds_json_still_renders_and_says_centre_placed(tmp_path: Path) -> None:
    _image(tmp_path / "holds" / "standard.png")
    (tmp_path / "holds.json").write_text(json.dumps(
        {"standard": {"linking": 1.89, "image": "holds/standard.png"}}))
    holds = load_holds(tmp_path)
    assert holds is not None and holds["rule"] is None
    fig = fig7_holds(holds, tmp_path)
    assert fig.axes[0].get_xlabel() == "standard\ncentre-placed:\n$\\Gamma_{\\mathrm{U}}$ 1.89"
    assert "one centre-placed episode each: standard" in holds_caption(holds, "Final holds")


def test_video_caption_from_videos_json(tmp_path: Path) -> None:
    gif = tmp_path / "videos" / "standard-failed.gif"
    gif.parent.mkdir()
    assert video_why(gif) == ("the first deterministic episode of the video protocol", None)
    (tmp_path / "videos.json").write_text(json.dumps({"rule": RULE, "videos": {
        "standard-failed": {"why": "standard, failed (1 of 3 failed): Γ 0.90"}}}))
    assert video_why(gif) == ("standard, failed (1 of 3 failed): Γ 0.90", RULE)


def test_strip_caption_from_its_record_else_from_the_csv(tmp_path: Path) -> None:
    ev = tmp_path / "run" / "eval"
    png = ev / "transport_drag_frames.png"
    _image(png)
    transport = pd.DataFrame({"task": ["drag"], "path": ["run"], "episode": [0], "held": [0],
                              "body": ["standard"]})
    col = SimpleNamespace(transport=transport, root=tmp_path)
    assert "frames of the first episode (standard body, episode 0: not held)" in strip_caption(
        col, "drag", png)
    strips = [{"why": "first held (4 of 5 held)"}, {"why": "first not held (1 of 5)"}]
    png.with_suffix(".json").write_text(json.dumps({"rule": "the first held and not held",
                                                    "strips": strips}))
    assert strip_caption(col, "drag", png) == (
        "drag: frames of row 1: first held (4 of 5 held); row 2: first not held (1 of 5). "
        "Chosen by the rule: the first held and not held.")
