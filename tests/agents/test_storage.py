"""Weights-only policy loading: a crafted ``data`` pickle never runs, anywhere we load a policy.

The committed W+L policy is rewritten with an extra ``data`` entry whose cloudpickle payload
touches a marker file when unpickled (``pathlib.Path.touch``, no shell). ``RecurrentPPO.load``
runs it (the check that the payload is real); ``wam``'s loaders — evaluate, deploy (API and
CLI), resume — never do, and still load the weights.
"""

from __future__ import annotations

import base64
import json
import pathlib
import pickle
import shutil
import zipfile
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pytest
import torch
from omegaconf import OmegaConf
from sb3_contrib import RecurrentPPO

from wam.agents import storage
from wam.agents.factory import env_kwargs, make_vec_env
from wam.agents.manifest import (
    check_manifest,
    read_manifest,
    resolve_policy,
    sha256_file,
    write_manifest,
)
from wam.agents.storage import (
    PolicyFileError,
    checkpoint_timesteps,
    load_model,
    load_run_policy,
    read_member,
)
from wam.config import load_run_config
from wam.runs.folders import find_run

if TYPE_CHECKING:
    from conftest import Cli, TinyRun

REPO = Path(__file__).resolve().parents[2]
SHIPPED = resolve_policy("upright-paper-wl")
RUN_FILES = ("config.yaml", "summary.json", "final_model.zip")


class _Touch:
    """Unpickles to ``Path.touch(marker)``: what an attacker's payload could do, harmlessly."""

    def __init__(self, marker: Path) -> None:
        self.marker = marker

    def __reduce__(self) -> tuple:
        return (pathlib.Path.touch, (pathlib.Path(self.marker),))


def rewrite_zip(src: Path, dest: Path, replace: dict[str, bytes]) -> Path:
    """Copy the zip ``src`` to ``dest`` with the entries of ``replace`` swapped in."""
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dest, "w") as zout:
        for item in zin.infolist():
            zout.writestr(item, replace.get(item.filename, zin.read(item.filename)))
    return dest


def evil_data(src: Path, marker: Path) -> bytes:
    """SB3's ``data`` JSON of ``src`` plus an entry whose serialized value touches ``marker``."""
    with zipfile.ZipFile(src) as z:
        data = json.loads(z.read("data"))
    payload = base64.b64encode(pickle.dumps(_Touch(marker))).decode()
    data["zz_payload"] = {":type:": "<class 'object'>", ":serialized:": payload}
    return json.dumps(data).encode()


def copy_run(src: Path, dest: Path) -> Path:
    dest.mkdir(parents=True)
    for name in RUN_FILES:
        shutil.copy(src / name, dest / name)
    return dest


@pytest.fixture
def evil_run(tmp_path: Path) -> tuple[Path, Path]:
    """A copy of the shipped W+L run whose zip carries the payload; returns (run, marker)."""
    marker = tmp_path / "pwned"
    run = copy_run(SHIPPED, tmp_path / "evil")
    rewrite_zip(SHIPPED / "final_model.zip", run / "final_model.zip",
                {"data": evil_data(SHIPPED / "final_model.zip", marker)})
    return run, marker


@pytest.fixture
def evil_weights(tmp_path: Path) -> tuple[Path, Path]:
    """A run whose ``policy.pth`` itself is a plain pickle carrying the payload."""
    marker = tmp_path / "pwned-weights"
    run = copy_run(SHIPPED, tmp_path / "evil-weights")
    rewrite_zip(SHIPPED / "final_model.zip", run / "final_model.zip",
                {"policy.pth": pickle.dumps(_Touch(marker))})
    return run, marker


def _obs_batch(model: RecurrentPPO, n: int, seed: int) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    return {k: rng.normal(size=(n, *s.shape)).astype(np.float32)
            for k, s in model.observation_space.spaces.items()}


def test_the_payload_is_real(evil_run: tuple[Path, Path]) -> None:
    """SB3's own loader runs the payload: the marker appears (so the tests below can fail)."""
    run, marker = evil_run
    RecurrentPPO.load(run / "final_model.zip", device="cpu")
    assert marker.exists()


def test_weights_only_load_gives_the_actions_of_sb3_load() -> None:
    cfg, model = load_run_policy(SHIPPED)
    ref = RecurrentPPO.load(SHIPPED / "final_model.zip", device="cpu")
    ours, theirs = model.policy.state_dict(), ref.policy.state_dict()
    assert list(ours) == list(theirs)
    assert all(torch.equal(ours[k], theirs[k]) for k in theirs)
    state_a = state_b = None
    starts = np.ones(4, dtype=bool)
    for step in range(5):
        obs = _obs_batch(model, 4, step)
        a, state_a = model.predict(obs, state=state_a, episode_start=starts, deterministic=True)
        b, state_b = ref.predict(obs, state=state_b, episode_start=starts, deterministic=True)
        np.testing.assert_array_equal(a, b)
        starts = np.zeros(4, dtype=bool)
    assert cfg.obs.name == "wl"


def test_evil_data_never_runs_in_the_api(evil_run: tuple[Path, Path]) -> None:
    from wam.deploy import HoldingController
    from wam.protocols.common import load_run

    run, marker = evil_run
    _, model = load_run(run)
    ctrl = HoldingController.load(run)
    ctrl_zip = HoldingController.load(run / "final_model.zip", run / "config.yaml")
    assert not marker.exists()
    obs = _obs_batch(model, 1, 0)
    ref = RecurrentPPO.load(SHIPPED / "final_model.zip", device="cpu")
    for m in (model, ctrl.model, ctrl_zip.model):
        np.testing.assert_array_equal(m.predict(obs, deterministic=True)[0],
                                      ref.predict(obs, deterministic=True)[0])


def test_evil_weights_are_refused_in_the_api(evil_weights: tuple[Path, Path]) -> None:
    from wam.deploy import HoldingController

    run, marker = evil_weights
    with pytest.raises(PolicyFileError, match="not a weights-only torch file"):
        load_run_policy(run)
    with pytest.raises(ValueError, match="policy.pth"):
        HoldingController.load(run)
    assert not marker.exists()


def _deploy_line() -> str:
    from wam.envs.holding import HoldingEnv
    from wam.sim.baxter import ARM_JOINTS, TORSO_HEIGHT

    env = HoldingEnv()
    env.reset(seed=3)
    scene = env.scene
    skeleton = {k: (v - np.array([0.0, 0.0, TORSO_HEIGHT])).tolist()
                for k, v in scene.humanoid_keypoints().items()}
    q = dict(zip(ARM_JOINTS, ((scene.lower + scene.upper) / 2).tolist(), strict=True))
    return json.dumps({"joint_angles": q, "skeleton": skeleton}) + "\n"


def test_deploy_cli_never_runs_the_payload(cli: Cli, evil_run: tuple[Path, Path],
                                           evil_weights: tuple[Path, Path]) -> None:
    run, marker = evil_run
    proc = cli("deploy", "--policy", str(run), input=_deploy_line())
    assert proc.returncode == 0, proc.stderr
    assert "joint_targets" in json.loads(proc.stdout.splitlines()[0])
    assert not marker.exists()
    run, marker = evil_weights
    proc = cli("deploy", "--policy", str(run), input=_deploy_line())
    assert proc.returncode == 2 and proc.stdout == ""
    assert len(proc.stderr.splitlines()) == 1
    assert proc.stderr.startswith("error: cannot load the policy: ")
    assert not marker.exists()


def test_evaluate_cli_never_runs_the_payload(cli: Cli, evil_run: tuple[Path, Path],
                                             evil_weights: tuple[Path, Path]) -> None:
    args = ("protocols=[success]", "batches=1", "episodes=1", "n_envs=1")
    run, marker = evil_run
    proc = cli("evaluate", f"run_dir='{run}'", *args)
    assert proc.returncode == 0, proc.stderr
    assert (run / "eval" / "success.csv").exists() and not marker.exists()
    run, marker = evil_weights
    proc = cli("evaluate", f"run_dir='{run}'", *args)
    assert proc.returncode == 2
    assert len(proc.stderr.splitlines()) == 1 and proc.stderr.startswith("error: ")
    assert not (run / "eval").exists() and not marker.exists()


@pytest.mark.repeat
def test_transport_cli_refuses_evil_weights(cli: Cli, evil_weights: tuple[Path, Path]) -> None:
    run, marker = evil_weights
    proc = cli("transport", f"run_dir='{run}'", "episodes=1", "bodies=[standard]",
               "frames=false")
    assert proc.returncode == 2
    assert len(proc.stderr.splitlines()) == 1 and proc.stderr.startswith("error: ")
    assert not (run / "eval").exists() and not marker.exists()


def _resumable_copy(tiny_run: TinyRun, runs_root: Path) -> Path:
    """A copy of the tiny run cut back to its episode-16 checkpoint (no final model)."""
    run = runs_root / tiny_run.run_dir.relative_to(tiny_run.runs_root)
    shutil.copytree(tiny_run.run_dir, run, ignore=shutil.ignore_patterns("eval"))
    for name in ("summary.json", "final_model.zip"):
        (run / name).unlink()
    state = {"episodes": 16, "timesteps": 160, "wall_time": 1.0,
             "checkpoint": "episode_000016.zip"}
    (run / "checkpoints" / "state.json").write_text(json.dumps(state))
    return run


@pytest.mark.repeat
def test_resume_never_runs_the_payload(cli: Cli, tiny_run: TinyRun, tmp_path: Path) -> None:
    runs_root = tmp_path / "runs"
    run = _resumable_copy(tiny_run, runs_root)
    ckpt = run / "checkpoints" / "episode_000016.zip"
    marker = tmp_path / "pwned"
    evil = rewrite_zip(ckpt, tmp_path / "evil.zip", {"data": evil_data(ckpt, marker)})
    shutil.move(evil, ckpt)
    args = [a if not a.startswith("runs_root=") else f"runs_root={runs_root}"
            for a in tiny_run.args]
    proc = cli("run", *args)
    assert proc.returncode == 0, proc.stderr
    assert "resuming" in proc.stdout and (run / "summary.json").exists()
    assert not marker.exists()
    # a checkpoint whose weights are a pickle: one line, exit 2, no final model
    (run / "summary.json").unlink()
    (run / "final_model.zip").unlink()
    (run / "checkpoints" / "state.json").write_text(json.dumps(
        {"episodes": 16, "timesteps": 160, "wall_time": 1.0, "checkpoint": ckpt.name}))
    rewrite_zip(tiny_run.run_dir / "checkpoints" / ckpt.name, tmp_path / "w.zip",
                {"policy.pth": pickle.dumps(_Touch(marker))}).replace(ckpt)
    proc = cli("run", *args)
    assert proc.returncode == 2
    assert len(proc.stderr.splitlines()) == 1 and proc.stderr.startswith("error: cannot resume")
    assert not (run / "final_model.zip").exists() and not marker.exists()


def test_resume_equals_sb3_resume(tiny_run: TinyRun) -> None:
    """Loading a checkpoint for training (weights, optimizer, step count) and training on gives
    the same parameters as SB3's own ``RecurrentPPO.load``."""
    cfg = load_run_config(tiny_run.run_dir / "config.yaml")
    ckpt = tiny_run.run_dir / "checkpoints" / "episode_000016.zip"
    models = []
    for ours in (True, False):
        venv = make_vec_env(env_kwargs(cfg), cfg.algo.n_envs, 7, "dummy")
        if ours:
            model = load_model(cfg, ckpt, venv, None, optimizer=True, num_timesteps=160)
        else:
            model = RecurrentPPO.load(ckpt, env=venv, device="cpu")
        assert model.num_timesteps == 160
        model.learn(total_timesteps=cfg.algo.n_envs * cfg.algo.n_steps,
                    reset_num_timesteps=False)
        models.append(model)
        venv.close()
    a, b = (m.policy.state_dict() for m in models)
    assert all(torch.equal(a[k], b[k]) for k in b)
    assert models[0].num_timesteps == models[1].num_timesteps == 180
    assert models[0].policy.optimizer.param_groups[0]["lr"] == \
        models[1].policy.optimizer.param_groups[0]["lr"]


def test_read_member_refuses_bad_files(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    not_zip = tmp_path / "x.zip"
    not_zip.write_bytes(b"not a zip")
    with pytest.raises(PolicyFileError, match="not a readable zip"):
        read_member(not_zip, "policy.pth")
    with pytest.raises(PolicyFileError, match="no nothing.pth entry"):
        read_member(SHIPPED / "final_model.zip", "nothing.pth")
    monkeypatch.setattr(storage, "MAX_MEMBER_BYTES", 1000)
    with pytest.raises(PolicyFileError, match="at most 1000"):
        read_member(SHIPPED / "final_model.zip", "policy.pth")


def test_weights_that_do_not_fit_the_config_are_refused(tmp_path: Path) -> None:
    run = copy_run(SHIPPED, tmp_path / "r")
    cfg = OmegaConf.load(run / "config.yaml")
    cfg.algo.lstm_hidden_size = 64
    (run / "config.yaml").write_text(OmegaConf.to_yaml(cfg))
    with pytest.raises(PolicyFileError, match="do not fit the network"):
        load_run_policy(run)
    buf = tmp_path / "b.pth"
    torch.save({"a": 1}, buf)
    rewrite_zip(SHIPPED / "final_model.zip", run / "final_model.zip",
                {"policy.pth": buf.read_bytes()})
    with pytest.raises(PolicyFileError, match="state dict of tensors"):
        load_run_policy(run)


@pytest.mark.parametrize("state,ok", [({"timesteps": 160}, True), ({"timesteps": -1}, False),
                                      ({"timesteps": "160"}, False), ({}, False),
                                      ({"timesteps": True}, False)])
def test_checkpoint_timesteps(state: dict, ok: bool) -> None:
    if ok:
        assert checkpoint_timesteps(state) == 160
    else:
        with pytest.raises(PolicyFileError, match="timesteps"):
            checkpoint_timesteps(state)


def test_committed_manifest_pins_the_shipped_policies() -> None:
    records = read_manifest(REPO / "reports" / "policies.json")
    from wam.reproduce import EVAL_RUNS

    where = dict(zip(("upright-paper-wl", "horizontal-paper-wl-seed2", "upright-wide-wl"),
                     EVAL_RUNS, strict=True))
    # the chain's shipped runs, and the recipe's seed 0 (its own preset, run once)
    where["upright-recipe-wl"] = {"experiment": "recipe", "obs.name": "wl", "seed": 0}
    assert {r["name"]: r["run_dir"] for r in records} == {
        name: find_run(REPO / "reports" / "runs", w).relative_to(REPO).as_posix()
        for name, w in where.items()}
    assert all(r["rule"].startswith("seed 0") == (r["seed"] == 0) for r in records)
    assert check_manifest(REPO / "reports" / "policies.json", REPO,
                          published=REPO / "reports" / "runs") == []


def test_manifest_detects_swaps_and_unlisted_policies(tmp_path: Path) -> None:
    root = tmp_path
    runs = root / "reports" / "runs"
    run = copy_run(SHIPPED, runs / "a" / "seed=0")
    manifest = root / "policies.json"
    records = write_manifest(manifest, runs, root)
    assert records[0]["sha256"] == sha256_file(run / "final_model.zip")
    assert (records[0]["name"], records[0]["scenario"]) == ("upright-paper-wl", "upright")
    assert records[0]["domain"] == "paper" and records[0]["command"].startswith("python -m")
    data = json.loads(manifest.read_text())
    data["policies"][0]["domain"] = "extra fields are kept"
    manifest.write_text(json.dumps(data))
    assert check_manifest(manifest, root) == []
    copy = tmp_path / "copy"
    shutil.copytree(runs, copy)
    assert check_manifest(manifest, root, copy, runs) == []
    with (copy / "a" / "seed=0" / "final_model.zip").open("ab") as f:
        f.write(b"\0")
    problems = check_manifest(manifest, root, copy, runs)
    assert len(problems) == 1 and "sha256" in problems[0]
    copy_run(SHIPPED, runs / "b" / "seed=0")
    assert any("not in the manifest" in p for p in check_manifest(manifest, root))
    manifest.write_text(json.dumps({"policies": [{"name": "x"}]}))
    with pytest.raises(ValueError, match="lacks 'run_dir'"):
        read_manifest(manifest)


def test_reproduce_check_refuses_a_swapped_policy(tmp_path: Path,
                                                  monkeypatch: pytest.MonkeyPatch,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    from wam.reproduce import check

    data = json.loads((REPO / "reports" / "policies.json").read_text())
    data["policies"][0]["sha256"] = "0" * 64
    manifest = tmp_path / "policies.json"
    manifest.write_text(json.dumps(data))
    monkeypatch.setattr(check, "MANIFEST", manifest)
    monkeypatch.setattr(check, "_run", lambda *a: pytest.fail("evaluated before the check"))
    assert check.check() == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and err.startswith("error: shipped policy does not match")


def test_resolve_policy_by_path_or_shipped_name(tmp_path: Path) -> None:
    """A path is taken as it is; a shipped name stands for its run folder; anything else is
    refused with one line that lists the names."""
    assert resolve_policy(tmp_path) == tmp_path
    manifest = REPO / "reports" / "policies.json"
    for record in read_manifest(manifest):
        assert resolve_policy(record["name"], manifest) == REPO / record["run_dir"]
        assert (REPO / record["run_dir"] / "final_model.zip").exists()
    assert "upright-paper-wl" in {r["name"] for r in read_manifest(manifest)}
    with pytest.raises(ValueError, match="neither a path nor a shipped policy.*upright-paper-wl"):
        resolve_policy("no-such-policy", manifest)
