"""Wall time of the default training run (``python -m wam.run``: the recipe, W+L, 2000 episodes).

Trains the default config into a scratch runs root, once, in a subprocess exactly as a user
runs it (8 envs in subprocesses), and prints the training wall time that the run's
``summary.json`` records (``wall_time_s``: from the first to the last training episode, without
the final evaluation) against the speed goal, and the whole command's wall time. Prints figures
only; run it on a quiet machine.

Run: ``python benchmarks/bench_train.py [--episodes N] [overrides...]``; ``run(iterations=N)``
trains N episodes with a tiny budget (tests call it with one).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

GOAL_S = 60.0
"""The speed goal of a 2000-episode default training run on the 2-core machine (issue #25)."""
TINY = ["algo.n_envs=2", "algo.n_steps=10", "algo.batch_size=20", "algo.n_epochs=1",
        "train.final_eval_episodes=2", "train.eval_every=1000"]
"""The budget of the one-iteration check (``run(iterations=1)``)."""
ROOT = Path(__file__).resolve().parents[1]


def train_wall(episodes: int, overrides: Sequence[str]) -> tuple[float, float, dict]:
    """Train the default config for ``episodes`` in a scratch runs root.

    Returns:
        The run's training wall time (s, ``summary.json``), the command's wall time (s) and the
        summary.
    """
    with tempfile.TemporaryDirectory(prefix="wam-bench-train-") as tmp:
        cmd = [sys.executable, "-m", "wam.run", f"runs_root={tmp}", f"train.episodes={episodes}",
               "train.progress=false", *overrides]
        start = time.perf_counter()
        subprocess.run(cmd, cwd=ROOT, check=True, stdout=subprocess.DEVNULL,
                       env={**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")})
        total = time.perf_counter() - start
        summary = json.loads(next(Path(tmp).rglob("summary.json")).read_text())
    return float(summary["wall_time_s"]), total, summary


def run(iterations: int = 2000, overrides: Sequence[str] = ()) -> None:
    """Train ``iterations`` episodes (the default config; a tiny budget below 100 episodes)
    and print the figures.

    Args:
        iterations: training episodes.
        overrides: further ``wam.run`` overrides.
    """
    extra = [*TINY, *overrides] if iterations < 100 else list(overrides)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"bench_train: default config, {iterations} episodes, {os.cpu_count()} CPUs, "
          f"1-min load average {load:.1f}")
    wall, total, summary = train_wall(max(iterations, 2), extra)
    verdict = "meets" if wall <= GOAL_S else "misses"
    scale = 2000 / max(iterations, 1)
    print(f"  training        {wall:.1f} s ({verdict} the {GOAL_S:.0f} s goal for 2000 episodes"
          + (f"; {wall * scale:.0f} s scaled to 2000" if iterations != 2000 else "") + ")")
    print(f"  whole command   {total:.1f} s (set-up, training, final evaluation of "
          f"{summary['final_eval_episodes']} episodes)")
    print(f"  final success   {summary['success_rate']:.0%}, mean final Γ "
          f"{summary['final_linking_mean']:.2f}")


def main(argv: Sequence[str] | None = None) -> None:
    """The command line: ``--episodes`` (default 2000) and ``wam.run`` overrides."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--episodes", type=int, default=2000)
    parser.add_argument("overrides", nargs="*", help="wam.run overrides, e.g. obs=pos")
    args = parser.parse_args(argv)
    if args.episodes < 1:
        parser.error(f"--episodes {args.episodes} must be >= 1")
    run(args.episodes, args.overrides)


if __name__ == "__main__":
    main()
