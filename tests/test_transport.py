"""Tests of the transport measure: mobile base, release, drag, lift, ``python -m wam.transport``."""

from __future__ import annotations

import math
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
from wam.report.evalfiles import TRANSPORT_FRAMES
from wam.sim.baxter import POSES
from wam.sim.humanoid import PRESETS
from wam.sim.motion import MotionParams
from wam.sim.transport import (
    DRAG_DAMPING,
    LIFT_SELF_SUPPORT,
    LIFT_SQUEEZE,
    SEAT_HALF,
    SEAT_PRESS,
    TransportScene,
    TransportTrace,
    check_lift_shares,
    drag_result,
    lift,
    lift_result,
    release,
    retreat,
    settle,
)
from wam.transport import COLUMNS, LEGACY_COLUMNS, output_stem, write_csv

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


def scripted_hold(task: str = "drag", lift_gravcomp: float = 0.0,
                  lift_self_support: float = LIFT_SELF_SUPPORT) -> tuple[HoldingEnv, dict]:
    """The scripted reference hold of a still standard body at the square's centre, run
    through the environment with a transport scene swapped in; returns env and final info."""
    env = HoldingEnv(body="standard", motion="still")
    env.scene = TransportScene.like(env.scene, task, lift_gravcomp, lift_self_support)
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


def test_lift_release_seats_the_person_at_rest() -> None:
    env, info = scripted_hold("lift")
    scene = env.scene
    assert info["success"]
    assert scene.lift_self_support == LIFT_SELF_SUPPORT and scene.lift_weight_share == 0.5
    scene.data.qvel[scene.h_qvel + 2] = 0.2  # bobbing up at the release
    bottom = scene.thigh_bottom()
    release(scene, freeze_arms=True, squeeze=LIFT_SQUEEZE)
    assert scene.model.body_gravcomp[scene.humanoid_body] == pytest.approx(LIFT_SELF_SUPPORT)
    np.testing.assert_array_equal(scene.data.qvel[scene.h_qvel:scene.h_qvel + 6], 0.0)
    np.testing.assert_array_equal(scene.model.dof_damping[scene.h_qvel:scene.h_qvel + 6], 0.0)
    seat_top = scene.data.mocap_pos[scene.seat_mocap][2] + SEAT_HALF[2]
    assert seat_top == pytest.approx(bottom[2] + SEAT_PRESS, abs=1e-9)
    assert scene.seat_contacts() > 0, "the released humanoid should sit on the seat"
    env.reset(seed=0)
    assert scene.model.body_gravcomp[scene.humanoid_body] == 1.0
    assert scene.data.eq_active[scene.weld] == 1
    assert scene.model.dof_damping[scene.h_qvel] == DRAG_DAMPING


def test_seat_follows_thighs_below_the_floor_plane() -> None:
    # A wave trough can take a tall body's thighs below z = 0; the seat must still be under
    # them (the floor does not collide with the humanoid).
    scene = spawn_scene(task="lift")
    scene.data.qpos[scene.h_qpos + 2] -= 0.3
    mujoco.mj_forward(scene.model, scene.data)
    bottom = scene.thigh_bottom()
    assert bottom[2] < 0.0
    release(scene)
    assert scene.data.mocap_pos[scene.seat_mocap][2] + SEAT_HALF[2] == pytest.approx(
        bottom[2] + SEAT_PRESS)
    assert scene.seat_contacts() > 0


def _scripted_lift(self_support: float) -> tuple[TransportScene, TransportTrace, np.ndarray]:
    """The scripted hold lifted at ``self_support``; returns scene, trace and, per sample,
    which arm actuators were at their force limit."""
    env, info = scripted_hold("lift", lift_self_support=self_support)
    assert info["success"]
    release(env.scene, freeze_arms=True, squeeze=LIFT_SQUEEZE)
    saturated: list[np.ndarray] = []

    def at_limit(scene: TransportScene) -> None:
        force = scene.data.actuator_force[scene.act_idx]
        saturated.append(np.abs(force) >= 0.98 * scene.model.actuator_forcerange[scene.act_idx, 1])

    trace = lift(env.scene, callback=at_limit)
    return env.scene, trace, np.array(saturated)


def test_scripted_hold_lifts_at_the_default_self_support() -> None:
    scene, trace, saturated = _scripted_lift(LIFT_SELF_SUPPORT)
    result = lift_result(trace)
    print(f"scripted hold, lift at self-support {LIFT_SELF_SUPPORT}: rise "
          f"{result.humanoid_displacement:.3f} m, seat contact lost {result.seat_contact_lost}")
    assert trace.t[-1] == pytest.approx(3.5, abs=0.01), "the trace starts at the release"
    assert trace.seat[0] > 0
    assert result.robot_displacement == pytest.approx(0.15, abs=0.01)
    assert result.held and result.seat_contact_lost and result.humanoid_displacement >= 0.10
    assert not saturated[-1, [1, 8]].any(), "the shoulders (s1) carry half the weight"


def test_full_weight_saturates_the_shoulders_and_is_not_lifted() -> None:
    # The root cause of a failed full-weight lift: both s1 joints at their 100 N·m limit, the
    # arms bend down as the torso rises, the person stays on the seat.
    scene, trace, saturated = _scripted_lift(0.0)
    result = lift_result(trace)
    assert not result.held and not result.seat_contact_lost
    assert result.humanoid_displacement < 0.02
    assert saturated[-1, [1, 8]].all()
    rel = trace.origin - trace.base
    assert rel[-1, 2] - rel[0, 2] < -0.12, "the arms sag by about the lift height"


def test_person_not_held_is_not_lifted() -> None:
    scene = spawn_scene(task="lift")
    scene.move_arms(SPAWN)
    release(scene, freeze_arms=True, squeeze=LIFT_SQUEEZE)
    trace = lift(scene)
    result = lift_result(trace)
    assert trace.seat[0] > 0 and trace.seat[-1] > 0
    assert not result.held and result.humanoid_displacement < 0.02


def _lift_trace(rise: float, seat_end: int, origin_dz: float | None = None) -> TransportTrace:
    """A two-sample synthetic lift: the robot rises 0.15 m, the torso ``rise``."""
    base = np.array([[0.0, 0.0, 0.93], [0.0, 0.0, 1.08]])
    torso = np.array([[0.65, 0.0, 0.87], [0.65, 0.0, 0.87 + rise]])
    origin = torso + np.array([0.0, 0.0, 0.28])
    origin[1, 2] = origin[0, 2] + (0.15 if origin_dz is None else origin_dz)
    return TransportTrace(np.array([0.0, 3.5]), base, torso, origin, np.array([2, seat_end]))


@pytest.mark.parametrize(("rise", "seat_end", "dz", "held"), [
    (0.14, 0, None, True), (0.101, 0, None, True), (0.099, 0, None, False),
    (0.14, 1, None, False), (0.14, 0, -0.10, False),
])
def test_lift_scoring(rise: float, seat_end: int, dz: float | None, held: bool) -> None:
    result = lift_result(_lift_trace(rise, seat_end, dz))
    assert result.held is held and result.robot_displacement == pytest.approx(0.15)
    assert result.seat_contact_lost is (seat_end == 0)


def test_lift_shares_are_checked() -> None:
    with pytest.raises(ValueError, match="exceeds 1"):
        TransportScene(PRESETS["standard"], task="lift", lift_gravcomp=0.6, lift_self_support=0.5)
    with pytest.raises(ValueError, match="lift_self_support=-0.1"):
        check_lift_shares(0.0, -0.1)
    scene = spawn_scene(task="lift")
    with pytest.raises(ValueError, match="squeeze=1.5"):
        release(scene, freeze_arms=True, squeeze=1.5)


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


def _rows(task: str, episode: int, self_support: float = math.nan) -> pd.DataFrame:
    return pd.DataFrame([{**dict.fromkeys(COLUMNS, 0), "task": task, "episode": episode,
                          "self_support": self_support}], columns=list(COLUMNS))


def _stored(path: Path) -> list[tuple[str, int, float]]:
    frame = pd.read_csv(path)
    assert list(frame.columns) == list(COLUMNS)
    return sorted(zip(frame["task"], frame["episode"], frame["self_support"].fillna(-1),
                      strict=True))


def test_write_csv_keeps_other_tasks(tmp_path: Path) -> None:
    path = tmp_path / "transport.csv"
    write_csv(path, _rows("drag", 0))
    write_csv(path, _rows("lift", 0, 0.5))
    write_csv(path, _rows("drag", 1))
    assert _stored(path) == [("drag", 1, -1), ("lift", 0, 0.5)]


def test_write_csv_keeps_both_lift_supports(tmp_path: Path) -> None:
    path = tmp_path / "transport.csv"
    write_csv(path, _rows("drag", 0))
    write_csv(path, _rows("lift", 0, 0.5))
    write_csv(path, _rows("lift", 1, 0.0))
    assert _stored(path) == [("drag", 0, -1), ("lift", 0, 0.5), ("lift", 1, 0.0)]
    write_csv(path, _rows("lift", 2, 0.5))  # a rerun at the default replaces only its rows
    write_csv(path, _rows("drag", 3))
    assert _stored(path) == [("drag", 3, -1), ("lift", 1, 0.0), ("lift", 2, 0.5)]


def test_write_csv_reads_a_file_without_self_support(tmp_path: Path) -> None:
    path = tmp_path / "transport.csv"
    legacy = pd.DataFrame([{**dict.fromkeys(LEGACY_COLUMNS, 0), "task": task, "episode": k}
                           for k, task in enumerate(("drag", "lift"))])
    legacy.to_csv(path, index=False)
    write_csv(path, _rows("drag", 5))
    assert _stored(path) == [("drag", 5, -1), ("lift", 1, -1)]
    write_csv(path, _rows("lift", 6, 0.0))  # a lift of unknown load gives way to any new lift
    assert _stored(path) == [("drag", 5, -1), ("lift", 6, 0.0)]


@pytest.mark.parametrize(("task", "support", "stem"), [
    ("drag", math.nan, "transport_drag"), ("lift", LIFT_SELF_SUPPORT, "transport_lift"),
    ("lift", 0.0, "transport_lift-full"), ("lift", 0.6, "transport_lift-ss60"),
])
def test_output_stem(task: str, support: float, stem: str) -> None:
    assert output_stem(task, support) == stem
    assert TRANSPORT_FRAMES.match(f"{stem}_frames.png")


def copy_run(tiny_run: Any, tmp_path: Path) -> Path:
    """A copy of the tiny run (config, policy, summary) that a test may write ``eval/`` into."""
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    for name in ("config.yaml", "final_model.zip", "summary.json"):
        shutil.copy(tiny_run.run_dir / name, run_dir / name)
    return run_dir


def test_cli_writes_transport_csv(tiny_run: Any, cli: Cli, tmp_path: Path) -> None:
    run_dir = copy_run(tiny_run, tmp_path)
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


def test_cli_lift_records_the_self_support(tiny_run: Any, cli: Cli, tmp_path: Path) -> None:
    run_dir = copy_run(tiny_run, tmp_path)
    proc = cli("transport", f"run_dir={quoted(run_dir)}", "task=lift", "episodes=1",
               "bodies=[standard]", "lift_self_support=0.6", timeout=120)
    assert proc.returncode == 0, proc.stderr
    frame = pd.read_csv(run_dir / "eval" / "transport.csv")
    assert list(frame.columns) == list(COLUMNS)
    assert frame["task"].tolist() == ["lift"] and frame["self_support"].tolist() == [0.6]
    assert "self-support 0.6" in proc.stdout
    assert (run_dir / "eval" / "transport_lift-ss60.png").exists()
    frames = run_dir / "eval" / "transport_lift-ss60_frames.png"
    assert frames.exists() or "warning: cannot render" in proc.stderr
    assert not (run_dir / "eval" / "transport_lift_frames.png").exists()


def test_cli_bad_lift_shares_exit_2(cli: Cli, tmp_path: Path) -> None:
    proc = cli("transport", f"run_dir={quoted(tmp_path)}", "task=lift", "lift_self_support=0.8",
               "lift_gravcomp=0.5", timeout=60)
    assert proc.returncode == 2
    assert proc.stderr.strip().startswith("error: lift_self_support + lift_gravcomp = 1.3")
