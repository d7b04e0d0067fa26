"""Tests of the per-episode randomisation (``wam.envs.domain``) and the drift."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wam.envs.domain import BODY_KEYS, RECORD_KEYS, Domain, from_dict, sample
from wam.envs.holding import HoldingEnv
from wam.sim.humanoid import make_params
from wam.sim.motion import Drift, MotionParams

WIDE = Domain(name="wide", body={"height": (1.5, 2.0), "shoulder_width": (0.34, 0.5),
                                 "torso_width": (0.24, 0.7), "mass": (55.0, 105.0)},
              square=0.5, dz=(-0.05, 0.05), yaw=(-0.26, 0.26), pitch=(-0.5, 0.05),
              roll=(-0.2, 0.2), amplitude=(0.0, 0.14), period=(3.0, 6.0), drift_prob=0.5,
              drift_distance=(0.0, 0.15))


def test_paper_domain_draws_like_the_paper_protocol() -> None:
    """The paper domain consumes the generator exactly as the env always did: offset, then
    phase, nothing else; the body and the motion stay the env's."""
    body, motion = make_params("standard"), MotionParams()
    draw = sample(Domain(), np.random.default_rng(3), body, 0.4, motion)
    rng = np.random.default_rng(3)
    offset = rng.uniform(-0.2, 0.2, size=2)
    phase = float(rng.uniform(0.0, 2 * np.pi))
    np.testing.assert_array_equal(draw.offset, offset)
    assert draw.phase == phase and draw.body is body and draw.drift is None
    assert draw.condition.motion is None and draw.condition.tilt is None
    assert draw.condition.dz == 0.0 and draw.condition.yaw == 0.0
    assert rng.uniform() == np.random.default_rng(3).uniform(size=4)[3]
    assert Domain().is_paper and not WIDE.is_paper


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_wide_draws_lie_in_their_ranges(seed: int) -> None:
    draw = sample(WIDE, np.random.default_rng(seed), make_params("standard"), 0.4,
                  MotionParams())
    r = draw.record
    assert set(r) == set(RECORD_KEYS)
    assert abs(r["offset_x"]) <= 0.25 and abs(r["offset_y"]) <= 0.25
    for key in ("dz", "yaw", "pitch", "roll", "amplitude", "period"):
        lo, hi = getattr(WIDE, key)
        assert lo <= r[key] <= hi, key
    assert 1.5 <= draw.body.height <= 2.0 and 55.0 <= draw.body.mass <= 105.0
    draw.body.validate()  # the torso is narrowed to what the shoulders allow
    assert draw.body.torso_depth == make_params("standard").torso_depth  # no range: fixed
    if draw.drift is None:
        assert r["drift_step"] == -1.0
    else:
        assert 2 <= draw.drift.step <= 6
        assert math.hypot(draw.drift.dx, draw.drift.dy) <= 0.15 + 1e-12


def test_draws_are_deterministic_per_seed() -> None:
    a = sample(WIDE, np.random.default_rng(11), make_params("slim"), 0.4, MotionParams())
    b = sample(WIDE, np.random.default_rng(11), make_params("slim"), 0.4, MotionParams())
    assert a.record == b.record and a.body == b.body


def test_fixed_offset_and_degenerate_ranges() -> None:
    d = Domain(offset=(0.3, -0.1), dz=(0.09, 0.09), drift_prob=1.0, drift_distance=(0.2, 0.2))
    draw = sample(d, np.random.default_rng(0), make_params("standard"), 0.4, MotionParams())
    np.testing.assert_array_equal(draw.offset, [0.3, -0.1])
    assert draw.record["dz"] == 0.09
    assert draw.drift is not None
    assert math.hypot(draw.drift.dx, draw.drift.dy) == pytest.approx(0.2)


@pytest.mark.parametrize("bad, match", [
    (dict(dz=(0.1, -0.1)), r"domain.dz=\[0.1, -0.1\]"),
    (dict(yaw=(0.0, math.nan)), "domain.yaw"),
    (dict(body={"height": (2.0, 1.0)}), "domain.body.height"),
    (dict(body={"wings": (0.0, 1.0)}), "domain.body.wings is not a body parameter"),
    (dict(amplitude=(0.0, 0.9)), "domain.amplitude"),
    (dict(drift_prob=1.5), "domain.drift_prob"),
    (dict(drift_prob=0.5, drift_steps=(2, 10)), "domain.drift_steps"),
])
def test_validate_names_the_bad_key(bad: dict, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        Domain(**bad).validate(10)


def test_from_dict_turns_lists_into_ranges_and_refuses_unknown_keys() -> None:
    d = from_dict({"name": "x", "dz": [0.0, 0.1], "body": {"height": [1.6, 1.7], "mass": None},
                   "drift_steps": [1, 3]})
    assert d.dz == (0.0, 0.1) and d.body == {"height": (1.6, 1.7)} and d.drift_steps == (1, 3)
    with pytest.raises(ValueError, match="domain.colour is not a domain key"):
        from_dict({"colour": 1})
    assert set(BODY_KEYS) == {f.name for f in dataclasses.fields(make_params("standard"))}


def test_drift_offset_builds_up_smoothly() -> None:
    drift = Drift(step=3, dx=0.12, dy=-0.05, duration=1.0)
    np.testing.assert_array_equal(drift.offset(-0.5), [0.0, 0.0, 0.0])
    np.testing.assert_allclose(drift.offset(0.5), [0.06, -0.025, 0.0])
    np.testing.assert_allclose(drift.offset(3.0), [0.12, -0.05, 0.0])


def test_env_applies_the_drift_at_its_step() -> None:
    """With a drift every episode, the person ends displaced by the drift; without, not."""
    domain = Domain(drift_prob=1.0, drift_distance=(0.15, 0.15), drift_steps=(2, 2))
    env = HoldingEnv(motion="still", domain=domain)
    _, info = env.reset(seed=4)
    start = env.scene.humanoid_pose()[0]
    for t in range(10):
        _, _, _, _, info = env.step(np.zeros(14))
        if t == 1:  # before the drift's step the person has not moved sideways
            assert np.linalg.norm((env.scene.humanoid_pose()[0] - start)[:2]) < 0.02
    moved = env.scene.humanoid_pose()[0] - start
    d = info["domain"]
    np.testing.assert_allclose(moved[:2], [d["drift_dx"], d["drift_dy"]], atol=0.03)
    assert d["drift_step"] == 2.0
    env.close()


def test_env_rebuilds_the_scene_for_a_drawn_body() -> None:
    env = HoldingEnv(domain=Domain(body={"height": (1.5, 2.0)}))
    _, a = env.reset(seed=0)
    ha = env.scene.humanoid.height
    _, b = env.reset(seed=1)
    assert ha == a["domain"]["body_height"]
    assert env.scene.humanoid.height == b["domain"]["body_height"]
    assert ha != env.scene.humanoid.height
    env.close()


def test_paper_env_is_unchanged_by_the_domain_argument() -> None:
    """``domain=Domain()`` and no domain give the same episode, bit for bit."""
    a, b = HoldingEnv(), HoldingEnv(domain=Domain())
    oa, _ = a.reset(seed=9)
    ob, _ = b.reset(seed=9)
    for _ in range(3):
        act = np.full(14, 0.3)
        oa, ra, *_ = a.step(act)
        ob, rb, *_ = b.step(act)
        assert ra == rb
    for k in oa:
        np.testing.assert_array_equal(oa[k], ob[k])


# --- curriculum (Domain.at, HoldingEnv.set_difficulty) ------------------------------------------

STANDARD, WAVES = make_params("standard"), MotionParams()
PAPER_SQUARE = 0.4


def test_at_difficulty_one_is_the_domain_itself() -> None:
    assert WIDE.at(1.0, STANDARD, PAPER_SQUARE, WAVES) is WIDE


def test_at_difficulty_zero_is_the_paper_protocol() -> None:
    """Every wide range holds the paper's value, so at 0 nothing is left to randomise: the
    square is the scenario's, no drift, and the draws are the paper domain's, draw for draw."""
    paper = WIDE.at(0.0, STANDARD, PAPER_SQUARE, WAVES)
    assert paper.square is None and paper.drift_prob == 0.0
    assert paper.body == {} and paper.name == "wide"
    assert (paper.dz, paper.yaw, paper.roll, paper.pitch, paper.amplitude, paper.period) == \
        (None,) * 6
    for seed in range(5):
        a = sample(paper, np.random.default_rng(seed), STANDARD, PAPER_SQUARE, WAVES)
        b = sample(Domain(), np.random.default_rng(seed), STANDARD, PAPER_SQUARE, WAVES)
        assert a.record == b.record and a.body is STANDARD and a.drift is None
        assert a.condition == b.condition


def test_at_half_is_halfway_toward_the_paper_value() -> None:
    half = WIDE.at(0.5, STANDARD, PAPER_SQUARE, WAVES)
    assert half.square == pytest.approx(0.45)
    assert half.drift_prob == pytest.approx(0.25)
    assert half.drift_distance == WIDE.drift_distance  # only the probability is scaled
    assert half.dz == pytest.approx((-0.025, 0.025))
    assert half.pitch == pytest.approx((-0.25, 0.025))
    assert half.amplitude == pytest.approx((0.0625, 0.1325))  # toward 0.125 m
    assert half.period == pytest.approx((3.5, 5.0))  # toward 4 s
    h = STANDARD.height
    assert half.body["height"] == pytest.approx((h + 0.5 * (1.5 - h), h + 0.5 * (2.0 - h)))
    assert half.name == "wide" and half.drift_steps == WIDE.drift_steps


def test_at_clips_the_paper_value_into_the_range() -> None:
    """A range without the paper's value shrinks toward its nearest end, and stays a range at 0
    (the paper's value is not in the domain)."""
    d = Domain(dz=(0.02, 0.06), amplitude=(0.0, 0.1), body={"mass": (100.0, 120.0)},
               curriculum=0.5)
    at0, half = (d.at(x, STANDARD, PAPER_SQUARE, WAVES) for x in (0.0, 0.5))
    assert at0.dz == (0.02, 0.02) and at0.amplitude == (0.1, 0.1)
    assert at0.body == {"mass": (100.0, 100.0)}
    assert half.dz == pytest.approx((0.02, 0.04)) and half.amplitude == pytest.approx((0.05, 0.1))
    assert half.curriculum == 0.5


def test_at_keeps_the_floating_tilt_at_zero() -> None:
    floating = MotionParams(name="floating")
    d = Domain(roll=(-0.2, 0.2), pitch=(-0.5, 0.0)).at(0.0, STANDARD, PAPER_SQUARE, floating)
    assert d.roll is None and d.pitch is None  # the motion's own tilt, as in the paper


@pytest.mark.parametrize("bad", [-0.1, 1.5, math.nan])
def test_at_refuses_a_difficulty_outside_zero_one(bad: float) -> None:
    with pytest.raises(ValueError, match=r"^difficulty=.*allowed: 0 <= difficulty <= 1$"):
        WIDE.at(bad, STANDARD, PAPER_SQUARE, WAVES)


@pytest.mark.parametrize("bad, match", [
    (dict(curriculum=1.5), r"^domain.curriculum=1.5; allowed: 0 <= fraction <= 1"),
    (dict(curriculum=-0.2), r"^domain.curriculum=-0.2; allowed"),
    (dict(curriculum=math.nan), r"^domain.curriculum=nan; allowed"),
    (dict(curriculum=0.5, offset=(0.1, 0.0)), r"^domain.curriculum=0.5 with a fixed domain.off"),
])
def test_validate_names_a_bad_curriculum(bad: dict, match: str) -> None:
    with pytest.raises(ValueError, match=match) as info:
        Domain(**bad).validate(10)
    assert "\n" not in str(info.value)


def test_a_curriculum_is_no_randomisation_for_is_paper() -> None:
    assert Domain(curriculum=0.5).is_paper
    assert from_dict({"name": "wide", "curriculum": 0.5}).curriculum == 0.5


def test_set_difficulty_changes_the_next_episodes_draws() -> None:
    """At 0 a wide env draws the standard body, no tilt, no drift and the paper's square; back
    at 1 the full domain again; the difficulty is recorded with a curriculum only."""
    env = HoldingEnv(domain=dataclasses.replace(WIDE, curriculum=0.5))
    assert env.difficulty == 1.0
    env.set_difficulty(0.0)
    for seed in range(3):
        _, info = env.reset(seed=seed)
        d = info["domain"]
        assert d["difficulty"] == 0.0
        assert d["body_height"] == STANDARD.height and d["body_mass"] == STANDARD.mass
        assert d["roll"] == d["pitch"] == d["yaw"] == d["dz"] == 0.0
        assert d["amplitude"] == WAVES.amplitude and d["period"] == WAVES.period
        assert d["drift_step"] == -1.0
        assert max(abs(d["offset_x"]), abs(d["offset_y"])) <= PAPER_SQUARE / 2
        assert env.scene.humanoid.height == STANDARD.height
    env.set_difficulty(1.0)
    _, info = env.reset(seed=0)
    assert info["domain"]["difficulty"] == 1.0 and info["domain"]["body_height"] != STANDARD.height
    with pytest.raises(ValueError, match="difficulty"):
        env.set_difficulty(2.0)
    env.close()
    plain = HoldingEnv(domain=WIDE)
    _, info = plain.reset(seed=0)
    assert "difficulty" not in info["domain"]  # no curriculum: the record is as before
    plain.close()


def test_difficulty_zero_env_reproduces_the_paper_env() -> None:
    """A wide env at difficulty 0 is the paper's env, observation for observation."""
    a, b = HoldingEnv(), HoldingEnv(domain=dataclasses.replace(WIDE, curriculum=1.0))
    b.set_difficulty(0.0)
    oa, ia = a.reset(seed=5)
    ob, ib = b.reset(seed=5)
    np.testing.assert_array_equal(ia["offset"], ib["offset"])
    for _ in range(2):
        oa, ra, *_ = a.step(np.full(14, 0.2))
        ob, rb, *_ = b.step(np.full(14, 0.2))
        assert ra == rb
    for k in oa:
        np.testing.assert_array_equal(oa[k], ob[k])
    a.close()
    b.close()


def test_noise_is_drawn_per_episode_last_and_recorded() -> None:
    """``Domain.noise`` draws σ once per episode after every other draw (so the other draws stay
    as without it), records it as ``noise_sigma`` and refuses a range outside [0, 1] m."""
    from wam.envs.domain import NOISE_KEY, Domain, sample
    from wam.sim.humanoid import PRESETS
    from wam.sim.motion import MotionParams

    body, motion = PRESETS["standard"], MotionParams()
    plain = sample(Domain(), np.random.default_rng(5), body, 0.4, motion)
    noisy = sample(Domain(noise=(0.1, 0.3)), np.random.default_rng(5), body, 0.4, motion)
    assert NOISE_KEY not in plain.record and plain.noise is None
    assert noisy.noise is not None and 0.1 <= noisy.noise <= 0.3
    assert noisy.record[NOISE_KEY] == noisy.noise
    np.testing.assert_array_equal(noisy.offset, plain.offset)
    assert noisy.phase == plain.phase
    sigmas = {sample(Domain(noise=(0.0, 0.3)), np.random.default_rng(s), body, 0.4, motion).noise
              for s in range(20)}
    assert len(sigmas) == 20
    for bad in ((-0.1, 0.2), (0.2, 0.1), (0.0, 1.5)):
        with pytest.raises(ValueError, match="domain.noise"):
            Domain(noise=bad).validate(10)


def test_env_applies_the_episode_noise() -> None:
    """An env whose domain draws σ perturbs its observation by that σ: a [0, 0] range sees what
    the noiseless env sees, a [0.3, 0.3] range does not."""
    from wam.envs.domain import Domain
    from wam.envs.holding import HoldingEnv

    clean = HoldingEnv(scenario="upright", obs="pos").reset(seed=3)[0]["positions"]
    zero = HoldingEnv(scenario="upright", obs="pos",
                      domain=Domain(noise=(0.0, 0.0))).reset(seed=3)[0]["positions"]
    noisy_env = HoldingEnv(scenario="upright", obs="pos", domain=Domain(noise=(0.3, 0.3)))
    noisy, info = noisy_env.reset(seed=3)
    np.testing.assert_array_equal(zero, clean)
    assert info["domain"]["noise_sigma"] == 0.3
    assert np.abs(noisy["positions"] - clean).max() > 0.05
