"""The ``controls`` protocol: Table II's conditions closed loop (the success protocol's first
batch, episode for episode) and open loop (the first observation at every step)."""

from __future__ import annotations

import pandas as pd

from wam.protocols.common import load_run
from wam.protocols.controls import COLUMNS, controls_protocol, gaps
from wam.protocols.success import floating_conditions, success_protocol, table_conditions


def test_closed_rows_are_the_success_protocols_first_batch(tiny_run) -> None:
    cfg, model = load_run(tiny_run.run_dir)
    conditions = {**table_conditions("upright"), **floating_conditions()}
    frame = controls_protocol(cfg, model, conditions, 3, 2, "dummy")
    assert list(frame.columns) == COLUMNS
    assert len(frame) == len(conditions) * 2 * 3
    success = success_protocol(cfg, model, conditions, 1, 3, 2, "dummy")
    closed = frame[frame["feed"] == "closed"].reset_index(drop=True)
    pd.testing.assert_series_equal(closed["final_linking"], success["final_linking"])
    opened = frame[frame["feed"] == "open"]
    assert (opened["final_linking"].to_numpy() != closed["final_linking"].to_numpy()).any()


def test_gaps_are_closed_minus_open_in_points() -> None:
    frame = pd.DataFrame({"condition": ["a"] * 4 + ["b"] * 2,
                          "feed": ["closed", "closed", "open", "open", "closed", "open"],
                          "episode": [0, 1, 0, 1, 0, 0], "final_linking": [0.0] * 6,
                          "success": [1, 1, 0, 1, 1, 1]})
    table = gaps(frame).set_index("condition")
    assert table.loc["a", "gap"] == 50.0 and table.loc["b", "gap"] == 0.0
    assert table.loc["a", "closed"] == 100.0 and table.loc["a", "open"] == 50.0
