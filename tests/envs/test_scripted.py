"""The scenes' calibration: the scripted reference holds reach Γ_U >= 2 (upright) and
Γ_H > 1.5 (horizontal) before any learning."""

from __future__ import annotations

import numpy as np
import pytest

from wam.calibrate import HEIGHT_OFFSETS, calibrate, height_profile
from wam.envs.scripted import (
    CRADLE_BENT_JOINTS,
    ScriptedCradle,
    ScriptedHold,
    cradle_approach_pose,
    cradle_pose,
    hold_pose,
    open_pose,
    scripted_policy,
)
from wam.sim.baxter import POSES, mirror_arm
from wam.sim.water import WATER_MODES

BODIES = ("standard", "slim", "stout")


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


def test_cradle_approach_keeps_the_forearms_hanging() -> None:
    """The approach waypoint is the cradle with e1 and w1 of both arms at the start pose."""
    start = POSES["spawn"]
    approach, hold = cradle_approach_pose(start), cradle_pose()
    bent = list(CRADLE_BENT_JOINTS)
    np.testing.assert_allclose(approach[bent], start[bent])
    np.testing.assert_allclose(np.delete(approach, bent), np.delete(hold, bent))


def test_scripted_cradle_actions_stay_in_the_action_box_and_reach_the_hold() -> None:
    script = ScriptedCradle(action_scale=0.5, start=POSES["spawn"])
    q = POSES["spawn"].copy()
    for _ in range(10):
        action = script(q)
        assert np.abs(action).max() <= 1.0 + 1e-12
        q = q + 0.5 * action
    np.testing.assert_allclose(q, cradle_pose(), atol=1e-9)


def test_scripted_policy_per_scenario() -> None:
    assert isinstance(scripted_policy("upright", 0.5, POSES["spawn"]), ScriptedHold)
    assert isinstance(scripted_policy("horizontal", 0.5, POSES["spawn"]), ScriptedCradle)
    with pytest.raises(ValueError, match="allowed: upright, horizontal"):
        scripted_policy("sideways", 0.5, POSES["spawn"])


@pytest.fixture(scope="module")
def horizontal_table() -> dict:
    return calibrate(wave_episodes=2, scenario="horizontal")


@pytest.mark.parametrize("body", BODIES)
def test_scripted_cradle_succeeds_on_still_bodies(horizontal_table: dict, body: str) -> None:
    """The horizontal calibration criterion: Γ_H > 1.5 (success) at the centre, still body."""
    assert horizontal_table[f"{body}/still/scripted"]["linking_mean"] > 1.5


def test_horizontal_zero_and_random_policies_stay_low(horizontal_table: dict) -> None:
    for body in BODIES:
        assert horizontal_table[f"{body}/waves/zero"]["linking_max"] < 0.5
        assert horizontal_table[f"{body}/still/random"]["linking_mean"] < 1.0


@pytest.mark.parametrize("water", WATER_MODES)
def test_the_cradle_is_made_for_one_height(water: str) -> None:
    """The scripted cradle's Γ_H peaks where the body floats at rest and falls below the
    success threshold a few centimetres above it (the waves move the body ±12.5 cm)."""
    profile = height_profile("horizontal", water)
    for body, row in profile.items():
        assert list(row) == [f"{dz:+.2f}" for dz in HEIGHT_OFFSETS]
        best = max(row, key=row.__getitem__)
        assert abs(float(best)) <= 0.02, (body, row)
        assert row["+0.12"] < 1.5 and row["+0.12"] < row["+0.00"] - 0.4, (body, row)
