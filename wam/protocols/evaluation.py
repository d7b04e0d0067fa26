"""``evaluate_run``: the selected protocols (``wam.protocols.PROTOCOLS``) for one trained run.

Results go to ``<run_dir>/eval/`` (written atomically) with ``meta.json`` (the call and every
earlier call, ``wam.provenance.eval_calls``). ``python -m wam.evaluate`` is its command line.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import pandas as pd
import torch
from omegaconf import DictConfig

from wam.config import load_grid
from wam.files import atomic_write_json
from wam.protocols import runs_on
from wam.protocols.common import load_run, write_csv
from wam.protocols.controls import controls_protocol
from wam.protocols.generalization import generalization_protocol, reachable
from wam.protocols.noise import noise_protocol
from wam.protocols.pictures import pictures
from wam.protocols.success import floating_conditions, success_protocol, table_conditions
from wam.protocols.video import video_protocol
from wam.protocols.waters import water_protocol
from wam.provenance import cpu, eval_calls, git_commit, machine


def evaluate_run(run_dir: Path, ecfg: DictConfig) -> Path:
    """Run the selected protocols for one run, each where ``PROTOCOLS`` says it runs.

    Args:
        run_dir: a complete run (``config.yaml``, ``final_model.zip``).
        ecfg: the checked ``EvalConf`` (``wam.config.validate_eval``).

    Returns:
        The run's ``eval/`` folder.
    """
    t0 = time.perf_counter()
    cfg, model = load_run(run_dir)
    torch.set_num_threads(int(cfg.train.torch_threads))
    out = run_dir / "eval"
    out.mkdir(exist_ok=True)
    protocols = list(ecfg.protocols)
    scenario = str(cfg.scenario.name)

    def selected(name: str) -> bool:
        return name in protocols and runs_on(name, scenario)

    conditions = table_conditions(scenario)
    frames = []
    envs = (ecfg.n_envs, str(ecfg.vec_env))
    if selected("success"):
        frames.append(success_protocol(cfg, model, conditions, ecfg.batches, ecfg.episodes,
                                       *envs))
    if selected("floating"):
        frames.append(success_protocol(cfg, model, floating_conditions(), ecfg.batches,
                                       ecfg.episodes, *envs))
    if frames:
        write_csv(out / "success.csv", pd.concat(frames, ignore_index=True))
    if selected("controls"):
        table = {**conditions, **(floating_conditions() if runs_on("floating", scenario) else {})}
        write_csv(out / "controls.csv", controls_protocol(cfg, model, table, ecfg.episodes,
                                                          *envs))
    if selected("water"):
        write_csv(out / "water.csv", water_protocol(cfg, model, conditions, ecfg.batches,
                                                    ecfg.episodes, *envs))
    if selected("noise"):
        write_csv(out / "noise.csv", noise_protocol(cfg, model, list(ecfg.sigmas),
                                                    ecfg.episodes, *envs))
    if selected("generalization"):
        g = ecfg.generalization
        grid = load_grid(g.conditions)
        write_csv(out / "generalization.csv", generalization_protocol(
            cfg, model, grid, int(g.episodes), int(g.control_episodes), ecfg.n_envs,
            bool(g.get("controls", True)), str(ecfg.vec_env)))
        write_csv(out / "reachable.csv", reachable(cfg, grid))
    shown = dict(conditions)
    if runs_on("floating", scenario):
        shown.update(floating_conditions())
    if selected("pictures"):
        atomic_write_json(out / "holds.json", pictures(cfg, model, shown, out))
    if selected("video"):
        atomic_write_json(out / "videos.json", video_protocol(cfg, model, shown, out))
    call = {
        "command": " ".join(["python -m wam.evaluate", *sys.argv[1:]]),
        "protocols": protocols, "batches": ecfg.batches, "episodes": ecfg.episodes,
        "git_commit": git_commit(), "machine": machine(), "cpu": cpu(),
        "wall_time_s": round(time.perf_counter() - t0, 2),
    }
    atomic_write_json(out / "meta.json", {**call, "calls": [*eval_calls(out), call]})
    return out
