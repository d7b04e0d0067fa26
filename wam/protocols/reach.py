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

The horizontal scenario's cradle has two arms that meet different halves of the lying body, so
they are not mirrored: ``best_cradle`` runs the same search over all 14 joint angles, starting
from the scripted cradle (``wam.envs.scripted.cradle_pose``), and keeps it a cradle: a hold from
below, no arm point above the body's centre line between its sides (``above_body``, penalised
as penetration is), the criterion the scripted cradle was searched with. Without it the search
wraps the arms over the chest instead (an embrace from above, which the reward's arm-height
term penalises and which cannot carry the person). ``cradle_reach`` runs it on each
body, still, at each height the waves sweep (``wam.calibrate --cradle-reach``): the same
kinematic caveat holds — a pose above Γ_ref shows a cradle exists at that body height, none
found is evidence, not proof, that none does.
"""

from __future__ import annotations

import dataclasses
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from functools import partial
from multiprocessing import get_context
from typing import Any

import mujoco
import numpy as np
from scipy.optimize import differential_evolution

from wam.envs.domain import Domain
from wam.envs.holding import HoldingEnv
from wam.envs.scripted import cradle_pose, hold_pose, scripted_policy
from wam.sim.baxter import mirror_arm
from wam.sim.humanoid import PRESETS, make_params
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


ABOVE_SUBDIVISIONS = 8
"""Points per segment of an arm's skeleton curve where ``above_body`` measures its height."""


def above_body(env: HoldingEnv) -> float:
    """How far (m) the arms reach above a lying body's centre line between its sides: the
    highest point of either arm's skeleton curve (its segments subdivided
    ``ABOVE_SUBDIVISIONS`` times) whose x lies between the body's side curves, less the centre
    line's height; negative for a hold from below, ``-inf`` when no arm point is over the body.

    Reads the scene as it is (after ``pose_linking``); horizontal scenario only.
    """
    scene = env.scene
    human = scene.humanoid_curves()
    sides = np.concatenate([human["h_l"][:, 0], human["h_r"][:, 0]])
    lo, hi = float(sides.min()), float(sides.max())
    centre = float(scene.humanoid_pose()[0][2])
    t = np.linspace(0.0, 1.0, ABOVE_SUBDIVISIONS, endpoint=False)[None, :, None]
    highest = -np.inf
    for arm in scene.robot_curves().values():
        points = np.vstack([(arm[:-1, None, :] * (1.0 - t) + arm[1:, None, :] * t).reshape(-1, 3),
                            arm[-1:]])
        over = (points[:, 0] >= lo) & (points[:, 0] <= hi)
        if over.any():
            highest = max(highest, float(points[over, 2].max()))
    return highest - centre


def best_hold(env: HoldingEnv, maxiter: int = MAXITER, popsize: int = POPSIZE,
              seed: int = SEARCH_SEED, *, start: np.ndarray | None = None,
              mirrored: bool = True, from_below: bool = False,
              spread: float | None = None) -> Reach:
    """The arm pose of greatest kinematic Γ at the env's current placement.

    Starts from ``start`` (so the result scores at least as well as it in the search's
    objective: Γ less ``PENALTY`` per metre of penetration beyond ``MAX_PENETRATION``) and keeps
    the body where the env's last reset put it; the arms are left at the best pose.

    Args:
        env: an env after ``reset`` (a still body: the search does not step time).
        maxiter: generations of the differential evolution.
        popsize: its population size per dimension (scipy's ``popsize``).
        seed: its random seed (the result is deterministic given it).
        start: the 14 joint angles to start from (default: the scripted upright hold,
            ``hold_pose``); clipped to the joint ranges.
        mirrored: search the right arm's 7 angles with the left arm mirroring them (the upright
            hold); ``False``: all 14 angles, each arm on its own (the cradle).
        from_below: also lose ``PENALTY`` per metre the arms reach above the lying body's centre
            line between its sides (``above_body``): a hold from below (horizontal only).
        spread: ``None``: the first population is scipy's Latin hypercube over the joint ranges
            (with ``start`` in it); else it is ``start`` and poses drawn around it, normal with
            this standard deviation (rad) per joint, clipped to the ranges. The search still
            ranges over the whole joint ranges; it only starts near ``start``.
    """
    qpos = env.scene.data.qpos.copy()
    n = 7 if mirrored else 14
    lower, upper = env.scene.lower[:n], env.scene.upper[:n]
    bounds = list(zip(lower, upper, strict=True))

    def pose(x: np.ndarray) -> np.ndarray:
        return np.concatenate([x, mirror_arm(x)]) if mirrored else np.asarray(x)

    def loss(x: np.ndarray) -> float:
        env.scene.data.qpos[:] = qpos
        linking, depth = pose_linking(env, pose(x))
        excess = max(0.0, depth - MAX_PENETRATION)
        if from_below:
            excess += max(0.0, above_body(env))
        return -(linking - PENALTY * excess)

    first = hold_pose() if start is None else np.asarray(start, dtype=float)
    x0 = np.clip(first[:n], lower, upper)
    if spread is None:
        init: str | np.ndarray = "latinhypercube"
    else:
        draws = np.random.default_rng(seed).normal(x0, spread, (popsize * n - 1, n))
        init = np.vstack([x0, np.clip(draws, lower, upper)])
    result = differential_evolution(loss, bounds, seed=seed, maxiter=maxiter, popsize=popsize,
                                    tol=0.0, polish=False, init=init,
                                    x0=x0 if spread is None else None)
    env.scene.data.qpos[:] = qpos
    linking, depth = pose_linking(env, pose(result.x))
    return Reach(linking, depth, tuple(float(v) for v in pose(result.x)))


CRADLE_MAXITER = 120
"""Generations of the cradle search (``best_cradle``). On the stout body 4 cm high its best
objective is 1.60 after 100 generations, 1.65 after 125, 1.68 after 200 and 1.70 after 300; a
first population spread 0.8 rad, and a Latin hypercube over the joint ranges with 280 poses a
generation, end at 1.67 and 1.72 after 300 (docs/horizontal.md). 120 keeps the table of 27
searches at about 9 CPU-minutes; its Γ_H are lower bounds of the best cradle, within about
0.05 of it."""
CRADLE_POPSIZE = 10
"""Its population per dimension: 10 × 14 = 140 poses a generation (about 20 CPU-seconds a
search of 120 generations here)."""
CRADLE_SPREAD = 0.3
"""Standard deviation (rad) of the cradle search's first population around the scripted
cradle (``best_hold``'s ``spread``): a Latin hypercube over the whole joint ranges takes 300
generations of 280 poses to reach the same Γ_H."""


def best_cradle(env: HoldingEnv, maxiter: int = CRADLE_MAXITER, popsize: int = CRADLE_POPSIZE,
                seed: int = SEARCH_SEED) -> Reach:
    """The horizontal cradle of greatest kinematic Γ_H at the env's current placement:
    ``best_hold`` over all 14 joint angles (the two arms are not mirrored), from below
    (``from_below``), starting from the scripted cradle (``cradle_pose``) with the first
    population around it (``CRADLE_SPREAD``).

    Args:
        env: a horizontal env after ``reset`` (a still body).
        maxiter: generations of the differential evolution.
        popsize: its population size per dimension.
        seed: its random seed.
    """
    return best_hold(env, maxiter, popsize, seed, start=cradle_pose(), mirrored=False,
                     from_below=True, spread=CRADLE_SPREAD)


def height_env(body: str, dz: float, scenario: str = "horizontal",
               water: str = "anchor") -> HoldingEnv:
    """A still ``body`` placed ``dz`` (m) higher than the scenario's placement, in ``water``:
    the env of ``wam.calibrate.height_profile``."""
    return HoldingEnv(scenario=scenario, body=body, motion="still", water=water,
                      domain=Domain(name=f"dz{dz:+.2f}", dz=(dz, dz)))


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


def cradle_case(body: str, dz: float, water: str = "buoyant", maxiter: int = CRADLE_MAXITER,
                popsize: int = CRADLE_POPSIZE, seed: int = SEARCH_SEED) -> dict[str, Any]:
    """One row of ``cradle_reach``: ``body`` still, ``dz`` higher, in ``water``."""
    env = height_env(body, dz, water=water)
    scripted = scripted_linking(env, [0.0, 0.0], 0)
    env.reset(seed=0, options={"offset": [0.0, 0.0]})
    reach = best_cradle(env, maxiter=maxiter, popsize=popsize, seed=seed)
    above = above_body(env)
    env.close()
    return {"scripted": scripted, "searched": reach.linking, "penetration": reach.penetration,
            "above": above if np.isfinite(above) else None, "pose": list(reach.pose)}


def cradle_reach(offsets: tuple[float, ...], water: str = "buoyant",
                 maxiter: int = CRADLE_MAXITER, popsize: int = CRADLE_POPSIZE,
                 seed: int = SEARCH_SEED, bodies: tuple[str, ...] = tuple(PRESETS),
                 jobs: int = 1) -> dict[str, Any]:
    """Per body and still-body height offset: the scripted cradle's physical Γ_H and the best
    cradle ``best_cradle`` finds (kinematic Γ_H, penetration, pose), the body reset at the
    square's centre with seed 0 (as ``wam.calibrate.height_profile`` scores the scripted one).

    Args:
        offsets: the body's height shifts (m), e.g. ``wam.calibrate.HEIGHT_OFFSETS``.
        water: the water model (``buoyant``: the shipped horizontal policy's).
        maxiter: the search's generations.
        popsize: its population per dimension.
        seed: its random seed.
        bodies: the body presets.
        jobs: cases searched at a time, each in its own process (the result is the same).

    Returns:
        ``{body: {offset: {"scripted", "searched", "penetration", "above", "pose"}}}`` (offsets
        as text, metres, as in ``height_profile``; ``above``: ``above_body`` of the searched
        pose, ≤ 0 for a cradle from below).
    """
    cases = [(body, dz) for body in bodies for dz in offsets]
    search = partial(cradle_case, water=water, maxiter=maxiter, popsize=popsize, seed=seed)
    if jobs > 1:
        with ProcessPoolExecutor(jobs, mp_context=get_context("spawn")) as pool:
            rows = list(pool.map(search, *zip(*cases, strict=True)))
    else:
        rows = [search(body, dz) for body, dz in cases]
    out: dict[str, Any] = {body: {} for body in bodies}
    for (body, dz), row in zip(cases, rows, strict=True):
        out[body][f"{dz:+.2f}"] = row
    return out
