"""What running the chain's processes two at a time buys (``wam.reproduce --jobs``).

Trains the same short wide-domain runs (W+L, ``algo=perceive``, as ``sweeps/wide.yaml`` with
fewer episodes) once one process at a time and once two at a time (``wam.stages.run_stages``),
into scratch runs roots, and prints both wall times and their ratio. The runs are identical
either way (every process is deterministic); only the wall time differs. Measured on the
2-core reference machine, quiet (``--runs 2 --episodes 400``): 59.8 s one at a time
(2 × 29.9 s), 47.1 s two at a time, ratio 0.79. Prints
figures only; run it on a quiet machine.

Run: ``python benchmarks/bench_chain.py [--episodes N] [--runs N]``
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

from wam.reproduce import ROOT, train_stages
from wam.stages import run_stages

SMOKE = ["algo.n_envs=2", "algo.n_steps=10", "algo.batch_size=20", "algo.n_epochs=2",
         "train.final_eval_episodes=4", "train.eval_every=1000"]
"""Overrides of the one-iteration check (``run(iterations=1)``): a tiny budget."""


def chain_wall(runs: int, episodes: int, jobs: int, extra: list[str]) -> float:
    """Wall time (s) of training ``runs`` wide W+L seeds of ``episodes`` with ``jobs`` slots."""
    with tempfile.TemporaryDirectory(prefix="bench-chain-") as tmp:
        stages = train_stages("wide", [f"runs_root={tmp}/runs", "train.progress=false",
                                       f"train.episodes={episodes}", "obs=wl",
                                       f"seed=0-{runs - 1}", *extra])
        t0 = time.perf_counter()
        run_stages(stages, jobs, {}, ROOT, Path(tmp) / "logs")
        return time.perf_counter() - t0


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
    print(f"  one at a time   {serial:8.1f} s")
    print(f"  two at a time   {parallel:8.1f} s   ratio {parallel / serial:.2f}")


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
