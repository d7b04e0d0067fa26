"""docs/reproducibility.md's MuJoCo 4.0.1 / 4.2.0 comparison of the recipe's W+L seeds 0 and 1:
every figure it quotes, recomputed from the compact 4.0.1 runs (docs/diagnosis_runs) and the
published 4.2.0 runs (reports/runs/recipe)."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

REPO = Path(__file__).resolve().parents[1]
RUN = "upright-standard-wl-sigma0.0-9b8bd5cb"
OLD = REPO / "docs" / "diagnosis_runs" / "recipe_mujoco401" / RUN
NEW = REPO / "reports" / "runs" / "recipe" / RUN
DOC = (REPO / "docs" / "reproducibility.md").read_text()


@pytest.mark.parametrize("seed", [0, 1])
def test_the_versions_differ_and_the_training_is_the_same(seed: int) -> None:
    old, new = OLD / f"seed={seed}", NEW / f"seed={seed}"
    versions = [json.loads((d / "summary.json").read_text())["versions"]["mujoco"]
                for d in (old, new)]
    assert versions == ["4.0.1", "4.2.0"]
    a, b = pd.read_csv(old / "episodes.csv"), pd.read_csv(new / "episodes.csv")
    assert len(a) == len(b) == 2000
    assert (a["reward_sum"] == b["reward_sum"]).all() and (a["success"] == b["success"]).all()
    gap = (a["final_linking"] - b["final_linking"]).abs()
    assert 0 < gap.max() <= 1.5e-12
    assert f"{int((gap > 0).sum())}" in DOC


@pytest.mark.parametrize("seed", [0, 1])
def test_the_final_evaluations_are_the_same(seed: int) -> None:
    old, new = OLD / f"seed={seed}" / "eval", NEW / f"seed={seed}" / "eval"
    a, b = pd.read_csv(old / "success.csv"), pd.read_csv(new / "success.csv")
    assert len(a) == len(b) == 2000 and (a["success"] == b["success"]).all()
    assert (a["final_linking"] - b["final_linking"]).abs().max() <= 6e-14
    na, nb = pd.read_csv(old / "noise.csv"), pd.read_csv(new / "noise.csv")
    assert (na["linking"] - nb["linking"]).abs().max() <= 2e-13
