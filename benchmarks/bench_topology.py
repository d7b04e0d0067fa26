"""Median wall time of the topology coordinates (printed, never asserted).

* ``writhe_matrix`` 20×14: random polylines of 21 and 15 points, with each available backend
  (numpy always, numba when importable) and the one ``WAM_TOPOLOGY_BACKEND``/auto selects.
* ``laplacian_coordinates`` of 38 points (16 generic robot points + 22 humanoid points in one
  vertical plane), including the Delaunay step, and its parts.

Run: ``python benchmarks/bench_topology.py [--repeats N]``; ``run(iterations=N)`` is the same
without the command line (tests call it with one block).
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable, Sequence

import numpy as np
from scipy.spatial import Delaunay

from wam.topology import delaunay_edges, gli, laplacian_coordinates, writhe_matrix
from wam.topology import writhe as writhe_mod


def timings_us(fn: Callable[[], object], repeats: int, inner: int) -> tuple[float, float]:
    """Median and minimum over ``repeats`` blocks of the mean time of ``inner`` calls, in us
    (the minimum shows the uncontended cost on a shared machine)."""
    for _ in range(max(1, inner // 10)):
        fn()
    blocks = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(inner):
            fn()
        blocks.append((time.perf_counter() - start) / inner)
    return statistics.median(blocks) * 1e6, min(blocks) * 1e6


def run(iterations: int = 60) -> None:
    """Time each case and print its median and minimum.

    Args:
        iterations: timed blocks per case.
    """
    rng = np.random.default_rng(0)
    p = rng.normal(size=(21, 3))
    q = rng.normal(size=(15, 3)) + [0.5, 0.0, 0.0]
    robot = rng.normal(size=(16, 3)) * [0.4, 0.3, 0.4] + [0.0, 0.6, 1.0]
    human = np.c_[rng.uniform(-0.5, 0.5, 22), np.full(22, 0.3), rng.uniform(0.0, 1.8, 22)]
    points = np.concatenate((robot, human))
    edges = delaunay_edges(points)

    active = writhe_mod._backend()[0]
    cases: list[tuple[str, Callable[[], object], int]] = [
        (f"writhe_matrix 20x14 (auto: {active})", lambda: writhe_matrix(p, q), 100),
    ]
    for name in ("numpy", "numba"):
        try:
            _, kernel = writhe_mod._resolve_backend(name)
        except RuntimeError:
            print(f"writhe_matrix 20x14 ({name}): unavailable")
            continue
        cases.append((f"writhe_matrix 20x14 ({name})",
                      lambda k=kernel: k(*writhe_mod._prepare(p, q)), 100))
    pairs = (p[:-1, None], p[1:, None], q[None, :-1], q[None, 1:])
    cases += [
        ("gli broadcast 20x14 pairs", lambda: gli(*pairs), 20),
        ("laplacian_coordinates 38 pts (incl. Delaunay)", lambda: laplacian_coordinates(points),
         40),
        ("  scipy Delaunay 38 pts alone", lambda: Delaunay(points), 40),
        ("  delaunay_edges 38 pts", lambda: delaunay_edges(points), 40),
        ("  laplacian_coordinates, edges given", lambda: laplacian_coordinates(points, edges),
         100),
    ]
    width = max(len(name) for name, _, _ in cases)
    print(f"{iterations} timed blocks per case (goals: writhe <= 30 us, laplacian <= 250 us)")
    print(f"{'case':<{width}}  {'median':>9}  {'min':>9}")
    for name, fn, inner in cases:
        median, best = timings_us(fn, iterations, inner)
        print(f"{name:<{width}}  {median:9.1f}  {best:9.1f}  us")


def main(argv: Sequence[str] | None = None) -> None:
    """The command line: ``run`` with ``--repeats``."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=60, help="timed blocks per case")
    run(parser.parse_args(argv).repeats)


if __name__ == "__main__":
    main()
