"""Deployment safety: the plausibility gate and a JSON-lines stream that survives every line.

Uses the shipped W+L policies (``reports/runs``), no training.
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest
from conftest import subprocess_env, wam_command

from wam.agents.manifest import resolve_policy
from wam.deploy import HoldingController
from wam.deploy.__main__ import EXIT_BROKEN_PIPE, serve
from wam.deploy.plausibility import LIMITS, ImplausibleSkeleton, check_skeleton
from wam.envs.holding import HoldingEnv
from wam.sim.baxter import ARM_JOINTS, TORSO_HEIGHT
from wam.sim.humanoid import PRESETS

REPO = Path(__file__).resolve().parents[2]
UPRIGHT = resolve_policy("upright-paper-wl")
BASE = np.array([0.0, 0.0, TORSO_HEIGHT])


def sim_skeleton(env: HoldingEnv) -> dict[str, np.ndarray]:
    """The scene's keypoints in Baxter's base frame (what a calibrated sensor would give)."""
    return {k: v - BASE for k, v in env.scene.humanoid_keypoints().items()}


@pytest.fixture(scope="module")
def controller() -> HoldingController:
    return HoldingController.load(UPRIGHT)


@pytest.fixture(scope="module")
def good() -> tuple[dict[str, float], dict[str, np.ndarray]]:
    env = HoldingEnv()
    env.reset(seed=3)
    q = (env.scene.lower + env.scene.upper) / 2
    return dict(zip(ARM_JOINTS, q.tolist(), strict=True)), sim_skeleton(env)


@pytest.mark.parametrize("scenario,motion", [("upright", "waves"), ("upright", "still"),
                                             ("upright", "floating"), ("horizontal", "waves"),
                                             ("horizontal", "floating")])
@pytest.mark.parametrize("body", list(PRESETS))
def test_every_simulated_body_passes(scenario: str, motion: str, body: str) -> None:
    env = HoldingEnv(scenario=scenario, body=body, motion=motion)
    rng = np.random.default_rng(0)
    for seed in range(4):
        env.reset(seed=seed)
        for _ in range(4):
            check_skeleton(sim_skeleton(env), scenario)
            env.step(rng.uniform(-1, 1, 14))


@pytest.mark.parametrize("override", [
    {"height": 1.0}, {"height": 2.5}, {"shoulder_width": 0.2, "torso_width": 0.15},
    {"shoulder_width": 0.8}, {"upper_arm_length": 0.15}, {"upper_arm_length": 0.5},
    {"torso_width": 0.15}, {"torso_width": 0.55}])
@pytest.mark.parametrize("scenario", ["upright", "horizontal"])
def test_extreme_simulator_bodies_pass(scenario: str, override: dict) -> None:
    env = HoldingEnv(scenario=scenario, body={"name": "standard", **override}, motion="floating")
    env.reset(seed=1)
    check_skeleton(sim_skeleton(env), scenario)


def _mirror(s: dict) -> dict:
    out = dict(s)
    for part in ("shoulder", "elbow", "hip"):
        out[f"left_{part}"], out[f"right_{part}"] = s[f"right_{part}"], s[f"left_{part}"]
    return out


def _hips_above_neck(s: dict) -> dict:
    """Hips and neck mirrored in height about the shoulders: an upside-down torso."""
    z = (s["left_shoulder"][2] + s["right_shoulder"][2]) / 2
    flip = {k: np.array([v[0], v[1], 2 * z - v[2]]) for k, v in s.items()}
    return {k: flip[k] if k.endswith("hip") or k == "neck" else v for k, v in s.items()}


def _collinear(s: dict) -> dict:
    """Every keypoint on one line (y), at bone lengths that pass the length checks."""
    y = {"neck": 0.0, "left_shoulder": 0.2, "right_shoulder": -0.2, "left_elbow": 0.5,
         "right_elbow": -0.5, "left_hip": 0.65, "right_hip": 0.35}
    return {k: np.array([0.6, y[k], 0.2]) for k in s}


BAD = {
    "identical": (lambda s: {k: np.array([0.6, 0.0, 0.2]) for k in s}, "shoulder_width"),
    "collinear": (_collinear, "spine_shoulder_cos"),
    "100 m away": (lambda s: {k: v + [100.0, 0.0, 0.0] for k, v in s.items()}, "'x'"),
    "behind the robot": (lambda s: {k: v * [-1.0, 1.0, 1.0] for k, v in s.items()}, "'x'"),
    "1e-9 scale": (lambda s: {k: 1e-9 * v for k, v in s.items()}, "shoulder_width"),
    "millimetres": (lambda s: {k: 1000 * v for k, v in s.items()}, "millimetres"),
    "hips above neck": (_hips_above_neck, "upright_spine_cos"),
    "left and right swapped": (_mirror, "facing_cos"),
    "hips swapped": (lambda s: {**s, "left_hip": s["right_hip"], "right_hip": s["left_hip"]},
                     "hip_shoulder_cos"),
    "long arm": (lambda s: {**s, "left_elbow": s["left_shoulder"] + [0.0, 0.0, -0.9]},
                 "upper_arm"),
    "neck below shoulders": (lambda s: {**s, "neck": s["neck"] - [0.0, 0.0, 0.3]},
                             "neck_offset"),
}


@pytest.mark.parametrize("case", list(BAD))
def test_implausible_skeletons_are_refused(controller: HoldingController, good,
                                           case: str) -> None:
    q, skeleton = good
    edit, needle = BAD[case]
    bad = {k: np.asarray(v, dtype=float) for k, v in edit(skeleton).items()}
    with pytest.raises(ImplausibleSkeleton, match=needle) as info:
        check_skeleton(bad, "upright")
    assert str(info.value).startswith("implausible skeleton: ")
    assert "\n" not in str(info.value)
    controller.reset()
    first = controller.step_array(q, skeleton)
    with pytest.raises(ValueError, match="implausible skeleton"):
        controller.step(q, {k: v.tolist() for k, v in bad.items()})
    second = controller.step_array(q, skeleton)  # the failed step left the state untouched
    controller.reset()
    controller.step_array(q, skeleton)
    np.testing.assert_array_equal(controller.step_array(q, skeleton), second)
    assert not np.array_equal(first, second)


def test_limits_are_ranges() -> None:
    assert all(lo < hi for lo, hi in LIMITS.values())


def _line(q: dict, skeleton: dict, **extra: object) -> str:
    return json.dumps({"joint_angles": q, "skeleton": {k: np.asarray(v).tolist()
                                                         for k, v in skeleton.items()},
                       **extra})


def _stream(q: dict, skeleton: dict) -> bytes:
    ok = _line(q, skeleton, reset=True).encode()
    lost = _line(q, {k: [0.6, 0.0, 0.2] for k in skeleton}).encode()
    huge = _line({**q, "left_w2": 0}, skeleton).encode().replace(b'"left_w2": 0',
                                                                  b'"left_w2": ' + b"9" * 400)
    latin1 = _line(q, skeleton).encode().replace(b'"reset"', b'"r\xe9set"') + b"\xff"
    return b"\n".join([ok, lost, huge, latin1, b"", _line(q, skeleton).encode()]) + b"\n"


def test_serve_survives_every_line(controller: HoldingController, good) -> None:
    import io

    q, skeleton = good
    out, err = io.StringIO(), io.StringIO()
    assert serve(controller, io.BytesIO(_stream(q, skeleton)), out, err) == 0
    replies = [json.loads(r) for r in out.getvalue().splitlines()]
    assert len(replies) == 2 and all(list(r["joint_targets"]) == list(ARM_JOINTS)
                                     for r in replies)
    errors = err.getvalue().splitlines()
    assert [e.split(":")[1].strip() for e in errors] == ["line 2", "line 3", "line 4"]
    assert errors[0].startswith("error: line 2: implausible skeleton: ")
    assert "OverflowError" in errors[1] or "too large" in errors[1]
    assert "UTF-8" in errors[2]


def test_cli_survives_every_line(good) -> None:
    q, skeleton = good
    proc = subprocess.run(wam_command("deploy", "--policy", str(UPRIGHT)),
                          input=_stream(q, skeleton), capture_output=True, timeout=300,
                          cwd=REPO, env={**subprocess_env(), "LC_ALL": "C.UTF-8"})
    assert proc.returncode == 0, proc.stderr
    assert len(proc.stdout.decode().splitlines()) == 2
    errors = proc.stderr.decode().splitlines()
    assert len(errors) == 3 and errors[0].startswith("error: line 2: implausible skeleton: ")
    assert errors[2].startswith("error: line 4: not UTF-8")


def test_cli_stops_quietly_when_the_reader_goes(good) -> None:
    """``... | head -1``: exit 141, no traceback, no BrokenPipeError on stderr."""
    q, skeleton = good
    lines = ("\n".join([_line(q, skeleton)] * 200) + "\n").encode()
    proc = subprocess.Popen(wam_command("deploy", "--policy", str(UPRIGHT)), cwd=REPO,
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, env=subprocess_env())
    assert proc.stdin is not None and proc.stdout is not None and proc.stderr is not None
    proc.stdin.write(lines)
    proc.stdin.close()
    first = proc.stdout.readline()
    proc.stdout.close()  # what head -1 does after its line
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=300) == EXIT_BROKEN_PIPE, err
    assert "joint_targets" in json.loads(first)
    assert "Traceback" not in err and "BrokenPipe" not in err
