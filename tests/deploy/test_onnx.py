"""ONNX export of the actor and the onnxruntime controller (``wam.deploy.export``,
``wam.deploy.onnx_policy``)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch as th

pytest.importorskip("onnx")
pytest.importorskip("onnxruntime")


from wam.agents.factory import env_kwargs  # noqa: E402
from wam.agents.manifest import resolve_policy  # noqa: E402
from wam.config import load_run_config  # noqa: E402
from wam.deploy import HoldingController  # noqa: E402
from wam.deploy.__main__ import main as deploy_main  # noqa: E402
from wam.deploy.export import export_actor, export_onnx  # noqa: E402
from wam.deploy.onnx_policy import FORMAT, METADATA_KEY, OnnxPolicy, parse_metadata  # noqa: E402
from wam.deploy.plausibility import ImplausibleSkeleton  # noqa: E402
from wam.envs.holding import HoldingEnv  # noqa: E402
from wam.sim.baxter import TORSO_HEIGHT  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
SHIPPED = {
    "upright": resolve_policy("upright-paper-wl"),
    "horizontal": resolve_policy("horizontal-paper-wl-seed2"),
}


@pytest.fixture(scope="module")
def exported(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """The two shipped policies exported once to ONNX."""
    root = tmp_path_factory.mktemp("onnx")
    return {name: _export(run, root / f"{name}.onnx") for name, run in SHIPPED.items()}


def _export(run: Path, out: Path) -> Path:
    export_onnx(run, out)
    return out


def _sim_inputs(env: HoldingEnv) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Joint angles and keypoints in Baxter's base frame, as a real system would measure."""
    scene = env.unwrapped.scene
    return scene.arm_qpos(), {k: v - np.array([0.0, 0.0, TORSO_HEIGHT])
                              for k, v in scene.humanoid_keypoints().items()}


@pytest.mark.parametrize("name", list(SHIPPED))
def test_onnx_and_torch_controllers_agree_over_whole_episodes(exported: dict[str, Path],
                                                             name: str) -> None:
    """Same joint targets (<= 1e-5 rad) at every step of three episodes; the env is driven by
    the torch controller's targets, both controllers see the same inputs. Where the
    plausibility gate refuses a skeleton (the shipped horizontal policy tips the lying person
    past 45 degrees in one of them) both refuse it at the same step and that episode ends."""
    run = SHIPPED[name]
    cfg = load_run_config(run / "config.yaml")
    torch_ctrl = HoldingController.load(run)
    onnx_ctrl = HoldingController.load(exported[name])
    assert (onnx_ctrl.scenario, onnx_ctrl.obs, onnx_ctrl.action_scale,
            onnx_ctrl.laplacian_graph, onnx_ctrl.action) == (
        torch_ctrl.scenario, torch_ctrl.obs, torch_ctrl.action_scale,
        torch_ctrl.laplacian_graph, torch_ctrl.action)
    assert onnx_ctrl.model.settings["max_steps"] == int(cfg.env.max_steps)
    env = HoldingEnv(**env_kwargs(cfg))
    scale, worst, steps, refused = float(cfg.env.action_scale), 0.0, 0, 0
    for seed in range(3):
        env.reset(seed=seed)
        torch_ctrl.reset()
        onnx_ctrl.reset()
        terminated = False
        while not terminated:
            q, skeleton = _sim_inputs(env)
            try:
                expected = torch_ctrl.step_array(q, skeleton)
            except ImplausibleSkeleton:  # the gate refuses: both alike, and the episode ends
                with pytest.raises(ImplausibleSkeleton):
                    onnx_ctrl.step_array(q, skeleton)
                refused += 1
                break
            got = onnx_ctrl.step_array(q, skeleton)
            worst = max(worst, float(np.abs(got - expected).max()))
            steps += 1
            _, _, terminated, _, _ = env.step(np.clip((expected - q) / scale, -1.0, 1.0))
    assert steps >= (3 - refused) * int(cfg.env.max_steps) and refused < 3
    assert worst <= 1e-5


def test_onnx_state_carries_over_and_reset_clears_it(exported: dict[str, Path]) -> None:
    """The LSTM state is an explicit input: a second step with the same inputs differs from
    the first, and after ``reset`` the first step's targets come back exactly."""
    ctrl = HoldingController.load(exported["upright"])
    env = HoldingEnv()
    env.reset(seed=1)
    q, skeleton = _sim_inputs(env)
    first = ctrl.step_array(q, skeleton)
    second = ctrl.step_array(q, skeleton)
    assert np.abs(second - first).max() > 1e-6
    ctrl.reset()
    np.testing.assert_array_equal(ctrl.step_array(q, skeleton), first)


def test_onnx_controller_does_not_import_torch(exported: dict[str, Path]) -> None:
    """Loading and stepping an .onnx policy works in a process where torch never loads."""
    code = (
        "import sys, json\n"
        "from wam.deploy import HoldingController\n"
        "from wam.envs.holding import HoldingEnv\n"
        "from wam.sim.baxter import TORSO_HEIGHT\n"
        "env = HoldingEnv(); env.reset(seed=0)\n"
        "sk = {k: (v - [0, 0, TORSO_HEIGHT]).tolist() for k, v in "
        "env.scene.humanoid_keypoints().items()}\n"
        f"c = HoldingController.load({str(exported['upright'])!r})\n"
        "t = c.step(env.scene.arm_qpos().tolist(), sk)\n"
        "print(json.dumps({'torch': 'torch' in sys.modules, 'n': len(t)}))\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=REPO, env={**os.environ, "MUJOCO_GL": "egl"}, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout.strip().splitlines()[-1]) == {"torch": False, "n": 14}


def test_metadata_carries_the_settings(exported: dict[str, Path]) -> None:
    import onnx

    model = onnx.load(str(exported["horizontal"]))
    meta = json.loads({p.key: p.value for p in model.metadata_props}[METADATA_KEY])
    cfg = load_run_config(SHIPPED["horizontal"] / "config.yaml")
    assert meta["format"] == FORMAT
    assert (meta["scenario"], meta["obs"], meta["action_scale"], meta["laplacian_graph"],
            meta["action"], meta["max_steps"]) == (
        "horizontal", "wl", float(cfg.env.action_scale), str(cfg.env.laplacian_graph), "delta",
        int(cfg.env.max_steps))
    assert meta["inputs"] == ["laplacian", "writhe"]
    assert [i.name for i in model.graph.input] == ["laplacian", "writhe", "h", "c"]
    assert [o.name for o in model.graph.output] == ["action", "h_out", "c_out"]


@pytest.mark.parametrize(("meta", "message"), [
    ({}, "has no 'wam' metadata"),
    ({METADATA_KEY: "{not json"}, "is not JSON"),
    ({METADATA_KEY: json.dumps({"format": FORMAT + 1})}, "format=2 is not supported"),
    ({METADATA_KEY: json.dumps({"format": FORMAT, "scenario": "upright"})}, "misses 'obs'"),
])
def test_bad_metadata_is_rejected(meta: dict[str, str], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        parse_metadata(meta, "x.onnx")


OLD_SETTINGS = {"scenario": "upright", "obs": "wl", "action_scale": 0.5,
                "laplacian_graph": "step", "max_steps": 10}
"""The settings of a file exported before ``action`` existed."""


def test_metadata_without_action_means_delta() -> None:
    old = {METADATA_KEY: json.dumps({"format": FORMAT, **OLD_SETTINGS, "inputs": ["writhe"]})}
    assert parse_metadata(old, "old.onnx")["action"] == "delta"
    new = {METADATA_KEY: json.dumps({"format": FORMAT, **OLD_SETTINGS, "action": "absolute",
                                     "inputs": ["writhe"]})}
    assert parse_metadata(new, "new.onnx")["action"] == "absolute"


@pytest.mark.parametrize("action", [None, "delta", "absolute"])
def test_exported_action_is_the_controllers(tmp_path: Path, action: str | None) -> None:
    """A file without ``action`` (an older export) runs delta actions; one with it, its own:
    the first step's targets are ``q + scale·a`` or ``q0 + a·(upper − lower)/2``."""
    torch_ctrl = HoldingController.load(SHIPPED["upright"])
    settings = dict(OLD_SETTINGS) if action is None else {**OLD_SETTINGS, "action": action}
    path = tmp_path / "p.onnx"
    export_actor(torch_ctrl.model.policy, settings, path)
    ctrl = HoldingController.load(path)
    assert ctrl.action == (action or "delta")
    env = HoldingEnv()
    env.reset(seed=4)
    q, skeleton = _sim_inputs(env)
    a, _ = ctrl.model.predict(ctrl.observe(q, skeleton), episode_start=np.array([True]))
    a = np.clip(np.asarray(a, dtype=float), -1.0, 1.0)
    assert np.abs(a).max() > 0.05  # large enough for the two rules to differ
    half = (ctrl.upper - ctrl.lower) / 2  # > action_scale for every joint
    expected = q + a * half if ctrl.action == "absolute" else q + 0.5 * a
    np.testing.assert_allclose(ctrl.step_array(q, skeleton, reset=True),
                               np.clip(expected, ctrl.lower, ctrl.upper), rtol=0, atol=1e-12)
    if ctrl.action == "absolute":
        np.testing.assert_array_equal(ctrl.policy_io.q0, q)


def test_onnx_policy_refuses_stochastic_actions(exported: dict[str, Path]) -> None:
    policy = OnnxPolicy(exported["upright"])
    obs = {k: np.zeros(s.shape, np.float32) for k, s in policy.observation_space.spaces.items()}
    with pytest.raises(ValueError, match="deterministic=False"):
        policy.predict(obs, deterministic=False)


def test_onnx_load_rejects_a_config(exported: dict[str, Path]) -> None:
    with pytest.raises(ValueError, match="carries its own settings"):
        HoldingController.load(exported["upright"], SHIPPED["upright"] / "config.yaml")


def test_export_cli(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The CLI writes the file; a bad --out or a missing run is one error line, exit 2, no
    file written."""
    out = tmp_path / "p.onnx"
    assert deploy_main(["export", "--policy", str(SHIPPED["upright"]), "--out", str(out)]) == 0
    assert out.is_file() and "exported" in capsys.readouterr().out
    assert deploy_main(["export", "--policy", str(SHIPPED["upright"]),
                        "--out", str(tmp_path / "p.txt")]) == 2
    assert capsys.readouterr().err.startswith("error: --out=")
    assert deploy_main(["export", "--policy", str(tmp_path / "nope"),
                        "--out", str(tmp_path / "q.onnx")]) == 2
    assert capsys.readouterr().err.startswith("error: cannot export the policy")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.onnx"]


def test_export_takes_a_shipped_policy_name(tmp_path: Path, capsys) -> None:
    """``--policy upright-paper-wl`` (reports/policies.json), as ``wam.deploy --policy`` and
    ``wam.evaluate`` accept it; the export is the same file as from the run folder; an unknown
    name is one line naming the known ones, exit 2, nothing written."""
    by_name, by_path = tmp_path / "name.onnx", tmp_path / "path.onnx"
    assert deploy_main(["export", "--policy", "upright-paper-wl", "--out", str(by_name)]) == 0
    assert "exported upright-paper-wl" in capsys.readouterr().out
    export_onnx(SHIPPED["upright"], by_path)
    assert OnnxPolicy(by_name).settings == OnnxPolicy(by_path).settings
    assert deploy_main(["export", "--policy", "no-such-policy",
                        "--out", str(tmp_path / "x.onnx")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "'no-such-policy'" in err and "upright-paper-wl" in err
    assert not (tmp_path / "x.onnx").exists()
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []  # no temp left


class _Normalised(th.nn.Module):
    """A features extractor with a per-key observation normaliser held as buffers, in front
    of the trained one (what an observation normaliser inside the extractor looks like)."""

    def __init__(self, inner: th.nn.Module, shapes: dict[str, tuple[int, ...]]) -> None:
        super().__init__()
        self.inner = inner
        gen = th.Generator().manual_seed(0)
        for key, shape in shapes.items():
            self.register_buffer(f"mean_{key}", 0.1 * th.randn(shape, generator=gen))
            self.register_buffer(f"std_{key}", 0.5 + th.rand(shape, generator=gen))

    def forward(self, obs: dict[str, th.Tensor]) -> th.Tensor:
        return self.inner({k: (v - getattr(self, f"mean_{k}")) / getattr(self, f"std_{k}")
                           for k, v in obs.items()})


def test_preprocessing_inside_the_features_extractor_is_exported(tmp_path: Path) -> None:
    """Buffers of the features extractor go into the graph: ONNX and ``predict`` agree over a
    sequence of observations with the normaliser, and differ from the plain policy."""
    torch_ctrl = HoldingController.load(SHIPPED["upright"])
    policy = torch_ctrl.model.policy
    shapes = {k: tuple(s.shape) for k, s in policy.observation_space.spaces.items()}
    plain = policy.pi_features_extractor
    wrapped = _Normalised(plain, shapes)
    policy.features_extractor = policy.pi_features_extractor = wrapped
    path = tmp_path / "norm.onnx"
    export_actor(policy, {"scenario": "upright", "obs": "wl", "action_scale": 0.5,
                          "laplacian_graph": "step", "max_steps": 10}, path)
    onnx_policy = OnnxPolicy(path)
    rng = np.random.default_rng(1)
    state_t = state_o = None
    worst = 0.0
    for t in range(5):
        obs = {k: rng.normal(0, 0.3, s).astype(np.float32) for k, s in shapes.items()}
        start = np.array([t == 0])
        a_t, state_t = torch_ctrl.model.predict(obs, state=state_t, episode_start=start,
                                                deterministic=True)
        a_o, state_o = onnx_policy.predict(obs, state=state_o, episode_start=start)
        worst = max(worst, float(np.abs(a_t - a_o).max()))
        policy.features_extractor = policy.pi_features_extractor = plain
        a_plain, _ = torch_ctrl.model.predict(obs, state=None, episode_start=np.array([True]),
                                              deterministic=True)
        policy.features_extractor = policy.pi_features_extractor = wrapped
        if t == 0:
            assert np.abs(a_plain - a_t).max() > 1e-3
    assert worst <= 1e-5
