"""Shipped policy names: ``<scenario>-<domain>-<obs>[-seed<n>]``, the recipe's runs
``<scenario>-recipe-<obs>`` (their domain is the paper's, on a wider square)."""

from __future__ import annotations

from pathlib import Path

import pytest
from omegaconf import OmegaConf

from wam.agents.manifest import policy_name
from wam.config import Config


@pytest.mark.parametrize(("changes", "name"), [
    ({}, "upright-paper-wl"),
    ({"seed": 2, "scenario": {"name": "horizontal"}}, "horizontal-paper-wl-seed2"),
    ({"domain": {"name": "wide"}, "obs": {"name": "w"}}, "upright-wide-w"),
    ({"env": {"laplacian_graph": "kernel"}, "domain": {"square": 0.5}}, "upright-recipe-wl"),
    ({"env": {"laplacian_graph": "kernel"}, "domain": {"name": "wide"}}, "upright-wide-wl"),
])
def test_policy_names(tmp_path: Path, changes: dict, name: str) -> None:
    cfg = OmegaConf.merge(OmegaConf.structured(Config), changes)
    (tmp_path / "config.yaml").write_text(OmegaConf.to_yaml(cfg))
    assert policy_name(tmp_path) == name
