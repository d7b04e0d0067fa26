"""``python -m wam.calibrate --out reports``: the scene's calibration, before any learning.

Runs the scripted reference hold (``wam.envs.scripted``), the zero action and a uniform random
policy on each body at the centre of the placement square, still and in waves, in both scenarios,
and writes ``calibration.json`` (final total linking per policy: mean, min, max; arm height above
the shoulders or the body's centre line; ``results`` is the upright scenario's Γ_U, ``horizontal``
the horizontal one's Γ_H, both with the paper's ``anchor`` water; ``water`` the same tables with
every other water model, ``water["buoyant"][scenario]``, ``wam.sim.water``; ``horizontal_height``
the scripted cradle's Γ_H on each still body placed higher or lower, per water model;
``cradle_lift`` the scripted cradle lifting each body out of still buoyant water;
``grid_reach`` the generalisation grid's conditions where the scripted hold does not pass,
with the best hold a search finds there, ``wam.protocols.reach``) and
``calibration_holds.png`` (the scripted holds on the still bodies, one row per scenario, the
linking in the captions).

Opt-in (``--cradle-reach``, about 10 CPU-minutes more): ``cradle_reach``, whether any cradle
exists on each body lying still in buoyant water at each height the waves sweep — the scripted
cradle's physical Γ_H beside the best cradle a kinematic search finds
(``wam.protocols.reach.cradle_reach``). With ``--merge`` only that key is computed and merged
into the ``calibration.json`` already in ``--out``, every other key kept as it is.
"""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import OmegaConf

from wam.cli import CONF_DIR
from wam.commands import ArgumentParser
from wam.config import EnvConf
from wam.envs.holding import HoldingEnv
from wam.envs.reward import RewardParams
from wam.envs.scripted import scripted_policy
from wam.files import atomic_write_bytes, atomic_write_json
from wam.protocols.generalization import GRID_SEED, load_grid
from wam.protocols.reach import (
    CRADLE_MAXITER,
    CRADLE_POPSIZE,
    CRADLE_SPREAD,
    MAX_PENETRATION,
    SEARCH_SEED,
    cradle_reach,
    grid_reach,
    height_env,
)
from wam.provenance import git_commit, machine
from wam.sim.baxter import POSES
from wam.sim.humanoid import PRESETS
from wam.sim.motion import MotionParams
from wam.sim.scene import SCENARIOS
from wam.sim.transport_moves import arm_load, cradle_result, lift, release
from wam.sim.transport_scene import TransportScene
from wam.sim.water import WATER_MODES

POLICIES = ("scripted", "zero", "random")
ACTION_SCALE = EnvConf.action_scale
"""The env's default action scale (rad per unit action), used by the scripted lift."""
LINKING_SYMBOL = {"upright": "Γ_U", "horizontal": "Γ_H"}
GRID_CONFIG = CONF_DIR / "generalization" / "default.yaml"
"""The generalisation grid whose reach is calibrated (the one ``protocols=[generalization]``
evaluates by default)."""


def default_grid_reach() -> dict[str, Any]:
    """``wam.protocols.reach.grid_reach`` on the default generalisation grid, at the grid's seed."""
    return grid_reach(load_grid(OmegaConf.load(GRID_CONFIG).conditions), GRID_SEED)


def episode(env: HoldingEnv, policy: str, seed: int, rng: np.random.Generator) -> dict:
    """One centred episode of ``policy``; the final info."""
    script = scripted_policy(env.scenario, env.action_scale, env.start_qpos)
    env.reset(seed=seed, options={"offset": [0.0, 0.0]})
    info: dict[str, Any] = {}
    for _ in range(env.max_steps):
        if policy == "scripted":
            action = script(env.scene.arm_qpos())
        elif policy == "zero":
            action = np.zeros(14)
        else:
            action = rng.uniform(-1.0, 1.0, 14)
        _, _, _, _, info = env.step(action)
    return info


def calibrate(wave_episodes: int = 8, scenario: str = "upright",
              water: str = "anchor") -> dict[str, Any]:
    """Final total linking (Γ_U or Γ_H) statistics of each policy × body × motion in
    ``scenario`` with the ``water`` model (deterministic: fixed seeds)."""
    rng = np.random.default_rng(0)
    out: dict[str, Any] = {}
    for body in PRESETS:
        for motion in ("still", "waves"):
            env = HoldingEnv(scenario=scenario, body=body, motion=motion, water=water)
            n = wave_episodes if motion == "waves" else 1
            for policy in POLICIES:
                infos = [episode(env, policy, s, rng) for s in range(n)]
                g = np.array([i["linking"] for i in infos])
                out[f"{body}/{motion}/{policy}"] = {
                    "linking_mean": float(g.mean()), "linking_min": float(g.min()),
                    "linking_max": float(g.max()), "episodes": n,
                    "arm_height_max": float(max(i["z_r"] + i["z_l"] for i in infos)),
                }
            env.close()
    return out


HEIGHT_OFFSETS = (-0.12, -0.08, -0.04, -0.02, 0.0, 0.02, 0.04, 0.08, 0.12)
"""Shifts (m) of a still body's placement height at which the scripted hold is scored."""


def height_profile(scenario: str = "horizontal", water: str = "anchor") -> dict[str, Any]:
    """The scripted hold's final Γ on each still body placed ``HEIGHT_OFFSETS`` higher: how far
    the person may be from the height the hold was made for (the waves move it ±12.5 cm).
    Returns ``{body: {offset: Γ}}`` (offsets as text, metres)."""
    out: dict[str, Any] = {}
    for body in PRESETS:
        row = {}
        for dz in HEIGHT_OFFSETS:
            env = height_env(body, dz, scenario, water)
            row[f"{dz:+.2f}"] = float(episode(env, "scripted", 0,
                                              np.random.default_rng(0))["linking"])
            env.close()
        out[body] = row
    return out


CRADLE_WATER = "buoyant"
"""The water of the cradle search: the shipped horizontal policy's
(``sweeps/horizontal_buoyant_perceive_envs16.yaml``, ``env.water``)."""


def default_cradle_reach(maxiter: int = CRADLE_MAXITER, popsize: int = CRADLE_POPSIZE,
                         jobs: int = 1) -> dict[str, Any]:
    """``wam.protocols.reach.cradle_reach`` on every body at every ``HEIGHT_OFFSETS`` in
    ``CRADLE_WATER``, with the search's settings and the commit beside the table:
    ``{body: {offset: {...}}, "water", "budget", "max_penetration", "linking_ref",
    "git_commit"}``."""
    table = cradle_reach(HEIGHT_OFFSETS, water=CRADLE_WATER, maxiter=maxiter, popsize=popsize,
                         jobs=jobs)
    return {**table, "water": CRADLE_WATER,
            "budget": {"maxiter": maxiter, "popsize": popsize, "spread": CRADLE_SPREAD,
                       "seed": SEARCH_SEED},
            "max_penetration": MAX_PENETRATION,
            "linking_ref": RewardParams.linking_ref, "git_commit": git_commit()}


LIFT_HEIGHTS = (0.10, 0.15, 0.25)
"""Rises (m) of the robot's torso in the scripted cradle lift."""


def cradled_scene(body: str = "standard", task: str = "cradle") -> TransportScene:
    """A transport scene in buoyant still water after the scripted cradle hold (10 steps from
    the spawn pose, the env's action scale), the person at the square's centre."""
    scene = TransportScene(PRESETS[body], "horizontal", MotionParams(name="still"),
                           water="buoyant", task=task)
    scene.reset(POSES["spawn"], np.zeros(2), 0.0)
    script = scripted_policy("horizontal", ACTION_SCALE, POSES["spawn"])
    for _ in range(10):
        scene.move_arms(scene.arm_qpos() + ACTION_SCALE * script(scene.arm_qpos()))
    return scene


def cradle_lift_profile() -> dict[str, Any]:
    """The scripted cradle lifting a person out of still buoyant water: per body and torso rise
    (``LIFT_HEIGHTS``), the person's rise, whether it counts as held (≥ 0.10 m, between the
    arms), the share of the weight the arms carry at the end and the most loaded arm
    actuator's share of its effort limit (``wam.sim.transport_moves.arm_load``)."""
    out: dict[str, Any] = {}
    for body in PRESETS:
        before = arm_load(cradled_scene(body))[0]
        row: dict[str, Any] = {"arm_share_before": before}
        for height in LIFT_HEIGHTS:
            scene = cradled_scene(body)
            release(scene, freeze_arms=True)
            result = cradle_result(lift(scene, height=height))
            share, torque = arm_load(scene)
            row[f"{height:.2f}"] = {"rise": result.humanoid_displacement,
                                    "held": result.held, "arm_share": share,
                                    "torque_share": torque}
        out[body] = row
    return out


def holds_figure() -> bytes:
    """PNG of the scripted hold on each still body (needs offscreen OpenGL)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(SCENARIOS), len(PRESETS), figsize=(7.2, 5.2), dpi=200)
    for row, scenario in zip(axes, SCENARIOS, strict=True):
        for ax, body in zip(row, PRESETS, strict=True):
            env = HoldingEnv(scenario=scenario, body=body, motion="still",
                             render_mode="rgb_array")
            info = episode(env, "scripted", 0, np.random.default_rng(0))
            ax.imshow(env.render())
            ax.set_title(f"{scenario} {body}: {LINKING_SYMBOL[scenario]} = "
                         f"{info['linking']:.2f}", fontsize=7)
            ax.axis("off")
            env.close()
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    plt.close(fig)
    return buf.getvalue()


def print_cradle_reach(table: dict[str, Any]) -> None:
    """One line per body and height of ``default_cradle_reach``'s table."""
    for body in PRESETS:
        for offset, row in table.get(body, {}).items():
            print(f"cradle reach {body:8s} dz {offset} scripted Γ_H {row['scripted']:.2f}, "
                  f"best searched cradle {row['searched']:.2f} "
                  f"(penetration {1000 * row['penetration']:.1f} mm)")


def main(argv: list[str] | None = None) -> None:
    """CLI: write calibration.json and calibration_holds.png into ``--out``.

    Args:
        argv: the arguments (default ``sys.argv[1:]``).
    """
    parser = ArgumentParser(prog="python -m wam.calibrate", description=__doc__)
    parser.add_argument("--out", type=Path, default=Path("reports"))
    parser.add_argument("--cradle-reach", action="store_true",
                        help="also search for a cradle on each body at each height the waves "
                             "sweep (key cradle_reach; about 10 CPU-minutes more)")
    parser.add_argument("--merge", action="store_true",
                        help="with --cradle-reach: compute only cradle_reach and merge it into "
                             "the calibration.json already in --out, every other key kept")
    parser.add_argument("--jobs", type=int, default=1,
                        help="cradle searches at a time, one process each (default 1)")
    args = parser.parse_args(argv)
    target = args.out / "calibration.json"
    if args.merge and not args.cradle_reach:
        parser.error("--merge adds only the opt-in tables; give --cradle-reach")
    if args.merge and not target.is_file():
        parser.error(f"--merge needs an existing {target}")
    if args.merge:
        calibration = json.loads(target.read_text())
        calibration["cradle_reach"] = default_cradle_reach(jobs=args.jobs)
        atomic_write_json(target, calibration)
        print_cradle_reach(calibration["cradle_reach"])
        return
    args.out.mkdir(parents=True, exist_ok=True)
    results = {scenario: calibrate(scenario=scenario) for scenario in SCENARIOS}
    water = {mode: {scenario: calibrate(scenario=scenario, water=mode) for scenario in SCENARIOS}
             for mode in WATER_MODES if mode != "anchor"}
    heights = {mode: height_profile("horizontal", mode) for mode in WATER_MODES}
    lifts = cradle_lift_profile()
    reach = default_grid_reach()
    calibration = {"results": results["upright"], "horizontal": results["horizontal"],
                   "water": water, "horizontal_height": heights, "cradle_lift": lifts,
                   "grid_reach": reach}
    if args.cradle_reach:
        calibration["cradle_reach"] = default_cradle_reach(jobs=args.jobs)
    atomic_write_json(target, {**calibration, "git_commit": git_commit(), "machine": machine()})
    try:
        png = holds_figure()
    except Exception as err:  # no OpenGL: the numbers are still written
        print(f"warning: no picture: {err}")
    else:
        atomic_write_bytes(args.out / "calibration_holds.png", png)
    for scenario, table in results.items():
        for key, value in table.items():
            print(f"{scenario:10s} {key:28s} {LINKING_SYMBOL[scenario]} mean "
                  f"{value['linking_mean']:.2f} "
                  f"[{value['linking_min']:.2f}, {value['linking_max']:.2f}]")
    for name, row in reach.items():
        if row["searched"] is not None:
            print(f"grid reach {name:14s} scripted Γ_U {row['scripted']:.2f}, best searched "
                  f"pose {row['searched']:.2f}")
    if args.cradle_reach:
        print_cradle_reach(calibration["cradle_reach"])


if __name__ == "__main__":
    main()
