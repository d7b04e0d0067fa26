"""Reach: whether *any* hold passes at a placement, not just the scripted one.

The scripted reference hold (``wam.envs.scripted``) is one fixed pose, found for the standard
body at the square's centre. Its Γ at a generalisation condition says whether that pose holds
there, not whether some pose does: on the larger body (``e_large``) it reaches 0.89 while the
learned policies hold in nearly every episode. ``best_hold`` answers the second question the way
the scripted pose itself was found: a differential evolution over the right arm's seven joint
angles (the left arm mirrors it), maximising the kinematic Γ of the still body at the
condition's placement with at most ``MAX_PENETRATION`` of arm inside the body.

The search is kinematic (no contact forces, no path to the pose): a pose it finds above the
threshold shows that a hold exists there; finding none is evidence, not proof, that none does.
``grid_reach`` runs it on the upright conditions of a generalisation grid where the scripted
hold does not pass, for ``wam.calibrate``.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np
from scipy.optimize import differential_evolution

from wam.envs.domain import Domain
from wam.envs.holding import HoldingEnv
from wam.envs.scripted import HOLD_RIGHT, scripted_policy
from wam.sim.baxter import mirror_arm
from wam.sim.humanoid import make_params
from wam.sim.motion import MotionParams

MAX_PENETRATION = 0.005
"""Arm inside the body (m) a searched pose may have: the scripted poses' own allowance."""
PENALTY = 100.0
"""Γ lost per metre of penetration beyond ``MAX_PENETRATION`` in the search's objective."""
SEARCH_SEED = 0
MAXITER = 150
POPSIZE = 20


@dataclass(frozen=True)
class Reach:
    """The best pose a search found: its kinematic Γ, penetration (m) and 14 joint angles."""

    linking: float
    penetration: float
    pose: tuple[float, ...]


def pose_linking(env: HoldingEnv, pose: np.ndarray) -> tuple[float, float]:
    """Kinematic Γ and the deepest robot–body penetration (m) with the arms at ``pose``.

    The body stays where the env's last reset put it; the arms are set, not driven (positions
    only: ``mj_fwdPosition``). The scene's state is changed; reset the env before stepping it.

    Args:
        env: an env after ``reset``.
        pose: the 14 arm joint angles (right s0..w2, then left).
    """
    scene = env.scene
    m, d = scene.model, scene.data
    d.qpos[scene.qpos_idx] = pose
    mujoco.mj_fwdPosition(m, d)
    robot, human = set(scene.robot_geoms.tolist()), set(scene.humanoid_geoms.tolist())
    depth = 0.0
    for i in range(d.ncon):
        c = d.contact[i]
        g1, g2 = int(c.geom1), int(c.geom2)
        if (g1 in robot and g2 in human) or (g2 in robot and g1 in human):
            depth = max(depth, -float(c.dist))
    rep = env.build(scene.robot_curves(), scene.humanoid_curves())
    return float(rep.linking), depth


def best_hold(env: HoldingEnv, maxiter: int = MAXITER, popsize: int = POPSIZE,
              seed: int = SEARCH_SEED) -> Reach:
    """The mirrored arm pose of greatest kinematic Γ at the env's current placement.

    Starts from the scripted hold (so the result scores at least as well as it in the search's
    objective: Γ less the penetration penalty) and keeps the body where the env's last reset
    put it; the arms are left at the best pose.

    Args:
        env: an upright env after ``reset`` (a still body: the search does not step time).
        maxiter: generations of the differential evolution.
        popsize: its population size per dimension (scipy's ``popsize``).
        seed: its random seed (the result is deterministic given it).
    """
    qpos = env.scene.data.qpos.copy()
    bounds = list(zip(env.scene.lower[:7], env.scene.upper[:7], strict=True))

    def pose(right: np.ndarray) -> np.ndarray:
        return np.concatenate([right, mirror_arm(right)])

    def loss(right: np.ndarray) -> float:
        env.scene.data.qpos[:] = qpos
        linking, depth = pose_linking(env, pose(right))
        return -(linking - PENALTY * max(0.0, depth - MAX_PENETRATION))

    start = np.clip(HOLD_RIGHT, env.scene.lower[:7], env.scene.upper[:7])
    result = differential_evolution(loss, bounds, seed=seed, maxiter=maxiter, popsize=popsize,
                                    tol=0.0, polish=False, x0=start)
    env.scene.data.qpos[:] = qpos
    linking, depth = pose_linking(env, pose(result.x))
    return Reach(linking, depth, tuple(float(v) for v in pose(result.x)))


def condition_env(domain: Domain, env_kwargs: dict[str, Any] | None = None) -> HoldingEnv:
    """The reach env of a grid condition's domain: a still body, without drift or waves,
    otherwise the condition's keys.

    Args:
        domain: the condition's domain.
        env_kwargs: ``HoldingEnv`` arguments to start from (default: the paper's upright test
            body with the env's defaults); motion and domain are replaced.
    """
    still = dataclasses.replace(domain, drift_prob=0.0, amplitude=None, period=None)
    kwargs: dict[str, Any] = {"body": make_params("standard"), **(env_kwargs or {}),
                              "motion": MotionParams(name="still"), "domain": still}
    return HoldingEnv(**kwargs)


def fixed_offset(domain: Domain) -> list[float]:
    """Where a condition's reach is measured: its fixed offset, else the square's centre."""
    return list(domain.offset) if domain.offset is not None else [0.0, 0.0]


def scripted_linking(env: HoldingEnv, offset: list[float], seed: int) -> float:
    """Final Γ of the scripted reference hold, physically (the env stepped), from a reset at
    ``offset`` with ``seed``."""
    script = scripted_policy(env.scenario, env.action_scale, env.start_qpos)
    env.reset(seed=seed, options={"offset": offset})
    info: dict[str, Any] = {"linking": 0.0}
    for _ in range(env.max_steps):
        _, _, _, _, info = env.step(script(env.scene.arm_qpos()))
    return float(info["linking"])


def grid_reach(grid: dict[str, Any], seed: int, maxiter: int = MAXITER) -> dict[str, Any]:
    """Per condition of a grid (``wam.config.load_grid``): the scripted hold's physical Γ on the
    still body and, where it is not above the env's threshold, the searched pose.

    Args:
        grid: name → ``Condition``.
        seed: the reset seed of every condition (``wam.protocols.generalization.GRID_SEED``:
            the same body draw as ``reachable``).
        maxiter: the search's generations.

    Returns:
        ``{name: {"kind", "scripted", "searched", "penetration", "pose"}}``; the last three are
        ``None`` where the scripted hold passes (no search needed).
    """
    out: dict[str, Any] = {}
    for name, condition in grid.items():
        env = condition_env(condition.domain)
        offset = fixed_offset(condition.domain)
        row: dict[str, Any] = {"kind": condition.kind,
                               "scripted": scripted_linking(env, offset, seed),
                               "searched": None, "penetration": None, "pose": None}
        if row["scripted"] <= env.reward_params.linking_ref:
            env.reset(seed=seed, options={"offset": offset})
            reach = best_hold(env, maxiter=maxiter)
            row.update(searched=reach.linking, penetration=reach.penetration,
                       pose=list(reach.pose))
        env.close()
        out[name] = row
    return out
