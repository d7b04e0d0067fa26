"""The reach search (``wam.protocols.reach``): whether any mirrored hold passes at a placement."""

from __future__ import annotations

import numpy as np
import pytest

from wam.envs.domain import Domain
from wam.envs.holding import HoldingEnv
from wam.envs.scripted import hold_pose
from wam.protocols.generalization import Condition
from wam.protocols.reach import MAX_PENETRATION, best_hold, condition_env, grid_reach, pose_linking
from wam.sim.baxter import mirror_arm
from wam.sim.humanoid import make_params
from wam.sim.motion import MotionParams


def still_env(offset: list[float]) -> HoldingEnv:
    env = HoldingEnv(body=make_params("standard"), motion=MotionParams(name="still"))
    env.reset(seed=0, options={"offset": offset})
    return env


def test_pose_linking_of_the_scripted_hold_at_the_centre() -> None:
    """At the square's centre the scripted pose is the kinematic optimum it was searched as:
    Γ_U 2.14 without penetration; the arms at rest (start pose) link nothing."""
    env = still_env([0.0, 0.0])
    linking, depth = pose_linking(env, hold_pose())
    assert linking == pytest.approx(2.1426, abs=1e-3) and depth <= MAX_PENETRATION
    rest, _ = pose_linking(env, env.start_qpos)
    assert rest < 0.5
    env.close()


def test_best_hold_is_never_worse_than_the_scripted_pose_and_is_deterministic() -> None:
    """30 cm farther the scripted pose links little (0.34 kinematically); a short search from
    it finds a much better mirrored pose within the penetration allowance, the same twice."""
    env = still_env([0.30, 0.0])
    start, _ = pose_linking(env, hold_pose())
    env.reset(seed=0, options={"offset": [0.30, 0.0]})
    first = best_hold(env, maxiter=4, popsize=6)
    env.reset(seed=0, options={"offset": [0.30, 0.0]})
    again = best_hold(env, maxiter=4, popsize=6)
    assert first == again
    assert first.linking > start + 0.3
    assert first.penetration < 2 * MAX_PENETRATION
    pose = np.array(first.pose)
    assert np.allclose(pose[7:], mirror_arm(pose[:7]))
    assert pose_linking(env, pose)[0] == pytest.approx(first.linking)
    env.close()


def test_grid_reach_searches_only_where_the_scripted_hold_fails() -> None:
    """The centre: the scripted hold passes, no search; 30 cm farther it does not, and the
    searched pose links more than the scripted one there."""
    grid = {"centre": Condition("centre", "interpolation", Domain(name="centre")),
            "far": Condition("far", "extrapolation", Domain(name="far", offset=(0.30, 0.0)))}
    out = grid_reach(grid, seed=0, maxiter=3)
    assert out["centre"]["scripted"] > 1.5 and out["centre"]["searched"] is None
    assert out["far"]["scripted"] < 1.5
    assert out["far"]["searched"] > out["far"]["scripted"]
    assert len(out["far"]["pose"]) == 14 and out["far"]["kind"] == "extrapolation"


def test_condition_env_is_still_without_drift_or_waves() -> None:
    """The reach env drops the condition's drift and waves but keeps its placement keys."""
    domain = Domain(name="d", drift_prob=1.0, amplitude=(0.1, 0.1), period=(2.0, 2.0),
                    dz=(0.05, 0.05))
    env = condition_env(domain)
    assert env.domain.drift_prob == 0.0 and env.domain.amplitude is None
    assert env.domain.dz == (0.05, 0.05)
    assert env.scene.motion_params.name == "still"
    env.close()
