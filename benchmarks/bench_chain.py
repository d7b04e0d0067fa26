"""What running the chain's processes two at a time buys (``wam.reproduce --jobs``).

Trains the same short wide-domain runs (W+L, ``algo=perceive``, as ``sweeps/wide.yaml`` with
fewer episodes) once one process at a time, once two at a time (``wam.stages.run_stages``), both
with the envs in subprocesses, and once two at a time with the envs in each training's own
process (``algo.vec_env=dummy``, what the chain does with ``--jobs`` > 1), into scratch runs
roots, and prints the wall times and their ratios to the first. The runs are identical every
way (every process is deterministic, the layout changes no number); only the wall time differs.
Measured on the 2-core reference machine, quiet (``--runs 2 --episodes 400``): 59.8 s one at a
time (2 × 29.9 s), 47.1 s two at a time, ratio 0.79 (an earlier commit); at f1e50ac two at a
time 38.3 s with subprocess envs and 32.8 s in-process. Prints figures only; run it on a quiet
machine.

Then the CPU of evaluation episodes (half as many as the training episodes) of the shipped wide
W+L policy with its envs in subprocesses and in-process (at f1e50ac: 200 episodes took 9.4 and
7.9 CPU-s).

Run: ``python benchmarks/bench_chain.py [--episodes N] [--runs N]``
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

from wam.config import VEC_ENVS
from wam.reproduce import IN_PROCESS_TRAIN, ROOT, train_stages
from wam.stages import run_stages

SMOKE = ["algo.n_envs=2", "algo.n_steps=10", "algo.batch_size=20", "algo.n_epochs=2",
         "train.final_eval_episodes=4", "train.eval_every=1000"]
"""Overrides of the one-iteration check (``run(iterations=1)``): a tiny budget."""


def chain_wall(runs: int, episodes: int, jobs: int, extra: list[str]) -> float:
    """Wall time (s) of training ``runs`` wide W+L seeds of ``episodes`` with ``jobs`` slots
    (``extra``: more overrides of every run)."""
    with tempfile.TemporaryDirectory(prefix="bench-chain-") as tmp:
        stages = train_stages("wide", [f"runs_root={tmp}/runs", "train.progress=false",
                                       f"train.episodes={episodes}", "obs=wl",
                                       f"seed=0-{runs - 1}", *extra])
        t0 = time.perf_counter()
        run_stages(stages, jobs, {}, ROOT, Path(tmp) / "logs")
        return time.perf_counter() - t0


def evaluation_cpu(episodes: int, kind: str) -> tuple[float, float]:
    """(wall, CPU) seconds of ``episodes`` evaluation episodes of the shipped wide W+L policy
    on 8 envs laid out as ``kind`` (``wam.config.VEC_ENVS``); CPU counts the env processes."""
    import resource

    import torch

    from wam.agents.factory import fresh_episodes
    from wam.agents.manifest import resolve_policy
    from wam.evaluate import env_kwargs, load_run

    cfg, model = load_run(resolve_policy("upright-wide-wl"))
    torch.set_num_threads(1)

    def cpu() -> float:
        own, children = (resource.getrusage(who) for who in
                         (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN))
        return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime

    wall, used = time.perf_counter(), cpu()
    fresh_episodes(model, env_kwargs(cfg, body="standard"), 8, 7, episodes, kind=kind)
    return time.perf_counter() - wall, cpu() - used


def run(iterations: int = 400, runs: int = 2) -> None:
    """Print the wall time of ``runs`` trainings of ``iterations`` episodes, one and two jobs.

    Args:
        iterations: training episodes per run (1: a tiny budget, to check the benchmark runs).
        runs: how many runs (seeds 0..runs-1).
    """
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    extra = SMOKE if iterations < 16 else []
    episodes = max(iterations, 4)
    print(f"bench_chain: {runs} wide W+L trainings of {episodes} episodes, "
          f"1-min load average {load:.1f}")
    serial = chain_wall(runs, episodes, 1, extra)
    parallel = chain_wall(runs, episodes, 2, extra)
    in_process = chain_wall(runs, episodes, 2, [*extra, *IN_PROCESS_TRAIN])
    print(f"  one at a time                 {serial:8.1f} s")
    print(f"  two at a time                 {parallel:8.1f} s   ratio {parallel / serial:.2f}")
    print(f"  two at a time, in-process envs {in_process:7.1f} s   ratio "
          f"{in_process / serial:.2f}")
    n = max(iterations // 2, 2)
    print(f"  {n} evaluation episodes of the shipped wide W+L policy, 8 envs:")
    for kind in VEC_ENVS:
        wall, cpu = evaluation_cpu(n, kind)
        print(f"    {kind:8s} wall {wall:6.1f} s   CPU {cpu:6.1f} s")


def main(argv: Sequence[str] | None = None) -> None:
    """The command line: ``--episodes`` (>= 100) and ``--runs`` (>= 2)."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--episodes", type=int, default=400, help="training episodes per run")
    parser.add_argument("--runs", type=int, default=2, help="trainings (seeds)")
    args = parser.parse_args(argv)
    if args.episodes < 100 or args.runs < 2:
        parser.error("--episodes must be >= 100 and --runs >= 2")
    run(args.episodes, args.runs)


if __name__ == "__main__":
    main()
