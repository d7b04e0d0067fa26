"""``python -m wam.analysis.diagnosis``: the switches of a diagnosis run and its table."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest
from omegaconf import OmegaConf

from wam.analysis import diagnosis as tool
from wam.config import Config


def _cfg(**changes: object) -> dict:
    cfg = OmegaConf.structured(Config)
    for key, value in changes.items():
        OmegaConf.update(cfg, key, value)
    out = OmegaConf.to_container(cfg)
    assert isinstance(out, dict)
    return out


def test_switches_name_what_differs_from_the_defaults() -> None:
    assert tool.switches(_cfg()) == "obs=wl domain=paper"
    assert tool.switches(_cfg(**{"domain.square": 0.5, "algo.critic": "separate"})) == (
        "obs=wl domain=paper square=0.5 critic=separate")
    assert "seed" not in tool.switches(_cfg(seed=3))        # not a shown key


def test_markdown_writes_floats_with_two_decimals_and_gaps_as_dashes() -> None:
    text = tool.markdown(pd.DataFrame({"run": ["a"], "closed %": [93.456], "open %": [None]}))
    assert text.splitlines() == ["| run | closed % | open % |", "|---|---|---|",
                                 "| a | 93.46 | – |"]


def test_main_without_diagnosis_runs_names_the_folder(tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    assert tool.main([str(tmp_path)]) == 2
    assert f"runs={tmp_path} holds no evaluated diag_* run" in capsys.readouterr().err
