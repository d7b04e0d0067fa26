"""Today's paper sweeps name the folders of the committed runs (``wam.runs.identity``)."""

from __future__ import annotations

from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

from wam.config import register_configs, validate
from wam.runs.identity import run_name

REPO = Path(__file__).resolve().parents[2]
CONF_DIR = REPO / "conf"
PUBLISHED = REPO / "reports" / "runs"


@pytest.mark.parametrize(("preset", "sweep"), [("ablation", ["obs=wl"]), ("ablation", ["obs=pos"]),
                                               ("horizontal", ["train.episodes=3000"]),
                                               ("wide", ["obs=w"]),
                                               *((name, ["train.episodes=3000"]) for name in (
                                                   "horizontal_buoyant",
                                                   "horizontal_buoyant_perceive",
                                                   "horizontal_perceive")),
                                               *((name, ["train.episodes=15000"]) for name in (
                                                   "horizontal_long", "horizontal_buoyant_long")),
                                               ("horizontal_buoyant_perceive_envs16",
                                                ["train.episodes=15000", "seed=2"])])
def test_todays_sweeps_name_the_committed_folders(preset: str, sweep: list[str]) -> None:
    """Rerunning a paper sweep finds its published runs (a schema key added without an
    ``ADDED_KEYS`` entry would rename every run and fails here)."""
    register_configs()
    seed = next((int(o.split("=")[1]) for o in sweep if o.startswith("seed=")), 0)
    with initialize_config_dir(config_dir=str(REPO / "sweeps"), version_base="1.3"):
        cfg = validate(compose(config_name=preset, overrides=[  # the sweeper's params
            f"hydra.searchpath=[file://{CONF_DIR}]", f"seed={seed}", *sweep]))
    assert (PUBLISHED / preset / run_name(cfg) / f"seed={seed}" / "summary.json").is_file()
