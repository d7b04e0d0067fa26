"""Tests of the transport measure: mobile base, release, drag, lift, ``python -m wam.transport``."""

from __future__ import annotations

import shutil
import subprocess
from collections.abc import Callable
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import pandas as pd
import pytest

from wam.envs.holding import HoldingEnv
from wam.envs.scripted import ScriptedHold
from wam.sim.baxter import POSES
from wam.sim.humanoid import PRESETS
from wam.sim.motion import MotionParams
from wam.sim.transport import (
    DRAG_DAMPING,
    SEAT_HALF,
    TransportScene,
    TransportTrace,
    between_arms,
    drag_result,
    lift,
    lift_result,
    release,
    retreat,
    settle,
)
from wam.transport import COLUMNS, write_csv

SPAWN = POSES["spawn"]
Cli = Callable[..., subprocess.CompletedProcess]


def quoted(path: Path) -> str:
    """A path as a quoted Hydra value (run directories contain ``=``)."""
    return f"'{path}'"


def spawn_scene(motion: str = "still", task: str = "drag", phase: float = 0.0) -> TransportScene:
    """A transport scene of the standard body at the square's centre, arms at the spawn pose."""
    scene = TransportScene(PRESETS["standard"], "upright", MotionParams(name=motion), task=task)
    scene.reset(SPAWN, np.zeros(2), phase)
    return scene


def scripted_hold(task: str = "drag", lift_gravcomp: float = 0.0) -> tuple[HoldingEnv, dict]:
    """The scripted reference hold of a still standard body at the square's centre, run
    through the environment with a transport scene swapped in; returns env and final info."""
    env = HoldingEnv(body="standard", motion="still")
    env.scene = TransportScene.like(env.scene, task, lift_gravcomp)
    env.reset(seed=0, options={"offset": [0.0, 0.0]})
    policy = ScriptedHold(env.action_scale)
    info: dict = {}
    for _ in range(env.max_steps):
        _, _, terminated, _, info = env.step(policy(env.scene.arm_qpos()))
        if terminated:
            break
    return env, info


def test_transport_scene_compiles() -> None:
    scene = spawn_scene()
    m = scene.model
    assert m.nq == 14 + 7 + 2 and m.nu == 16
    for joint in ("base_slide_x", "base_slide_z"):
        assert m.jnt_type[m.joint(joint).id] == mujoco.mjtJoint.mjJNT_SLIDE
        assert m.jnt_bodyid[m.joint(joint).id] == m.body("base").id
    assert m.actuator_trnid[m.actuator("base_drive").id, 0] == m.joint("base_slide_x").id
    assert m.actuator_forcerange[m.actuator("base_drive").id].tolist() == [-2000.0, 2000.0]
    assert m.geom_bodyid[m.geom("pedestal").id] == m.body("base").id
    assert m.dof_damping[scene.h_qvel:scene.h_qvel + 3].tolist() == [DRAG_DAMPING] * 3
    assert len(scene.robot_geoms) == 16
    assert scene.move_arms(SPAWN).stable and scene.is_finite()
    np.testing.assert_allclose(scene.base_position(), [0.0, 0.0, 0.93], atol=2e-3)
    with pytest.raises(ValueError, match="task='fly'"):
        TransportScene(PRESETS["standard"], task="fly")


def test_retreat_moves_the_base_one_metre_back() -> None:
    scene = spawn_scene()
    release(scene)
    ctrl = scene.data.ctrl[scene.act_idx].copy()
    trace = retreat(scene, distance=1.0, duration=3.0)
    assert trace.t[-1] == pytest.approx(4.0, abs=0.01)
    assert trace.base_x[-1] - trace.base_x[0] == pytest.approx(-1.0, abs=0.02)
    assert np.all(np.diff(trace.base_x) < 1e-3)
    assert np.abs(trace.base[:, 2] - 0.93).max() < 0.01
    np.testing.assert_array_equal(scene.data.ctrl[scene.act_idx], ctrl)


def test_humanoid_follows_its_anchor_until_released() -> None:
    # Phase 0: the anchor rises from its mean to its crest at t = 1 s, then sinks to its
    # trough at t = 3 s.
    scene = spawn_scene(motion="waves", phase=0.0)
    z0 = scene.humanoid_pose()[0][2]
    settle(scene, 1.0)
    anchor = scene.data.mocap_pos[scene.anchor_mocap].copy()
    assert np.linalg.norm(scene.humanoid_pose()[0] - anchor) < 0.03
    assert scene.humanoid_pose()[0][2] - z0 > 0.1
    release(scene)
    assert scene.data.eq_active[scene.weld] == 0
    z1 = scene.humanoid_pose()[0][2]
    settle(scene, 2.0)
    sunk = scene.data.mocap_pos[scene.anchor_mocap][2]
    assert sunk < anchor[2] - 0.2
    assert scene.humanoid_pose()[0][2] > z1 - 0.05, "the released humanoid followed the anchor"
    assert scene.humanoid_pose()[0][2] - sunk > 0.2


def test_humanoid_not_held_is_left_behind() -> None:
    scene = spawn_scene()
    scene.move_arms(SPAWN)
    release(scene)
    result = drag_result(retreat(scene))
    assert result.robot_displacement == pytest.approx(1.0, abs=0.02)
    assert result.ratio < 0.3 and not result.held


def test_scripted_hold_drags_the_humanoid() -> None:
    env, info = scripted_hold()
    assert info["success"], info["linking"]
    release(env.scene)
    trace = retreat(env.scene)
    result = drag_result(trace)
    print(f"scripted hold, drag: Γ_U = {info['linking']:.2f}, ratio = {result.ratio:.2f}")
    assert result.ratio >= 0.8 and result.held
    assert result.humanoid_displacement == pytest.approx(trace.torso_x[0] - trace.torso_x[-1])


def test_lift_places_the_seat_and_scores_consistently() -> None:
    env, info = scripted_hold("lift")
    scene = env.scene
    assert info["success"]
    bottom = scene.thigh_bottom()
    release(scene)
    assert scene.model.body_gravcomp[scene.humanoid_body] == 0.0
    seat_top = scene.data.mocap_pos[scene.seat_mocap][2] + SEAT_HALF[2]
    assert seat_top == pytest.approx(max(bottom[2], 0.0), abs=1e-6)
    trace = lift(scene)
    result = lift_result(trace)
    print(f"scripted hold, lift at full weight: rise {result.humanoid_displacement:.3f} m, "
          f"seat contact lost {result.seat_contact_lost}, held {result.held}")
    assert trace.seat[0] > 0, "the released humanoid should sit on the seat"
    assert result.robot_displacement == pytest.approx(0.15, abs=0.01)
    assert result.held == (result.humanoid_displacement >= 0.10 and bool(result.seat_contact_lost)
                           and between_arms(trace))
    env.reset(seed=0)
    assert scene.model.body_gravcomp[scene.humanoid_body] == 1.0
    assert scene.data.eq_active[scene.weld] == 1


def test_lift_works_when_the_load_is_within_the_arms_torque() -> None:
    # Baxter's joint effort limits (s1 100 N·m, e1 50 N·m) cannot carry a 70 kg person; with
    # 60 % of the weight compensated the mechanism must lift the person off the seat.
    env, _ = scripted_hold("lift", lift_gravcomp=0.6)
    release(env.scene)
    result = lift_result(lift(env.scene))
    assert result.held and result.seat_contact_lost and result.humanoid_displacement >= 0.10


def _trace(torso_dx: float, origin_dz: float = 0.0) -> TransportTrace:
    """A two-sample synthetic trace: the robot backs 1 m, the humanoid ``torso_dx``."""
    base = np.array([[0.0, 0.0, 0.93], [-1.0, 0.0, 0.93]])
    torso = np.array([[0.65, 0.0, 0.87], [0.65 + torso_dx, 0.0, 0.87 + origin_dz]])
    origin = torso + np.array([0.0, 0.0, 0.28])
    return TransportTrace(np.array([0.0, 4.0]), base, torso, origin, np.zeros(2, dtype=int))


@pytest.mark.parametrize(("dx", "dz", "ratio", "held"), [
    (-1.0, 0.0, 1.0, True), (-0.85, 0.0, 0.85, True), (-1.15, 0.0, 1.15, True),
    (-0.7, 0.0, 0.7, False), (0.0, 0.0, 0.0, False), (-1.0, 0.5, 1.0, False),
])
def test_drag_scoring(dx: float, dz: float, ratio: float, held: bool) -> None:
    result = drag_result(_trace(dx, dz))
    assert result.ratio == pytest.approx(ratio) and result.held is held


def test_write_csv_keeps_other_tasks(tmp_path: Path) -> None:
    row = dict.fromkeys(COLUMNS, 0)
    path = tmp_path / "transport.csv"
    write_csv(path, pd.DataFrame([{**row, "task": "drag", "episode": 0}]))
    write_csv(path, pd.DataFrame([{**row, "task": "lift", "episode": 0}]))
    write_csv(path, pd.DataFrame([{**row, "task": "drag", "episode": 1}]))
    frame = pd.read_csv(path)
    assert list(frame.columns) == list(COLUMNS)
    assert sorted(zip(frame["task"], frame["episode"], strict=True)) == [("drag", 1), ("lift", 0)]


def test_cli_writes_transport_csv(tiny_run: Any, cli: Cli, tmp_path: Path) -> None:
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    for name in ("config.yaml", "final_model.zip", "summary.json"):
        shutil.copy(tiny_run.run_dir / name, run_dir / name)
    proc = cli("transport", f"run_dir={quoted(run_dir)}", "task=drag", "episodes=2",
               "bodies=[standard]", timeout=120)
    assert proc.returncode == 0, proc.stderr
    frame = pd.read_csv(run_dir / "eval" / "transport.csv")
    assert list(frame.columns) == list(COLUMNS)
    assert len(frame) == 2 and set(frame["task"]) == {"drag"} and set(frame["body"]) == {"standard"}
    assert set(frame["held"]) <= {0, 1} and set(frame["gamma_success"]) <= {0, 1}
    assert frame["robot_displacement"].dropna().between(0.98, 1.02).all()
    assert "standard:" in proc.stdout and "corr(Γ_U, held)" in proc.stdout
    assert (run_dir / "eval" / "transport_drag.png").exists()
    frames = run_dir / "eval" / "transport_drag_frames.png"
    assert frames.exists() or "warning: cannot render" in proc.stderr
    assert not list((run_dir / "eval").glob(".*tmp"))


def test_cli_bad_task_exits_2(cli: Cli, tmp_path: Path) -> None:
    proc = cli("transport", f"run_dir={quoted(tmp_path)}", "task=fly", timeout=60)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: task='fly'") and "drag, lift" in lines[0]
