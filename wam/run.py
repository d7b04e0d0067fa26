"""``python -m wam.run``: one training run (or a sweep with ``-m``), resumable.

Writes ``runs/<experiment>/<scenario>-<body>-<obs>-sigma<σ>-<hash>/seed=<n>/`` (the hash of the
whole config but the seed: ``wam.runs.identity``): ``config.yaml`` (headed by the identity, the
overrides and what differs from the defaults), ``checkpoints/``, ``tb/`` (TensorBoard),
``episodes.csv``, ``online_eval.csv``, ``final_model.zip`` and, last and atomically,
``summary.json``. A run directory with a ``summary.json`` is complete and is skipped when the
command is repeated; one without it resumes from its last checkpoint (after Ctrl-C, SIGTERM or
kill -9), or starts clean when it has none. One process at a time holds a run folder
(``wam.runs.lock``): a second one exits with one line (exit code 75). ``summary.json`` records
``model_sha256``, the SHA-256 of ``final_model.zip``, which every later load checks
(``wam.agents.storage.verify_policy``).
"""

from __future__ import annotations

import json
import shutil
import signal
import sys
import time
from pathlib import Path
from typing import Any

import hydra
import numpy as np
import torch
from omegaconf import DictConfig
from stable_baselines3.common.vec_env import DummyVecEnv

from wam.agents.callbacks import TrainingMonitor, curriculum_difficulty
from wam.agents.factory import build_model, env_kwargs, make_vec_env
from wam.agents.logs import EVAL_FIELDS, episode_fields, truncate_csv
from wam.agents.rollout import run_episodes
from wam.agents.storage import (
    MODEL_FILE,
    MODEL_SHA_KEY,
    PolicyFileError,
    checkpoint_timesteps,
    load_model,
    sha256_file,
)
from wam.cli import run_checked
from wam.config import Config, ConfigError, register_configs, validate
from wam.envs.holding import HoldingEnv
from wam.files import atomic_path, atomic_write_json, atomic_write_text
from wam.provenance import cpu, git_commit, machine, versions
from wam.runs.folders import read_config
from wam.runs.identity import CONFIG_FILE, config_hash, config_text, run_dir_of
from wam.runs.lock import BUSY_EXIT, RunBusyError, run_lock

ONLINE_EVAL_SEED = 10_000
FINAL_EVAL_SEED = 1_000_000

register_configs()


PARTIAL = ("episodes.csv", "online_eval.csv", "final_model.zip", "checkpoints", "tb")
"""What a run writes before its summary; removed when a rerun finds no checkpoint to resume
from (a kill before the first checkpoint), so it starts clean instead of appending."""


def latest_checkpoint(run_dir: Path) -> tuple[Path, dict[str, Any]] | None:
    """The checkpoint named by ``checkpoints/state.json``, if it exists."""
    state_path = run_dir / "checkpoints" / "state.json"
    if not state_path.exists():
        return None
    state = json.loads(state_path.read_text())
    path = run_dir / "checkpoints" / state["checkpoint"]
    return (path, state) if path.exists() else None


class _StopFlag:
    """Turns SIGINT/SIGTERM into a polite request to stop after saving a checkpoint."""

    def __init__(self) -> None:
        self.requested = False
        signals = (signal.SIGINT, signal.SIGTERM)
        self._previous = {s: signal.signal(s, self._handle) for s in signals}

    def _handle(self, signum: int, frame: object) -> None:
        self.requested = True

    def restore(self) -> None:
        for s, handler in self._previous.items():
            signal.signal(s, handler)

    def __call__(self) -> bool:
        return self.requested


def claim_config(run_dir: Path, cfg: DictConfig, overrides: list[str] | None) -> None:
    """Write the run's ``config.yaml``, or check that the one there is this config.

    Raises:
        ConfigError: the folder holds another config (a hand-made folder or a hash collision).
    """
    path = run_dir / CONFIG_FILE
    if not path.exists():
        atomic_write_text(path, config_text(cfg, overrides))
        return
    try:
        theirs = config_hash(read_config(run_dir))
    except Exception as err:  # noqa: BLE001 - any unreadable config is one line
        raise ConfigError(f"{path} is unreadable ({str(err).splitlines()[0]}); move the folder "
                          "away and rerun") from None
    if theirs != config_hash(cfg):
        raise ConfigError(f"{path} is another config (identity {theirs}, this one "
                          f"{config_hash(cfg)}); move the folder away and rerun")


def start_clean(run_dir: Path) -> None:
    """Remove what a run killed before its first checkpoint left (``PARTIAL``)."""
    for name in PARTIAL:
        path = run_dir / name
        if path.is_dir():
            shutil.rmtree(path)
        else:
            path.unlink(missing_ok=True)


def train(cfg: DictConfig, overrides: list[str] | None = None) -> dict[str, Any] | None:
    """Train (or resume, or skip) the run of ``cfg``; return its summary, None if interrupted.

    Args:
        cfg: a validated config.
        overrides: the command-line overrides it was composed with (for ``config.yaml``).

    Raises:
        RunBusyError: another process holds the run folder.
        ConfigError: the run folder holds another config.
    """
    run_dir = run_dir_of(cfg)
    summary_path = run_dir / "summary.json"
    if summary_path.exists():
        print(f"complete already, skipped: {run_dir}")
        return json.loads(summary_path.read_text())
    run_dir.mkdir(parents=True, exist_ok=True)
    with run_lock(run_dir):
        if summary_path.exists():  # finished while we waited for the folder
            print(f"complete already, skipped: {run_dir}")
            return json.loads(summary_path.read_text())
        claim_config(run_dir, cfg, overrides)
        return _train(cfg, run_dir)


def _train(cfg: DictConfig, run_dir: Path) -> dict[str, Any] | None:
    """The training of ``train``, with the run folder locked and its config checked."""
    summary_path = run_dir / "summary.json"
    kwargs = env_kwargs(cfg)
    resume = latest_checkpoint(run_dir)
    if resume is None:
        start_clean(run_dir)
    done = resume[1]["episodes"] if resume else 0
    wall_offset = resume[1]["wall_time"] if resume else 0.0
    # A resumed run goes on deterministically, but its envs are seeded afresh at ``done`` and
    # its sampling restarts, so it is not the run an uninterrupted training gives: the summary
    # records where it was resumed.
    resumed_at = [*resume[1].get("resumed_at", []), done] if resume else []
    seed = int(cfg.seed)
    torch.set_num_threads(int(cfg.train.torch_threads))
    venv = make_vec_env(kwargs, cfg.algo.n_envs, seed * 100_003 + done, cfg.algo.vec_env)
    curriculum = float(cfg.domain.curriculum)
    noise = cfg.domain.noise is not None
    if curriculum > 0.0:  # before the first reset (learn's), which draws the first episodes
        venv.env_method("set_difficulty",
                        curriculum_difficulty(done, cfg.train.episodes, curriculum))
    if resume:
        model = load_model(cfg, resume[0], venv, str(run_dir / "tb"), optimizer=True,
                           num_timesteps=checkpoint_timesteps(resume[1]))
        for name, fields in (("episodes.csv", episode_fields(curriculum > 0.0, noise)),
                             ("online_eval.csv", EVAL_FIELDS)):
            truncate_csv(run_dir / name, fields, done)
        print(f"resuming {run_dir} from episode {done}")
    else:
        model = build_model(cfg, venv, str(run_dir / "tb"))
    eval_venv = DummyVecEnv([lambda: HoldingEnv(**kwargs)] * max(cfg.train.eval_episodes, 1))

    def online_eval() -> tuple[float, float, int]:
        records = run_episodes(model, eval_venv, ONLINE_EVAL_SEED, cfg.train.eval_episodes)
        return (float(np.mean([r.linking[-1] for r in records])),
                float(np.mean([r.success for r in records])), len(records))

    stop = _StopFlag()
    monitor = TrainingMonitor(
        run_dir, cfg.train.episodes, done, cfg.train.checkpoint_every, cfg.train.eval_every,
        online_eval if cfg.train.eval_episodes > 0 else None, wall_offset, stop,
        cfg.train.progress, curriculum, resumed_at, noise)
    remaining = (cfg.train.episodes - done) * cfg.env.max_steps
    try:
        if remaining > 0:
            model.learn(total_timesteps=remaining, callback=monitor,
                        reset_num_timesteps=not resume, tb_log_name="ppo")
    finally:
        stop.restore()
    if monitor.stopped_early:
        monitor.checkpoint()
        venv.close()
        print(f"interrupted at episode {monitor.rollout_start_episodes}; "
              f"rerun the same command to resume: {run_dir}", file=sys.stderr)
        return None
    train_wall = monitor.wall_time() if remaining > 0 else wall_offset
    if remaining > 0:
        monitor.rollout_start_episodes = cfg.train.episodes
        monitor.rollout_start_timesteps = model.num_timesteps
        monitor.checkpoint()
    with atomic_path(run_dir / MODEL_FILE) as tmp:
        model.save(tmp)
    model_sha256 = sha256_file(run_dir / MODEL_FILE)  # what loading checks (verify_policy)
    t0 = time.perf_counter()
    if curriculum > 0.0:  # the final evaluation is on the full domain
        venv.env_method("set_difficulty", 1.0)
    records = run_episodes(model, venv, FINAL_EVAL_SEED, cfg.train.final_eval_episodes)
    venv.close()
    summary = {
        "scenario": cfg.scenario.name, "body": cfg.body.name, "obs": cfg.obs.name,
        "sigma": float(cfg.noise.sigma), "seed": seed, "motion": cfg.motion.name,
        "algo": cfg.algo.name, "episodes": int(cfg.train.episodes),
        "timesteps": int(model.num_timesteps),
        "success_rate": float(np.mean([r.success for r in records])),
        "final_linking_mean": float(np.mean([r.linking[-1] for r in records])),
        "final_eval_episodes": len(records), "wall_time_s": round(train_wall, 2),
        "eval_wall_time_s": round(time.perf_counter() - t0, 2),
        "command": " ".join(["python -m wam.run", *sys.argv[1:]]),
        "git_commit": git_commit(), "machine": machine(), "cpu": cpu(), "versions": versions(),
        "resumed_at_episodes": resumed_at, MODEL_SHA_KEY: model_sha256,
    }
    atomic_write_json(summary_path, summary)
    print(f"done: {run_dir}  success {summary['success_rate']:.0%} over {len(records)} "
          f"deterministic episodes, mean final Γ {summary['final_linking_mean']:.2f}, "
          f"{train_wall:.0f} s of training")
    return summary


def _overrides() -> list[str] | None:
    """The overrides of this job (a sweep's job: its own values), None outside Hydra."""
    from hydra.core.hydra_config import HydraConfig

    if not HydraConfig.initialized():
        return None
    return list(HydraConfig.get().overrides.task)


@hydra.main(config_path="../conf", config_name="config", version_base="1.3")
def main(cfg: DictConfig) -> float:
    """Hydra entry point: validate, then train.

    Returns:
        The final evaluation's success rate: the objective a sweeper that optimises maximises
        (``hydra/sweeper=optuna hydra.sweeper.direction=maximize``, docs/recipe.md).
    """
    try:
        cfg = validate(cfg)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        sys.exit(2)
    try:
        summary = train(cfg, _overrides())
    except PolicyFileError as err:
        print(f"error: cannot resume: {err}", file=sys.stderr)
        sys.exit(2)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        sys.exit(2)
    except RunBusyError as err:
        print(f"error: {err}", file=sys.stderr)
        sys.exit(BUSY_EXIT)
    if summary is None:
        sys.exit(130)
    return float(summary["success_rate"])


if __name__ == "__main__":
    run_checked(main, "config", Config, validate)
