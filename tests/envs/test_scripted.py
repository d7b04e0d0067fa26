"""The scene's calibration: the scripted reference hold reaches Γ_U >= 2 before any learning."""

from __future__ import annotations

import numpy as np
import pytest

from wam.calibrate import calibrate
from wam.envs.scripted import ScriptedHold, hold_pose, open_pose
from wam.sim.baxter import mirror_arm


def test_hold_pose_is_mirrored_and_open_pose_turns_s0_outward() -> None:
    hold, opened = hold_pose(), open_pose()
    np.testing.assert_allclose(hold[7:], mirror_arm(hold[:7]))
    assert opened[0] < hold[0] and opened[7] > hold[7]
    np.testing.assert_allclose(np.delete(opened, [0, 7]), np.delete(hold, [0, 7]))


def test_scripted_actions_stay_in_the_action_box() -> None:
    script = ScriptedHold(action_scale=0.5)
    q = np.zeros(14)
    for _ in range(10):
        action = script(q)
        assert np.abs(action).max() <= 1.0 + 1e-12
        q = q + 0.5 * action


@pytest.fixture(scope="module")
def table() -> dict:
    return calibrate(wave_episodes=2)


@pytest.mark.parametrize("body", ["standard", "slim", "stout"])
def test_scripted_hold_reaches_two_on_still_bodies(table: dict, body: str) -> None:
    """The calibration criterion: Γ_U >= 2.0 at the centre, both arms below the shoulders."""
    entry = table[f"{body}/still/scripted"]
    assert entry["linking_mean"] >= 2.0
    assert entry["arm_height_max"] == 0.0


def test_zero_and_random_policies_stay_low(table: dict) -> None:
    for body in ("standard", "slim", "stout"):
        assert table[f"{body}/waves/zero"]["linking_max"] < 0.5
        assert table[f"{body}/still/random"]["linking_mean"] < 1.0
        assert table[f"{body}/waves/scripted"]["linking_mean"] > 1.5
