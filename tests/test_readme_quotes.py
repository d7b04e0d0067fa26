"""The README's quoted default run is the recipe's published seed 0: its folder is the default
config's, its success and mean final Γ are that run's ``summary.json``."""

from __future__ import annotations

import json
import re
from pathlib import Path

from hydra import compose, initialize_config_dir

from wam.config import register_configs, validate
from wam.runs.identity import run_name

REPO = Path(__file__).resolve().parents[1]
DONE = re.compile(r"^done: runs/default/(?P<run>[^/]+)/seed=0  success (?P<pct>\d+)% over "
                  r"(?P<n>\d+) deterministic episodes, mean final Γ (?P<g>[\d.]+), \d+ s of "
                  r"training$", re.MULTILINE)


def test_the_quoted_default_run_is_the_published_recipe_seed_0() -> None:
    match = DONE.search((REPO / "README.md").read_text())
    assert match, "the README quotes no default-run output line"
    register_configs()
    with initialize_config_dir(config_dir=str(REPO / "conf"), version_base="1.3"):
        assert match["run"] == run_name(validate(compose(config_name="config")))
    summary = json.loads((REPO / "reports" / "runs" / "recipe" / match["run"] / "seed=0"
                          / "summary.json").read_text())
    assert int(match["pct"]) == round(100 * summary["success_rate"])
    assert int(match["n"]) == summary["final_eval_episodes"]
    assert match["g"] == f"{summary['final_linking_mean']:.2f}"
