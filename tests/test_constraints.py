"""``constraints.txt`` and the version checks of ``wam.provenance``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from wam.provenance import CONSTRAINTS, PACKAGES, off_pins, pinned_versions

REPO = Path(__file__).resolve().parents[1]


def test_every_package_a_run_records_is_pinned_exactly() -> None:
    pinned = pinned_versions()
    assert CONSTRAINTS == REPO / "constraints.txt"
    assert set(PACKAGES) - {"wam"} <= set(pinned)
    assert pinned["mujoco-core"] == pinned["mujoco"]  # MuJoCo's parts go together


def test_pinned_versions_reads_name_eq_version_lines(tmp_path: Path) -> None:
    pins = tmp_path / "c.txt"
    pins.write_text("# a comment\n\nStable_Baselines3==2.9.2  # trailing\nmujoco == 4.2.0\n")
    assert pinned_versions(pins) == {"stable-baselines3": "2.9.2", "mujoco": "4.2.0"}
    assert pinned_versions(tmp_path / "absent.txt") == {}
    pins.write_text("numpy>=2\n")
    with pytest.raises(ValueError, match=r"c.txt:1: 'numpy>=2' is not allowed; allowed: "
                                         "name==version"):
        pinned_versions(pins)


def test_off_pins_names_what_differs_and_what_is_missing() -> None:
    pinned = {"mujoco": "4.2.0", "torch": "2.13.0", "numpy": "2.4.6"}
    recorded = {"wam": "0.1.0", "mujoco": "4.0.1", "torch": "2.13.0+cpu", "scipy": "1.0"}
    assert off_pins(recorded, pinned) == {"mujoco": ("4.0.1", "4.2.0"),
                                          "numpy": ("not recorded", "2.4.6")}
    assert off_pins({"mujoco": "4.2.0", "torch": "2.13.0", "numpy": "2.4.6"}, pinned) == {}


PRE_PIN_RUNS = 0
"""Published runs made with MuJoCo 4.0.1, before the pins: 36 until the chain's rerun at
f1e50ac republished every run with the pins (docs/reproducibility.md)."""


def test_published_runs_and_the_pins() -> None:
    """Every run in reports/runs records its versions; those off the pins are exactly the
    runs made before them (MuJoCo 4.0.1) — a run published since must be made with the pins.
    When the chain is rerun with the pins, PRE_PIN_RUNS becomes 0."""
    pinned = pinned_versions()
    summaries = sorted((REPO / "reports" / "runs").rglob("summary.json"))
    assert summaries
    offs = {path: off_pins(json.loads(path.read_text())["versions"], pinned)
            for path in summaries}
    off = {path: o for path, o in offs.items() if o}
    assert len(off) == PRE_PIN_RUNS
    assert all(o == {"mujoco": ("4.0.1", pinned["mujoco"])} for o in off.values())
    shipped = [p for p in summaries if "horizontal_buoyant_perceive_envs16" in str(p)]
    assert shipped and all(p not in off for p in shipped)
