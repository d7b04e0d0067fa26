"""The cradle search (``wam.protocols.reach.best_cradle``, ``cradle_reach``) and its opt-in in
``python -m wam.calibrate --cradle-reach``: whether any cradle exists on a lying body."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from omegaconf import OmegaConf

import wam.calibrate as calibrate
from wam.envs.holding import HoldingEnv
from wam.envs.scripted import cradle_pose
from wam.protocols import reach
from wam.protocols.reach import (
    MAX_PENETRATION,
    PENALTY,
    above_body,
    best_cradle,
    height_env,
    pose_linking,
)
from wam.sim.baxter import mirror_arm

REPO = Path(__file__).resolve().parents[1]
TINY = {"maxiter": 3, "popsize": 2}
"""A search budget of about a hundred poses: enough to move off the start, not to converge."""


def objective(env: HoldingEnv, pose: np.ndarray) -> float:
    """What ``best_cradle`` maximises: Γ_H less the penalty for penetration beyond the allowance
    and for arms above the body's centre line."""
    linking, depth = pose_linking(env, pose)
    return linking - PENALTY * (max(0.0, depth - MAX_PENETRATION) + max(0.0, above_body(env)))


def placed(body: str, dz: float) -> HoldingEnv:
    env = height_env(body, dz, water="buoyant")
    env.reset(seed=0, options={"offset": [0.0, 0.0]})
    return env


def test_the_scripted_cradle_is_from_below_where_it_was_made() -> None:
    """At the height it was searched for, the scripted cradle keeps every arm point over the
    stout body below its centre line (the criterion ``above_body`` measures)."""
    env = placed("stout", 0.0)
    pose_linking(env, cradle_pose())
    assert -0.01 < above_body(env) <= 0.0
    env.close()


def test_best_cradle_improves_on_the_start_within_the_bounds_and_is_deterministic() -> None:
    """12 cm higher the scripted cradle links little (0.96 on the standard body); a short
    search from it scores at least as well in its objective, keeps the penetration within the
    allowance and the arms below the body, and gives the same pose twice."""
    env = placed("standard", 0.12)
    start = objective(env, cradle_pose())
    env.reset(seed=0, options={"offset": [0.0, 0.0]})
    first = best_cradle(env, **TINY)
    env.reset(seed=0, options={"offset": [0.0, 0.0]})
    again = best_cradle(env, **TINY)
    assert first == again
    pose = np.array(first.pose)
    assert objective(env, pose) >= start
    assert first.penetration <= MAX_PENETRATION and above_body(env) <= 0.0
    assert pose_linking(env, pose)[0] == pytest.approx(first.linking)
    env.close()


def test_best_cradle_moves_both_arms_on_their_own() -> None:
    """The cradle's arms are not mirrored: the search moves the right and the left arm, and the
    left is not the right's mirror image."""
    env = placed("standard", 0.12)
    pose = np.array(best_cradle(env, **TINY).pose)
    start = cradle_pose()
    assert not np.allclose(pose[:7], start[:7]) and not np.allclose(pose[7:], start[7:])
    assert not np.allclose(pose[7:], mirror_arm(pose[:7]), atol=0.05)
    env.close()


def test_the_mirrored_search_is_unchanged() -> None:
    """``best_hold``'s default (mirrored, from the upright hold) still returns a mirrored pose."""
    env = HoldingEnv(motion="still")
    env.reset(seed=0, options={"offset": [0.30, 0.0]})
    pose = np.array(reach.best_hold(env, maxiter=2, popsize=3).pose)
    assert np.allclose(pose[7:], mirror_arm(pose[:7]))
    env.close()


def test_cradle_reach_scores_the_scripted_cradle_as_the_height_profile_does() -> None:
    """One body, one height: the scripted Γ_H is ``height_profile``'s (committed in
    ``reports/calibration.json``), the searched one is at least the start's objective."""
    out = reach.cradle_reach((0.12,), bodies=("standard",), maxiter=3, popsize=2)
    row = out["standard"]["+0.12"]
    committed = json.loads((REPO / "reports" / "calibration.json").read_text())
    assert row["scripted"] == pytest.approx(
        committed["horizontal_height"]["buoyant"]["standard"]["+0.12"], abs=1e-9)
    assert row["searched"] > 0.96 and row["penetration"] <= MAX_PENETRATION
    assert row["above"] <= 0.0 and len(row["pose"]) == 14


def test_the_cradle_search_uses_the_shipped_horizontal_policys_water() -> None:
    sweep = OmegaConf.load(REPO / "sweeps" / "horizontal_buoyant_perceive_envs16.yaml")
    assert sweep.env.water == calibrate.CRADLE_WATER


def tiny_table(monkeypatch: pytest.MonkeyPatch) -> None:
    """Make ``--cradle-reach`` search one body at one height on a tiny budget."""
    real = reach.cradle_reach

    def one(offsets: tuple[float, ...], **kwargs: Any) -> dict[str, Any]:
        return real((0.12,), water=kwargs["water"], bodies=("standard",), maxiter=3,
                    popsize=2)

    monkeypatch.setattr(calibrate, "cradle_reach", one)


def test_merge_adds_only_the_cradle_reach_key(tmp_path: Path,
                                              monkeypatch: pytest.MonkeyPatch) -> None:
    tiny_table(monkeypatch)
    before = {"results": {"x": 1.25}, "git_commit": "abc"}
    (tmp_path / "calibration.json").write_text(json.dumps(before))
    calibrate.main(["--cradle-reach", "--merge", "--out", str(tmp_path)])
    after = json.loads((tmp_path / "calibration.json").read_text())
    assert {k: v for k, v in after.items() if k != "cradle_reach"} == before
    table = after["cradle_reach"]
    assert table["water"] == "buoyant"
    assert set(table["budget"]) == {"maxiter", "popsize", "spread", "seed"}
    assert {"scripted", "searched", "penetration"} <= set(table["standard"]["+0.12"])


def test_the_flag_adds_the_key_to_a_full_calibration(tmp_path: Path,
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    """Without the flag the calibration has no ``cradle_reach`` (the chain's stage does not
    search); with it, the same file has the key. The other tables are stubbed here."""
    monkeypatch.setattr(calibrate, "calibrate", lambda **kwargs: {})
    monkeypatch.setattr(calibrate, "height_profile", lambda *args: {})
    monkeypatch.setattr(calibrate, "cradle_lift_profile", lambda: {})
    monkeypatch.setattr(calibrate, "default_grid_reach", lambda: {})
    monkeypatch.setattr(calibrate, "holds_figure", lambda: b"")
    monkeypatch.setattr(calibrate, "default_cradle_reach", lambda **kwargs: {"budget": {}})
    calibrate.main(["--out", str(tmp_path)])
    assert "cradle_reach" not in json.loads((tmp_path / "calibration.json").read_text())
    calibrate.main(["--cradle-reach", "--out", str(tmp_path)])
    written = json.loads((tmp_path / "calibration.json").read_text())
    assert written["cradle_reach"] == {"budget": {}} and "grid_reach" in written


@pytest.mark.parametrize("argv", [["--merge"], ["--cradle-reach", "--merge"]])
def test_merge_needs_the_flag_and_a_calibration(tmp_path: Path, argv: list[str]) -> None:
    with pytest.raises(SystemExit) as exit_:
        calibrate.main([*argv, "--out", str(tmp_path)])
    assert exit_.value.code == 2
