"""Wall time of one ``HoldingEnv.step`` with a random policy, and where it goes.

For the upright and horizontal ``wl`` environments, on one CPU core (single-threaded BLAS /
numba, no torch): the median env step over ``--steps`` random-action steps (episode resets are
not timed), then, in a second run with the same seed and actions, the split of each step into

* physics   -- time inside ``scene.move_arms`` (the joint controller and MuJoCo),
* curves    -- ``scene.robot_curves`` + ``scene.humanoid_curves``,
* writhe    -- the representation builder (Writhe matrix, linking; no Laplacian),
* laplacian -- ``rep.laplacian()`` (the graph and the Laplacian coordinates: the recipe's
  ``kernel`` graph and the paper's per-step Delaunay graph, each scenario with both),
* other     -- the rest of ``step`` (reward, info, contact summary, casts),

plus the mean number of MuJoCo substeps per step and the fraction of steps whose controller
call used the whole time budget (2 s). The split wraps the env's own methods with timing
closures on the instance, so ``step`` runs its normal code path. Goal: median step <= 4 ms.
Prints figures only.

Run: ``python benchmarks/bench_env.py [--steps N] [--seed S]``; ``run(iterations=N)`` is the
same without the command line (tests call it with one step).
"""

from __future__ import annotations

import os

if __name__ == "__main__":  # single-threaded libraries, set before they load (not on import)
    for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
                 "NUMBA_NUM_THREADS"):
        os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402
from collections import defaultdict  # noqa: E402
from collections.abc import Callable, Sequence  # noqa: E402
from typing import Any  # noqa: E402

import numpy as np  # noqa: E402

from wam.envs.holding import HoldingEnv  # noqa: E402
from wam.envs.representation import Representation  # noqa: E402
from wam.sim.controller import SettleReport  # noqa: E402

GOAL_MS = 4.0
PIECES = ("physics", "curves", "writhe", "laplacian")
WARMUP_STEPS = 30


def pin_one_core() -> int | None:
    """Restrict this process to a single CPU core; returns the core (None if unsupported)."""
    if not hasattr(os, "sched_setaffinity"):
        return None
    core = min(os.sched_getaffinity(0))
    os.sched_setaffinity(0, {core})
    return core


class StepTimer:
    """Per-step accumulated durations (seconds) of named pieces and the controller reports."""

    def __init__(self) -> None:
        self.current: dict[str, float] = defaultdict(float)
        self.steps: list[dict[str, float]] = []
        self.reports: list[SettleReport] = []

    def add(self, label: str, seconds: float) -> None:
        """Add ``seconds`` to ``label`` for the step in progress."""
        self.current[label] += seconds

    def wrap(self, label: str, fn: Callable[..., Any]) -> Callable[..., Any]:
        """``fn`` with its wall time added to ``label``."""

        def timed(*args: Any, **kwargs: Any) -> Any:
            start = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                self.add(label, time.perf_counter() - start)

        return timed

    def close_step(self, total: float) -> None:
        """Finish the step in progress, whose whole ``step`` call took ``total`` seconds."""
        self.current["total"] = total
        self.steps.append(dict(self.current))
        self.current = defaultdict(float)

    def discard_step(self) -> None:
        """Forget what was recorded since the last step (resets, warm-up)."""
        self.current = defaultdict(float)


def instrument(env: HoldingEnv, timer: StepTimer) -> None:
    """Wrap the env's pieces (instance attributes only) with timing closures."""
    scene = env.scene
    move_arms = timer.wrap("physics", scene.move_arms)

    def move_and_record(target: np.ndarray) -> SettleReport:
        report = move_arms(target)
        timer.reports.append(report)
        return report

    scene.move_arms = move_and_record  # type: ignore[method-assign]
    scene.robot_curves = timer.wrap("curves", scene.robot_curves)  # type: ignore[method-assign]
    scene.humanoid_curves = timer.wrap(  # type: ignore[method-assign]
        "curves", scene.humanoid_curves)

    class TimedRepresentation(Representation):
        """A representation whose ``laplacian`` reports its wall time."""

        def laplacian(self, edges: np.ndarray | None = None, graph: str = "step") -> np.ndarray:
            start = time.perf_counter()
            try:
                return super().laplacian(edges, graph)
            finally:
                timer.add("laplacian", time.perf_counter() - start)

    build = env.build

    def timed_build(robot: dict[str, np.ndarray],
                    human: dict[str, np.ndarray]) -> Representation:
        start = time.perf_counter()
        rep = build(robot, human)
        timer.add("writhe", time.perf_counter() - start)
        return TimedRepresentation(rep.writhe, rep.terms, rep.linking, rep.points)

    env.build = timed_build


def play(env: HoldingEnv, actions: np.ndarray, seed: int,
         timer: StepTimer | None = None) -> list[float]:
    """Play ``actions`` (after a warm-up), resetting at episode ends; returns step times (s)."""
    env.reset(seed=seed)
    warm = np.random.default_rng(seed + 1).uniform(-1.0, 1.0, (WARMUP_STEPS, 14))
    for action in warm:
        if env.step(action)[2]:
            env.reset()
    env.reset(seed=seed)
    if timer is not None:
        timer.discard_step()
        timer.reports.clear()
    times = []
    for action in actions:
        start = time.perf_counter()
        _, _, terminated, truncated, _ = env.step(action)
        elapsed = time.perf_counter() - start
        times.append(elapsed)
        if timer is not None:
            timer.close_step(elapsed)
        if terminated or truncated:
            env.reset()
            if timer is not None:
                timer.discard_step()
    return times


def ms(seconds: float) -> str:
    """Seconds as a millisecond figure."""
    return f"{1e3 * seconds:7.3f}"


def bench(scenario: str, steps: int, seed: int, graph: str = "step") -> None:
    """Benchmark one scenario (``wl`` observations) and print its figures."""
    actions = np.random.default_rng(seed).uniform(-1.0, 1.0, (steps, 14))
    plain = play(HoldingEnv(scenario=scenario, obs="wl", laplacian_graph=graph), actions, seed)
    env = HoldingEnv(scenario=scenario, obs="wl", laplacian_graph=graph)
    timer = StepTimer()
    instrument(env, timer)
    play(env, actions, seed, timer)

    median = statistics.median(plain)
    p90 = float(np.percentile(plain, 90))
    verdict = "meets" if 1e3 * median <= GOAL_MS else "misses"
    print(f"\n{scenario} wl, {graph} graph: {steps} steps, action_scale {env.action_scale}")
    print(f"  env step        median {ms(median)} ms   mean {ms(statistics.fmean(plain))} ms"
          f"   p90 {ms(p90)} ms   ({verdict} the {GOAL_MS:.0f} ms goal)")
    mean_total = statistics.fmean(s["total"] for s in timer.steps)
    print(f"  instrumented    median {ms(statistics.median(s['total'] for s in timer.steps))} ms"
          f"   mean {ms(mean_total)} ms")
    for piece in (*PIECES, "other"):
        if piece == "other":
            values = [s["total"] - sum(s.get(p, 0.0) for p in PIECES) for s in timer.steps]
        else:
            values = [s.get(piece, 0.0) for s in timer.steps]
        mean = statistics.fmean(values)
        print(f"    {piece:<12}  median {ms(statistics.median(values))} ms"
              f"   mean {ms(mean)} ms   p90 {ms(float(np.percentile(values, 90)))} ms"
              f"   {100 * mean / mean_total:5.1f} % of the mean step")
    budget = env.scene.controller.params.max_time
    full_substeps = round(budget / env.scene.model.opt.timestep)
    substeps = [r.substeps for r in timer.reports]
    full = sum(n >= full_substeps for n in substeps)
    settled = sum(r.settled for r in timer.reports)
    print(f"  substeps/step   mean {statistics.fmean(substeps):.1f}"
          f" (timestep {1e3 * env.scene.model.opt.timestep:g} ms; full {budget:g} s budget ="
          f" {full_substeps}); min {min(substeps)}, max {max(substeps)}")
    print(f"  full budget     {full}/{len(substeps)} steps ({100 * full / len(substeps):.1f} %);"
          f" settled early {settled}/{len(substeps)}")
    per_substep = statistics.fmean(s["physics"] for s in timer.steps) / statistics.fmean(substeps)
    print(f"  physics per substep {1e6 * per_substep:.1f} us")


def run(iterations: int = 600, seed: int = 0) -> None:
    """Benchmark both scenarios and print their figures.

    Args:
        iterations: timed random-action steps per scenario.
        seed: seed of the actions and of the env resets.
    """
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"bench_env: {iterations} random-action steps per scenario, seed {seed},"
          f" 1-min load average {load:.1f}")
    for scenario in ("upright", "horizontal"):
        for graph in ("kernel", "step"):  # the recipe's tie-free graph, the paper's Delaunay
            bench(scenario, iterations, seed, graph)


def main(argv: Sequence[str] | None = None) -> None:
    """The command line: pin one core, then ``run`` with ``--steps`` (>= 500) and ``--seed``."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=600, help="timed steps per scenario")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    if args.steps < 500:
        parser.error("--steps must be >= 500")
    core = pin_one_core()
    print(f"bench_env: one core ({'cpu ' + str(core) if core is not None else 'not pinned'})")
    run(args.steps, args.seed)


if __name__ == "__main__":
    main()
