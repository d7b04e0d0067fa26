"""The generalisation grid and its summary (``wam.protocols.generalization``)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest
from omegaconf import OmegaConf

from wam.protocols.generalization import KINDS, load_grid, summarise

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
    from wam.protocols.generalization import reachable

    grid = load_grid({"centre": {"kind": "interpolation"}})
    frames = []
    for action in ("delta", "absolute"):
        cfg = OmegaConf.structured(Config)
        cfg.env.action = action
        frames.append(reachable(validate(cfg), grid))
    pd.testing.assert_frame_equal(frames[0], frames[1])
    assert frames[0]["scripted_linking"].iloc[0] > 1.0  # the script's hold, not a failure


class _ZeroPolicy:
    """Stands in for a policy: holds the arms still (the draws do not depend on the actions)."""

    def predict(self, obs: dict, state: object = None, episode_start: object = None,
                deterministic: bool = True) -> tuple:
        import numpy as np

        return np.zeros((len(obs["writhe"]), 14), dtype=np.float32), state


def test_episode_draws_are_the_protocol_episodes_draws() -> None:
    """The replayed draws are what the protocol's own episodes (subprocess envs, seeded in
    chunks) recorded at their end, condition by condition; another condition's differ."""
    from wam.agents.factory import fresh_episodes
    from wam.config import Config, validate
    from wam.envs.domain import RECORD_KEYS
    from wam.protocols.generalization import condition_kwargs, condition_seed, episode_draws

    grid = load_grid({"a": {"kind": "interpolation"},
                      "d": {"kind": "extrapolation", "drift_prob": 1.0,
                            "drift_distance": [0.1, 0.2], "drift_steps": [0, 1]}})
    cfg = OmegaConf.structured(Config)
    cfg.env.max_steps = 2
    cfg = validate(cfg)
    records = fresh_episodes(_ZeroPolicy(), condition_kwargs(cfg, grid["d"]), 2,
                             condition_seed(1), 3)
    draws = episode_draws(cfg, grid, "d", 3)
    assert list(draws["episode"]) == [0, 1, 2]
    for k, record in enumerate(records):
        assert {key: draws.loc[k, key] for key in RECORD_KEYS} == {
            key: record.final_info["domain"][key] for key in RECORD_KEYS}
    assert (draws["drift_dx"] ** 2 + draws["drift_dy"] ** 2).between(0.01, 0.04).all()
    other = episode_draws(cfg, grid, "a", 3)
    assert not other["offset_x"].equals(draws["offset_x"]) and (other["drift_step"] == -1).all()
    with pytest.raises(KeyError, match="'x' is not in the grid; allowed: a, d"):
        episode_draws(cfg, grid, "x", 1)
