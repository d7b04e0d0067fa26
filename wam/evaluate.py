"""The paper's evaluation protocols for a trained run.

``python -m wam.evaluate "run_dir='runs/.../seed=0'"`` (quote a path that contains ``=``).

Protocols (all with the deterministic policy, 10 steps, random placement in the square):
- ``success`` (Table II): bodies standard / slim / stout, ``batches`` × ``episodes``, waves;
  success = final Γ > Γ_ref. A horizontal run is scored on its own scenario with the same
  bodies (``horizontal`` — the standard body —, ``horizontal-slim``, ``horizontal-stout``).
- ``floating``: the fixed, tilted humanoid, same protocol.
- ``noise`` (Fig. 8): σ ∈ ``sigmas`` on the standard body, Γ after every step.
- ``pictures``: Fig. 4 matrices of one episode and rendered final holds (Fig. 7).
- ``generalization``: the grid of ``conf/generalization/`` with the open-loop and shuffled
  controls (``wam.generalization``), and the scripted hold's Γ per condition.
- ``video``: the pictures' episodes as MP4 + looping GIF, ``eval/videos/`` (``wam.video``);
  not in the default list: ``"protocols=[video]"``.
- ``water``: the success (and floating) conditions in every other water model than the run's
  (``wam.sim.water``), same seeds, ``eval/water.csv``; not in the default list.
Every protocol but ``generalization`` runs the paper's test domain whatever the run was trained
on (placement in the square and wave phase only).
Results go to ``<run_dir>/eval/`` (written atomically); ``run_dir`` may also be a folder of runs
(every complete run below it is evaluated). Seeds are fixed, so results are deterministic.
"""

from __future__ import annotations

import io
import sys
import time
from pathlib import Path
from typing import Any

import hydra
import numpy as np
import pandas as pd
import torch
from omegaconf import DictConfig
from sb3_contrib import RecurrentPPO

from wam.agents.factory import env_kwargs as run_env_kwargs
from wam.agents.factory import fresh_draws, fresh_episodes
from wam.agents.manifest import resolve_policy
from wam.agents.rollout import deterministic_episode
from wam.agents.storage import PolicyFileError, load_run_policy
from wam.cli import run_checked
from wam.config import EVAL_PROTOCOLS, EvalConf, load_grid, register_schemas, validate_eval
from wam.envs.domain import RECORD_KEYS, Domain
from wam.envs.holding import HoldingEnv
from wam.files import atomic_write_bytes, atomic_write_json, atomic_write_text
from wam.generalization import generalization_protocol, reachable
from wam.provenance import eval_calls, git_commit, machine
from wam.sim.humanoid import PRESETS
from wam.sim.motion import MotionParams
from wam.sim.water import WATER_MODES

PROTOCOLS = EVAL_PROTOCOLS
SUCCESS_SEED, NOISE_SEED, PICTURE_SEED = 2_000_000, 3_000_000, 4_000_000

register_schemas()


def env_kwargs(cfg: DictConfig, **overrides: Any) -> dict[str, Any]:
    """The run's env in the paper's test domain (``overrides`` win)."""
    return run_env_kwargs(cfg, **{"domain": Domain(), **overrides})


def find_runs(path: Path) -> list[Path]:
    """Complete run directories at or below ``path`` (those with ``summary.json``)."""
    if (path / "summary.json").exists():
        return [path]
    return sorted(p.parent for p in path.rglob("summary.json") if ".sweeps" not in p.parts)


def load_run(run_dir: Path) -> tuple[DictConfig, RecurrentPPO]:
    """The validated config and the final policy of a run, loaded weights-only
    (``wam.agents.storage``; ``PolicyFileError`` for a file that cannot be)."""
    return load_run_policy(run_dir)


def table_conditions(scenario: str) -> dict[str, dict[str, Any]]:
    """The success protocol's conditions (Table II's bodies) of a scenario: name → env
    overrides. Upright: ``standard``, ``slim``, ``stout`` in waves; horizontal: its own scenario
    on the same bodies (``horizontal`` is the standard body, first, so it keeps its seeds)."""
    if scenario == "horizontal":
        return {"horizontal": {}, **{f"horizontal-{b}": {"body": b}
                                     for b in PRESETS if b != "standard"}}
    return {b: {"body": b, "motion": MotionParams(name="waves")}
            for b in ("standard", "slim", "stout")}


def floating_conditions() -> dict[str, dict[str, Any]]:
    """The ``floating`` protocol's one condition (upright only): the standard body tilted and
    fixed (``wam.sim.motion``); it runs on the standard body's seeds."""
    return {"floating": {"body": "standard", "motion": MotionParams(name="floating")}}


def success_seed(condition: int, batch: int) -> int:
    """The reset seed of the first episode of ``batch`` of the ``condition``-th condition of a
    success-protocol call (episode ``k`` has this ``+ k``)."""
    return SUCCESS_SEED + 100_000 * condition + 1000 * batch


def success_draws(cfg: DictConfig, conditions: dict[str, dict], batches: int,
                  episodes: int) -> pd.DataFrame:
    """What the paper's test domain drew for each episode of ``success_protocol`` (placement
    offset and wave phase: ``wam.envs.domain.RECORD_KEYS``), replayed from the reset seeds
    without stepping (``wam.agents.factory.fresh_draws``): they say where a condition's episodes
    fail without re-running them.

    Args:
        cfg: the run's config.
        conditions: the conditions, in the order of the protocol call (it fixes the seeds).
        batches: batches per condition.
        episodes: episodes per batch.

    Returns:
        Rows ``condition, batch, episode`` and the record's keys, in ``success.csv``'s order.
    """
    rows = [{"condition": condition, "batch": b, "episode": k,
             **{key: drawn[key] for key in RECORD_KEYS}}
            for c, (condition, overrides) in enumerate(conditions.items())
            for b in range(batches)
            for k, drawn in enumerate(fresh_draws(env_kwargs(cfg, **overrides),
                                                  success_seed(c, b), episodes))]
    return pd.DataFrame(rows, columns=["condition", "batch", "episode", *RECORD_KEYS])


def success_protocol(cfg: DictConfig, model: RecurrentPPO, conditions: dict[str, dict],
                     batches: int, episodes: int, n_envs: int,
                     vec_env: str = "subproc") -> pd.DataFrame:
    """Rows ``condition, batch, episode, final_linking, success`` for each condition
    (``vec_env``: the envs' layout, ``wam.agents.factory.make_vec_env``; the same numbers)."""
    rows = []
    for c, (condition, overrides) in enumerate(conditions.items()):
        kwargs = env_kwargs(cfg, **overrides)
        for b in range(batches):
            seed = success_seed(c, b)
            for k, r in enumerate(fresh_episodes(model, kwargs, n_envs, seed, episodes,
                                                 kind=vec_env)):
                rows.append({"condition": condition, "batch": b, "episode": k,
                             "final_linking": r.linking[-1], "success": int(r.success)})
    return pd.DataFrame(rows)


def water_protocol(cfg: DictConfig, model: RecurrentPPO, conditions: dict[str, dict],
                   batches: int, episodes: int, n_envs: int,
                   vec_env: str = "subproc") -> pd.DataFrame:
    """The success protocol's conditions (and floating, upright) in every other water model
    (``wam.sim.water``) than the one the run trained with, on the same seeds as
    ``success.csv``: rows ``water, condition, batch, episode, final_linking, success``."""
    groups = [conditions]
    if cfg.scenario.name == "upright":
        groups.append(floating_conditions())
    frames = [success_protocol(cfg, model, {c: {**o, "water": mode} for c, o in group.items()},
                               batches, episodes, n_envs, vec_env).assign(water=mode)
              for mode in WATER_MODES if mode != cfg.env.water for group in groups]
    columns = ["water", "condition", "batch", "episode", "final_linking", "success"]
    return pd.concat(frames, ignore_index=True)[columns]


def noise_protocol(cfg: DictConfig, model: RecurrentPPO, sigmas: list[float], episodes: int,
                   n_envs: int, vec_env: str = "subproc") -> pd.DataFrame:
    """Rows ``sigma, episode, step, linking``: Γ after every step, per perception noise σ."""
    rows = []
    for sigma in sigmas:
        kwargs = env_kwargs(cfg, noise_sigma=float(sigma), body="standard")
        for k, r in enumerate(fresh_episodes(model, kwargs, n_envs, NOISE_SEED, episodes,
                                             kind=vec_env)):
            rows += [{"sigma": float(sigma), "episode": k, "step": t, "linking": g}
                     for t, g in enumerate(r.linking)]
    return pd.DataFrame(rows)


def pictures(cfg: DictConfig, model: RecurrentPPO, conditions: dict[str, dict],
             out: Path) -> dict[str, Any]:
    """A rendered final hold per condition (``holds/<condition>.png``) and, for a W+L policy,
    the Fig. 4 matrices of the first condition's episode (``matrices.npz``); returns the
    ``holds.json`` content."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    holds: dict[str, Any] = {}
    for condition, overrides in conditions.items():
        kwargs = env_kwargs(cfg, **overrides)
        env = HoldingEnv(**kwargs, render_mode="rgb_array")
        first, first_info, obs, info = deterministic_episode(
            model, env, PICTURE_SEED, {"offset": [0.0, 0.0]})
        first_linking = first_info["linking"]
        try:
            image = env.render()
        except Exception as err:  # no OpenGL on this machine: keep the numbers, skip the picture
            print(f"warning: could not render {condition}: {err}", file=sys.stderr)
            image = None
        if image is not None:
            buf = io.BytesIO()
            plt.imsave(buf, image, format="png")
            atomic_write_bytes(out / "holds" / f"{condition}.png", buf.getvalue())
            holds[condition] = {"linking": float(info["linking"]),
                                "image": f"holds/{condition}.png"}
        if condition == next(iter(conditions)) and cfg.obs.name == "wl":
            buf = io.BytesIO()
            np.savez(buf, writhe_first=first["writhe"], writhe_final=obs["writhe"],
                     laplacian_first=first["laplacian"], laplacian_final=obs["laplacian"],
                     linking_first=first_linking, linking_final=info["linking"])
            atomic_write_bytes(out / "matrices.npz", buf.getvalue())
        env.close()
    return holds


def evaluate_run(run_dir: Path, ecfg: DictConfig) -> Path:
    """Run the selected protocols for one run; return its ``eval/`` folder."""
    t0 = time.perf_counter()
    cfg, model = load_run(run_dir)
    torch.set_num_threads(int(cfg.train.torch_threads))
    out = run_dir / "eval"
    out.mkdir(exist_ok=True)
    protocols = list(ecfg.protocols)
    conditions = table_conditions(str(cfg.scenario.name))
    frames = []
    envs = (ecfg.n_envs, str(ecfg.vec_env))
    if "success" in protocols:
        frames.append(success_protocol(cfg, model, conditions, ecfg.batches, ecfg.episodes,
                                       *envs))
    if "floating" in protocols and cfg.scenario.name == "upright":
        frames.append(success_protocol(cfg, model, floating_conditions(), ecfg.batches,
                                       ecfg.episodes, *envs))
    if frames:
        _write_csv(out / "success.csv", pd.concat(frames, ignore_index=True))
    if "water" in protocols:
        _write_csv(out / "water.csv", water_protocol(cfg, model, conditions, ecfg.batches,
                                                     ecfg.episodes, *envs))
    if "noise" in protocols and cfg.scenario.name == "upright":
        _write_csv(out / "noise.csv", noise_protocol(cfg, model, list(ecfg.sigmas),
                                                     ecfg.episodes, *envs))
    if "generalization" in protocols and cfg.scenario.name == "upright":
        g = ecfg.generalization
        grid = load_grid(g.conditions)
        _write_csv(out / "generalization.csv", generalization_protocol(
            cfg, model, grid, int(g.episodes), int(g.control_episodes), ecfg.n_envs,
            bool(g.get("controls", True)), str(ecfg.vec_env)))
        _write_csv(out / "reachable.csv", reachable(cfg, grid))
    shown = dict(conditions)
    if cfg.scenario.name == "upright":
        shown.update(floating_conditions())
    if "pictures" in protocols:
        atomic_write_json(out / "holds.json", pictures(cfg, model, shown, out))
    if "video" in protocols:
        from wam.video import video_protocol

        atomic_write_json(out / "videos.json", video_protocol(cfg, model, shown, out,
                                                              PICTURE_SEED, {"offset": [0.0, 0.0]}))
    call = {
        "command": " ".join(["python -m wam.evaluate", *sys.argv[1:]]),
        "protocols": protocols, "batches": ecfg.batches, "episodes": ecfg.episodes,
        "git_commit": git_commit(), "machine": machine(),
        "wall_time_s": round(time.perf_counter() - t0, 2),
    }
    atomic_write_json(out / "meta.json", {**call, "calls": [*eval_calls(out), call]})
    return out



def _write_csv(path: Path, frame: pd.DataFrame) -> None:
    atomic_write_text(path, frame.to_csv(index=False))


@hydra.main(config_path="../conf", config_name="evaluate", version_base="1.3")
def main(ecfg: DictConfig) -> None:
    """Hydra entry point: evaluate every complete run at or below ``run_dir``."""
    bad = [p for p in ecfg.protocols if p not in PROTOCOLS]
    if bad:
        print(f"error: protocols={bad[0]!r} is not known; allowed: {', '.join(PROTOCOLS)}",
              file=sys.stderr)
        sys.exit(2)
    try:
        run_dir = resolve_policy(ecfg.run_dir) if ecfg.run_dir is not None else None
    except ValueError:
        run_dir = None
    if run_dir is None or not run_dir.exists():
        print(f"error: run_dir={ecfg.run_dir!r} does not exist; give a run directory, a "
              f"folder of runs (e.g. run_dir=runs/ablation) or a shipped policy's name "
              f"(reports/policies.json)", file=sys.stderr)
        sys.exit(2)
    runs = find_runs(run_dir)
    if not runs:
        print(f"error: no complete run (with summary.json) under {ecfg.run_dir}; train first: "
              f"python -m wam.run", file=sys.stderr)
        sys.exit(2)
    for run in runs:
        t = time.perf_counter()
        try:
            out = evaluate_run(run, ecfg)
        except PolicyFileError as err:
            print(f"error: cannot load the policy: {err}", file=sys.stderr)
            sys.exit(2)
        print(f"evaluated {run} in {time.perf_counter() - t:.0f} s -> {out}")


if __name__ == "__main__":
    run_checked(main, "evaluate", EvalConf, validate_eval)
