"""The generalisation grid and its summary (``wam.generalization``)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest
from omegaconf import OmegaConf

from wam.generalization import KINDS, load_grid, summarise

CONF = Path(__file__).resolve().parents[1] / "conf" / "generalization"


@pytest.mark.parametrize("name", sorted(p.stem for p in CONF.glob("*.yaml")))
def test_shipped_grids_load(name: str) -> None:
    node = OmegaConf.load(CONF / f"{name}.yaml")
    grid = load_grid(node.conditions)
    assert grid and all(c.kind in KINDS for c in grid.values())
    assert node.control_episodes <= node.episodes


def test_default_grid_has_both_kinds_and_drift_conditions() -> None:
    grid = load_grid(OmegaConf.load(CONF / "default.yaml").conditions)
    kinds = {c.kind for c in grid.values()}
    assert kinds == {"interpolation", "extrapolation"}
    assert any(c.domain.drift_prob == 1.0 for c in grid.values() if c.kind == "interpolation")
    assert any(c.domain.drift_prob == 1.0 for c in grid.values() if c.kind == "extrapolation")


@pytest.mark.parametrize("spec, match", [
    ({"a": {"kind": "sideways"}}, "conditions.a.kind='sideways'"),
    ({"b": {"kind": "extrapolation", "dz": [0.2, 0.1]}}, "conditions.b: domain.dz"),
    ({"c": {"kind": "extrapolation", "colour": 3}}, "conditions.c: domain.colour"),
])
def test_bad_conditions_are_named(spec: dict, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        load_grid(spec)


def test_summarise_gaps_use_the_control_seeds() -> None:
    rows = []
    for k in range(4):  # closed: 4 episodes, 3 successes; controls on episodes 0-1 only
        rows.append(("c", "extrapolation", "closed", k, 2.0, int(k != 3)))
    rows += [("c", "extrapolation", "open", 0, 1.0, 0), ("c", "extrapolation", "open", 1, 2.0, 1),
             ("c", "extrapolation", "shuffled", 0, 0.5, 0),
             ("c", "extrapolation", "shuffled", 1, 0.5, 0)]
    frame = pd.DataFrame(rows, columns=["condition", "kind", "feed", "episode", "final_linking",
                                        "success"])
    row = summarise(frame).iloc[0]
    assert row["success_closed"] == 75.0 and row["success_open"] == 50.0
    assert row["gap_open"] == 50.0      # closed on episodes 0-1: 100 %
    assert row["gap_shuffled"] == 100.0
    assert row["linking_shuffled"] == 0.5


def test_reachable_is_the_scripted_delta_hold_whatever_the_runs_action() -> None:
    """The scripted reference issues delta actions: a run with ``env.action=absolute`` gets
    the same reachable Γ as a delta run (not the script's actions read as postures)."""
    from wam.config import Config, validate
    from wam.generalization import reachable

    grid = load_grid({"centre": {"kind": "interpolation"}})
    frames = []
    for action in ("delta", "absolute"):
        cfg = OmegaConf.structured(Config)
        cfg.env.action = action
        frames.append(reachable(validate(cfg), grid))
    pd.testing.assert_frame_equal(frames[0], frames[1])
    assert frames[0]["scripted_linking"].iloc[0] > 1.0  # the script's hold, not a failure
