"""Throughput of ``python -m wam.deploy``: JSON lines per second with the shipped W+L policy.

Inputs are simulator skeletons (base frame) of reset episodes with mid-range joint angles; every
line passes the plausibility gate. Measures ``serve`` in-process with one torch thread (what the
CLI sets) and with torch's default thread count, and the CLI end to end (startup subtracted: the
time of a 1-line stream). Goal: >= 250 lines/s on the 2-core reference machine. Prints figures
only.

Run: ``python benchmarks/bench_deploy.py [--lines N]``
"""

from __future__ import annotations

import argparse
import io
import json
import os
import subprocess
import sys
import time

import numpy as np
import torch

from wam.agents.manifest import resolve_policy
from wam.deploy import HoldingController
from wam.deploy.__main__ import serve
from wam.envs.holding import HoldingEnv
from wam.sim.baxter import ARM_JOINTS, TORSO_HEIGHT

POLICY = resolve_policy("upright-paper-wl")


def request_lines(n: int) -> bytes:
    """``n`` request lines (10-step episodes, ``reset`` on each episode's first line)."""
    env = HoldingEnv()
    q = dict(zip(ARM_JOINTS, ((env.scene.lower + env.scene.upper) / 2).tolist(), strict=True))
    lines = []
    for i in range(n):
        if i % 10 == 0:
            env.reset(seed=i)
            skeleton = {k: (v - np.array([0.0, 0.0, TORSO_HEIGHT])).tolist()
                        for k, v in env.scene.humanoid_keypoints().items()}
        lines.append(json.dumps({"joint_angles": q, "skeleton": skeleton,
                                 "reset": i % 10 == 0}))
    return ("\n".join(lines) + "\n").encode()


def in_process(controller: HoldingController, data: bytes, threads: int) -> float:
    """Lines per second of ``serve`` with ``threads`` torch threads."""
    torch.set_num_threads(threads)
    out, err = io.StringIO(), io.StringIO()
    t0 = time.perf_counter()
    serve(controller, io.BytesIO(data), out, err)
    elapsed = time.perf_counter() - t0
    assert not err.getvalue(), err.getvalue()
    return data.count(b"\n") / elapsed


def cli_seconds(data: bytes) -> float:
    """Wall time of ``python -m wam.deploy`` over ``data``."""
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "wam.deploy", "--policy", str(POLICY)],
                          input=data, capture_output=True, check=True,
                          env={**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")})
    assert not proc.stderr, proc.stderr
    return time.perf_counter() - t0


def run(iterations: int = 1000) -> None:
    """Time ``iterations`` request lines (at least 2) in-process and through the CLI."""
    lines = max(2, iterations)
    default_threads = torch.get_num_threads()
    data = request_lines(lines)
    controller = HoldingController.load(POLICY)
    serve(controller, io.BytesIO(data[: data.index(b"\n") + 1]), io.StringIO(), io.StringIO())
    for threads in (1, default_threads):
        rate = in_process(controller, data, threads)
        print(f"serve in-process, torch threads={threads}: {rate:7.0f} lines/s "
              f"({1e3 / rate:.2f} ms/line, {lines} lines)")
    one = cli_seconds(data[: data.index(b"\n") + 1])
    full = cli_seconds(data)
    print(f"python -m wam.deploy end to end: {(lines - 1) / (full - one):7.0f} lines/s "
          f"(startup + load {one:.1f} s; {lines} lines in {full:.1f} s); goal >= 250")


def main(argv: list[str] | None = None) -> None:
    """CLI: ``--lines N`` request lines (default 1000)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lines", type=int, default=1000)
    run(parser.parse_args(argv).lines)


if __name__ == "__main__":
    main()
