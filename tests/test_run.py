"""``python -m wam.run`` end to end: artefacts of a tiny run, skipping, determinism, resuming after
SIGINT / SIGTERM / kill -9, and the ``paper`` algorithm preset."""

from __future__ import annotations

import json
import math
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pandas as pd
import pytest
from conftest import TinyRun, printed_run_dir, run_cli
from omegaconf import OmegaConf

if TYPE_CHECKING:
    from conftest import Cli

EPISODE_FIELDS = ["episode", "timesteps", "reward_mean", "reward_sum", "final_linking", "success",
                  "wall_time", "offset_x", "offset_y", "phase", "dz", "yaw", "roll", "pitch",
                  "amplitude", "period", "drift_step", "drift_dx", "drift_dy", "body_height",
                  "body_shoulder_width", "body_torso_width", "body_torso_depth",
                  "body_upper_arm_length", "body_forearm_length", "body_arm_radius",
                  "body_arm_abduction", "body_mass"]
EVAL_FIELDS = ["episode", "linking", "success_rate", "n"]
STEPS = 10  # env.max_steps: every episode has exactly 10 steps
LINKING_REF = 1.5


def snapshot(root: Path) -> dict[str, tuple[int, bytes]]:
    """Every file below ``root`` with its modification time and content."""
    return {str(p.relative_to(root)): (p.stat().st_mtime_ns, p.read_bytes())
            for p in sorted(root.rglob("*")) if p.is_file()}


def copy_run(run_dir: Path, dest: Path) -> Path:
    """Copy a run directory (without any ``eval/`` folder) to ``dest``; return ``dest``."""
    shutil.copytree(run_dir, dest, ignore=shutil.ignore_patterns("eval"))
    return dest


def copied_run(tiny_run: TinyRun, tmp_path: Path) -> tuple[Path, list[str]]:
    """The tiny run copied to ``tmp_path/runs`` at its own relative path, and the training
    arguments that name the copy's runs root (so a rerun finds the copy)."""
    runs_root = tmp_path / "runs"
    run_dir = copy_run(tiny_run.run_dir, runs_root / tiny_run.run_dir.relative_to(
        tiny_run.runs_root))
    args = [a if not a.startswith("runs_root=") else f"runs_root={runs_root}"
            for a in tiny_run.args]
    return run_dir, args


# --- artefacts of a tiny run -------------------------------------------------------------------


def test_tiny_run_writes_config(tiny_run: TinyRun) -> None:
    cfg = OmegaConf.load(tiny_run.run_dir / "config.yaml")
    assert type(cfg.seed) is int and cfg.seed == 0
    assert cfg.runs_root == str(tiny_run.runs_root)
    assert (cfg.scenario.name, cfg.body.name, cfg.obs.name) == ("upright", "standard", "wl")
    assert cfg.train.episodes == 32 and cfg.algo.n_envs == 2 and cfg.algo.vec_env == "dummy"
    assert f"done: {tiny_run.run_dir}" in tiny_run.stdout


def test_tiny_run_writes_checkpoints(tiny_run: TinyRun) -> None:
    ckpt = tiny_run.run_dir / "checkpoints"
    state = json.loads((ckpt / "state.json").read_text())
    assert state["episodes"] == 32
    assert state["timesteps"] == 32 * STEPS
    assert state["checkpoint"] == "episode_000032.zip"
    assert (ckpt / state["checkpoint"]).stat().st_size > 0
    assert (ckpt / "episode_000016.zip").exists()
    assert state["wall_time"] > 0
    leftovers = [p.name for p in tiny_run.run_dir.rglob(".*") if p.is_file()]
    assert leftovers == [".lock"]  # the run's lock (wam.runs.lock), no temporary files


def test_tiny_run_writes_tensorboard_events(tiny_run: TinyRun) -> None:
    events = list((tiny_run.run_dir / "tb").rglob("events.out.tfevents.*"))
    assert events and all(e.stat().st_size > 0 for e in events)


def test_tiny_run_episode_log(tiny_run: TinyRun) -> None:
    frame = pd.read_csv(tiny_run.run_dir / "episodes.csv")
    assert list(frame.columns) == EPISODE_FIELDS
    assert frame["episode"].tolist() == list(range(1, 33))
    # Two lock-step envs finish episodes 2k-1 and 2k on the same step, at 2k episodes' worth
    # of timesteps; at every rollout boundary timesteps = 10 * episode.
    n_envs = 2
    expected = [STEPS * n_envs * math.ceil(e / n_envs) for e in frame["episode"]]
    assert frame["timesteps"].tolist() == expected
    even = frame[frame["episode"] % n_envs == 0]
    assert (even["timesteps"] == STEPS * even["episode"]).all()
    assert frame["reward_sum"].to_numpy() == pytest.approx(STEPS * frame["reward_mean"].to_numpy())
    assert set(frame["success"]) <= {0, 1}
    assert ((frame["final_linking"] > LINKING_REF).astype(int) == frame["success"]).all()
    assert frame["wall_time"].is_monotonic_increasing and (frame["wall_time"] >= 0).all()
    assert frame.notna().all().all()


def test_tiny_run_online_eval_log(tiny_run: TinyRun) -> None:
    frame = pd.read_csv(tiny_run.run_dir / "online_eval.csv")
    assert list(frame.columns) == EVAL_FIELDS
    assert frame["episode"].tolist() == [0, 16]
    assert (frame["n"] == 1).all()
    assert frame["success_rate"].between(0, 1).all()
    assert frame["linking"].notna().all()


def test_tiny_run_final_model_loads(tiny_run: TinyRun) -> None:
    from sb3_contrib import RecurrentPPO

    from wam.agents.policy import TopologyLstmPolicy

    model = RecurrentPPO.load(tiny_run.run_dir / "final_model.zip", device="cpu")
    assert isinstance(model.policy, TopologyLstmPolicy)
    assert set(model.observation_space.spaces) == {"writhe", "laplacian"}
    assert model.num_timesteps == 32 * STEPS


def test_tiny_run_summary(tiny_run: TinyRun) -> None:
    summary = json.loads((tiny_run.run_dir / "summary.json").read_text())
    assert 0.0 <= summary["success_rate"] <= 1.0
    assert summary["episodes"] == 32
    assert summary["timesteps"] == 32 * STEPS
    assert summary["final_eval_episodes"] == 4
    assert (summary["scenario"], summary["body"], summary["obs"], summary["seed"]) == (
        "upright", "standard", "wl", 0)
    assert isinstance(summary["git_commit"], str) and summary["git_commit"]
    assert isinstance(summary["machine"], str) and summary["machine"]
    assert {"wam", "torch", "mujoco", "stable-baselines3"} <= set(summary["versions"])
    assert summary["resumed_at_episodes"] == []  # trained in one go
    assert summary["wall_time_s"] > 0
    assert math.isfinite(summary["final_linking_mean"])
    assert summary["command"].startswith("python -m wam.run ")


def test_rerun_of_a_complete_run_skips_and_changes_nothing(cli: Cli, tiny_run: TinyRun) -> None:
    before = snapshot(tiny_run.run_dir)
    proc = cli("run", *tiny_run.args)
    assert proc.returncode == 0, proc.stderr
    assert f"skipped: {tiny_run.run_dir}" in proc.stdout
    assert snapshot(tiny_run.run_dir) == before
    assert sorted(p.name for p in tiny_run.runs_root.iterdir()) == ["default"]


# --- determinism -------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def other_runs(train_run: Callable[..., TinyRun], tmp_path_factory: pytest.TempPathFactory,
               ) -> dict[str, TinyRun]:
    """The tiny run again with its envs in subprocesses, and a short run with seed 1 (two at a
    time). The tiny run trained again as it is, in another runs_root: ``killed_early``."""
    root = tmp_path_factory.mktemp("other_runs")
    jobs = {"seed1": (root / "seed1", "seed=1", "train.episodes=4",
                      "train.final_eval_episodes=1"),
            "subproc": (root / "subproc", "algo.vec_env=subproc")}
    with ThreadPoolExecutor(max_workers=2) as pool:
        futures = {k: pool.submit(train_run, *args) for k, args in jobs.items()}
        return {k: f.result() for k, f in futures.items()}


def assert_same_results(a: TinyRun, b: TinyRun) -> None:
    """Two runs logged the same episodes (all but their wall times), online evaluations and
    final evaluation."""
    first, second = (pd.read_csv(r.run_dir / "episodes.csv") for r in (a, b))
    columns = [c for c in EPISODE_FIELDS if c != "wall_time"]
    pd.testing.assert_frame_equal(first[columns], second[columns], check_exact=True)
    assert (a.run_dir / "online_eval.csv").read_bytes() == (
        b.run_dir / "online_eval.csv").read_bytes()
    s1, s2 = (json.loads((r.run_dir / "summary.json").read_text()) for r in (a, b))
    assert (s1["success_rate"], s1["final_linking_mean"]) == (
        s2["success_rate"], s2["final_linking_mean"])


@pytest.fixture(scope="module")
def killed_early(tiny_run: TinyRun, tmp_path_factory: pytest.TempPathFactory) -> TinyRun:
    """The tiny run copied to another runs_root as if killed before its first checkpoint (logs,
    no checkpoint, no final model), then rerun: a second process trains the tiny run's config
    from scratch (the same seed, in another folder)."""
    root = tmp_path_factory.mktemp("killed_early")
    run_dir, args = copied_run(tiny_run, root)
    for name in ("summary.json", "final_model.zip"):
        (run_dir / name).unlink()
    shutil.rmtree(run_dir / "checkpoints")
    proc = run_cli("run", *args)
    assert proc.returncode == 0, proc.stderr
    return TinyRun(root / "runs", run_dir, tuple(args), proc.stdout, proc.stderr)


def test_same_seed_gives_identical_logs_and_summary(tiny_run: TinyRun,
                                                   killed_early: TinyRun) -> None:
    assert killed_early.runs_root != tiny_run.runs_root
    assert_same_results(tiny_run, killed_early)


def test_env_layout_changes_no_number_and_not_the_identity(
        tiny_run: TinyRun, other_runs: dict[str, TinyRun]) -> None:
    """Envs in subprocesses (``algo.vec_env=subproc``) or in the training process (the tiny
    run's ``dummy``): the same run folder, episodes, online evaluations, summary and weights."""
    import io
    import zipfile

    import torch

    sub = other_runs["subproc"]
    assert sub.run_dir.relative_to(sub.runs_root) == tiny_run.run_dir.relative_to(
        tiny_run.runs_root)
    assert "vec_env: subproc" in (sub.run_dir / "config.yaml").read_text()
    assert "vec_env: dummy" in (tiny_run.run_dir / "config.yaml").read_text()
    assert_same_results(tiny_run, sub)
    weights = []
    for run in (tiny_run, sub):
        with zipfile.ZipFile(run.run_dir / "final_model.zip") as z:
            weights.append(torch.load(io.BytesIO(z.read("policy.pth")), weights_only=True))
    assert weights[0].keys() == weights[1].keys()
    assert all(torch.equal(weights[0][k], weights[1][k]) for k in weights[0])


def test_different_seed_gives_different_logs(tiny_run: TinyRun,
                                             other_runs: dict[str, TinyRun]) -> None:
    other = other_runs["seed1"]
    assert other.run_dir.name == "seed=1"
    first = pd.read_csv(tiny_run.run_dir / "episodes.csv").head(4)
    second = pd.read_csv(other.run_dir / "episodes.csv")
    assert second["episode"].tolist() == first["episode"].tolist() == [1, 2, 3, 4]
    assert second["timesteps"].tolist() == first["timesteps"].tolist()
    assert set(first["reward_sum"]).isdisjoint(second["reward_sum"])
    assert set(first["final_linking"]).isdisjoint(second["final_linking"])


# --- resume ------------------------------------------------------------------------------------

RESUME_EPISODES = 96


def wait_for_checkpoint(state_path: Path, proc: subprocess.Popen, episodes: int,
                        timeout: float = 300) -> dict[str, Any]:
    """Poll ``state.json`` until it records at least ``episodes``; return it."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if state_path.exists():
            state = json.loads(state_path.read_text())
            if state["episodes"] >= episodes:
                return state
        assert proc.poll() is None, "training ended before the first checkpoint"
        time.sleep(0.05)
    raise AssertionError(f"no checkpoint with {episodes} episodes after {timeout} s")


def wait_for_run_dir(runs_root: Path, proc: subprocess.Popen, timeout: float = 300) -> Path:
    """The one run folder ``proc`` creates below ``runs_root`` (its name holds a hash)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        found = sorted(runs_root.glob("default/*/seed=0"))
        if found:
            return found[0]
        assert proc.poll() is None, "training ended before creating its folder"
        time.sleep(0.05)
    raise AssertionError(f"no run folder after {timeout} s")


@pytest.fixture(scope="module", params=["SIGINT", "SIGTERM", "SIGKILL"])
def resumed(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory,
            tiny_args: tuple[str, ...], wam_cmd: Callable[..., list[str]],
            wam_env: dict[str, str], repo_root: Path) -> dict[str, Any]:
    """A 96-episode run stopped by a signal after its first checkpoint, then resumed."""
    sig = getattr(signal, request.param)
    runs_root = tmp_path_factory.mktemp(f"resume_{request.param}")
    args = (f"runs_root={runs_root}", *tiny_args, f"train.episodes={RESUME_EPISODES}",
            "train.checkpoint_every=16")
    log = runs_root / "first.log"
    with log.open("w") as out:
        proc = subprocess.Popen(wam_cmd("run", *args), cwd=repo_root, env=wam_env, stdout=out,
                                stderr=subprocess.STDOUT, text=True)
        try:
            run_dir = wait_for_run_dir(runs_root, proc)
            seen = wait_for_checkpoint(run_dir / "checkpoints" / "state.json", proc, 16)
            proc.send_signal(sig)
            returncode = proc.wait(timeout=120)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
    stopped = json.loads((run_dir / "checkpoints" / "state.json").read_text())
    summary_after_stop = (run_dir / "summary.json").exists()
    second = subprocess.run(wam_cmd("run", *args), cwd=repo_root, env=wam_env,
                            capture_output=True, text=True, timeout=900)
    return {"signal": request.param, "returncode": returncode, "seen": seen, "stopped": stopped,
            "summary_after_stop": summary_after_stop, "first_log": log.read_text(),
            "second": second, "run_dir": run_dir}


@pytest.mark.slow
def test_signal_stops_the_run_with_a_checkpoint(resumed: dict[str, Any]) -> None:
    assert not resumed["summary_after_stop"], "the run finished before the signal"
    if resumed["signal"] == "SIGKILL":
        assert resumed["returncode"] == -signal.SIGKILL
        assert resumed["stopped"]["episodes"] >= 16
    else:
        assert resumed["returncode"] == 130, resumed["first_log"]
        assert resumed["stopped"]["episodes"] >= resumed["seen"]["episodes"]
        assert "interrupted at episode" in resumed["first_log"]
    run_dir = resumed["run_dir"]
    assert (run_dir / "checkpoints" / resumed["stopped"]["checkpoint"]).exists()


@pytest.mark.slow
def test_rerun_after_a_signal_completes_the_run(resumed: dict[str, Any]) -> None:
    second, run_dir = resumed["second"], resumed["run_dir"]
    assert second.returncode == 0, second.stderr
    assert f"resuming {run_dir} from episode {resumed['stopped']['episodes']}" in second.stdout
    episodes = pd.read_csv(run_dir / "episodes.csv")
    assert episodes["episode"].tolist() == list(range(1, RESUME_EPISODES + 1))
    evals = pd.read_csv(run_dir / "online_eval.csv")["episode"].tolist()
    assert evals[0] == 0
    assert all(a < b for a, b in zip(evals, evals[1:], strict=False))
    assert evals == list(range(0, RESUME_EPISODES, 16))
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["episodes"] == RESUME_EPISODES
    # a resumed run is not the uninterrupted one (fresh env seeds at the resume): it says so
    assert summary["resumed_at_episodes"] == [resumed["stopped"]["episodes"]]
    state = json.loads((run_dir / "checkpoints" / "state.json").read_text())
    assert state["episodes"] == 96 and state["resumed_at"] == summary["resumed_at_episodes"]


@pytest.mark.slow
def test_resumed_run_counts_only_completed_timesteps(resumed: dict[str, Any],
                                                     request: pytest.FixtureRequest) -> None:
    """After the resume, timesteps still equal 10 steps per episode of training."""
    run_dir = resumed["run_dir"]
    assert resumed["stopped"]["timesteps"] == STEPS * resumed["stopped"]["episodes"]
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["timesteps"] == STEPS * RESUME_EPISODES
    episodes = pd.read_csv(run_dir / "episodes.csv")
    even = episodes[episodes["episode"] % 2 == 0]
    assert (even["timesteps"] == STEPS * even["episode"]).all()


@pytest.mark.repeat
def test_rerun_completes_a_run_killed_during_its_final_evaluation(
        cli: Cli, tiny_run: TinyRun, tmp_path: Path) -> None:
    run_dir, args = copied_run(tiny_run, tmp_path)
    for name in ("summary.json", "final_model.zip"):
        (run_dir / name).unlink()
    proc = cli("run", *args)
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["episodes"] == 32
    assert (run_dir / "final_model.zip").exists()


THREADS_SCRIPT = """\
import runpy
import sys
import torch
print("default_threads", torch.get_num_threads())
sys.argv = ["wam.run", *sys.argv[1:]]
runpy.run_module("wam.run", run_name="__main__", alter_sys=True)
print("torch_threads", torch.get_num_threads())
"""


@pytest.mark.slow
def test_resumed_run_uses_train_torch_threads(tiny_run: TinyRun, tmp_path: Path,
                                              wam_env: dict[str, str], repo_root: Path) -> None:
    run_dir, args = copied_run(tiny_run, tmp_path)
    (run_dir / "summary.json").unlink()
    proc = subprocess.run([sys.executable, "-c", THREADS_SCRIPT, *args,
                           "train.torch_threads=1"], cwd=repo_root, env=wam_env,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "resuming" in proc.stdout
    if "default_threads 1\n" in proc.stdout:
        pytest.skip("torch uses one thread by default here: nothing to tell apart")
    assert "torch_threads 1\n" in proc.stdout


# --- the paper's algorithm preset --------------------------------------------------------------


@pytest.mark.repeat
def test_paper_algo_tiny_run(cli: Cli, tmp_path: Path) -> None:
    proc = cli("run", f"runs_root={tmp_path}", "train=smoke", "algo=paper",
               "train.final_eval_episodes=4")
    assert proc.returncode == 0, proc.stderr
    run_dir = printed_run_dir(proc.stdout)
    cfg = OmegaConf.load(run_dir / "config.yaml")
    assert (cfg.algo.name, cfg.algo.n_envs, cfg.algo.n_steps, cfg.algo.batch_size,
            cfg.algo.n_epochs, cfg.algo.vec_env) == ("paper", 1, 10, 10, 4, "dummy")
    assert cfg.algo.learning_rate == pytest.approx(1e-4)
    frame = pd.read_csv(run_dir / "episodes.csv")
    assert frame["episode"].tolist() == list(range(1, 33))
    assert (frame["timesteps"] == STEPS * frame["episode"]).all()
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["algo"] == "paper" and summary["episodes"] == 32
    assert 0.0 <= summary["success_rate"] <= 1.0


# --- identity: the whole config names the folder (issue #12 §2) --------------------------------


def test_another_config_is_another_folder(tiny_run: TinyRun,
                                          other_runs: dict[str, TinyRun]) -> None:
    """``train.episodes=4`` after 32 episodes trains a run of its own (it used to be skipped)."""
    short = other_runs["seed1"]
    assert short.run_dir.parent != tiny_run.run_dir.parent
    assert short.run_dir.parent.name.startswith(tiny_run.run_dir.parent.name.rsplit("-", 1)[0])
    assert json.loads((short.run_dir / "summary.json").read_text())["episodes"] == 4
    assert json.loads((tiny_run.run_dir / "summary.json").read_text())["episodes"] == 32


def test_config_yaml_names_identity_and_overrides(tiny_run: TinyRun) -> None:
    text = (tiny_run.run_dir / "config.yaml").read_text()
    lines = text.splitlines()
    assert lines[0].startswith(f"# run {tiny_run.run_dir.parent.name}: identity")
    assert lines[1] == f"# overrides: {' '.join(tiny_run.args)}"
    assert "train.episodes=32" in text.split("# differs from the defaults:")[1].split("\n\n")[0]


BAD_EXPERIMENTS = ("../../x", "a/b", "..", ".hidden")


@pytest.mark.parametrize("bad", [BAD_EXPERIMENTS[0], *(pytest.param(b, marks=pytest.mark.slow)
                                                       for b in BAD_EXPERIMENTS[1:])])
def test_experiment_with_a_path_separator_is_refused(cli: Cli, tmp_path: Path, bad: str) -> None:
    """A fresh interpreter each (seconds): the default suite keeps one, and
    ``test_experiment_with_a_path_separator_is_refused_in_the_precheck`` has every case."""
    runs_root = tmp_path / "runs"
    proc = cli("run", f"runs_root={runs_root}", f"experiment={bad}", "train=smoke")
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.count("\n") == 1 and proc.stderr.startswith(f"error: experiment='{bad}'")
    assert "no path separators" in proc.stderr
    assert not runs_root.exists() and sorted(tmp_path.iterdir()) == []


@pytest.mark.parametrize("bad", BAD_EXPERIMENTS)
def test_experiment_with_a_path_separator_is_refused_in_the_precheck(bad: str) -> None:
    """The same cases in-process: ``wam.run``'s precheck gives the one line the command prints
    after ``error: `` (and exits 2 on)."""
    from wam.cli import CommandLineError, precheck
    from wam.config import Config, register_configs, validate

    register_configs()
    with pytest.raises(CommandLineError) as info:
        precheck([f"runs_root={Path('/nonexistent')}", f"experiment={bad}", "train=smoke"],
                 "config", Config, validate)
    message = str(info.value)
    assert "\n" not in message and message.startswith(f"experiment='{bad}'")
    assert "no path separators" in message


def test_second_process_on_a_locked_run_exits_with_one_line(cli: Cli, tiny_run: TinyRun,
                                                            tmp_path: Path) -> None:
    from wam.runs.lock import BUSY_EXIT, run_lock

    run_dir, args = copied_run(tiny_run, tmp_path)
    (run_dir / "summary.json").unlink()
    before = snapshot(run_dir)
    with run_lock(run_dir):
        proc = cli("run", *args)
        after = snapshot(run_dir)
    assert proc.returncode == BUSY_EXIT
    assert proc.stderr.count("\n") == 1, proc.stderr
    assert proc.stderr.startswith(f"error: {run_dir} is in use by another process")
    assert {k: v for k, v in after.items() if k != ".lock"} == {
        k: v for k, v in before.items() if k != ".lock"}


def test_kill_before_the_first_checkpoint_reruns_clean(tiny_run: TinyRun,
                                                       killed_early: TinyRun) -> None:
    """A run with logs but no checkpoint (killed early) starts over: no duplicate CSV rows."""
    run_dir = killed_early.run_dir
    assert "resuming" not in killed_early.stdout
    episodes = pd.read_csv(run_dir / "episodes.csv")["episode"].tolist()
    assert episodes == list(range(1, 33))
    evals = pd.read_csv(run_dir / "online_eval.csv")["episode"].tolist()
    assert evals == sorted(set(evals))
    first = pd.read_csv(tiny_run.run_dir / "episodes.csv")
    again = pd.read_csv(run_dir / "episodes.csv")
    columns = [c for c in EPISODE_FIELDS if c != "wall_time"]
    pd.testing.assert_frame_equal(first[columns], again[columns], check_exact=True)


def test_a_folder_holding_another_config_is_refused(cli: Cli, tiny_run: TinyRun,
                                                    tmp_path: Path) -> None:
    run_dir, args = copied_run(tiny_run, tmp_path)
    (run_dir / "summary.json").unlink()
    config = run_dir / "config.yaml"
    config.write_text(config.read_text().replace("episodes: 32", "episodes: 33"))
    proc = cli("run", *args)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "is another config" in proc.stderr
