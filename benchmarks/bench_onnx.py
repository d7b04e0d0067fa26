"""Per-step latency of the deployed policy: torch (``RecurrentPPO.predict``) vs ONNX
(onnxruntime), for the policy call alone and for a whole ``HoldingController.step`` (forward
kinematics, topology representation, policy, clipping). Both run on one thread. Prints figures
only (median and 95th percentile over the steps of recorded episodes).

Run: ``python benchmarks/bench_onnx.py [--policy RUN_DIR] [--episodes N] [--repeat R]``
(needs the ``deploy`` extra).
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import torch as th

from wam.agents.factory import env_kwargs
from wam.agents.manifest import resolve_policy
from wam.config import load_run_config
from wam.deploy import HoldingController
from wam.deploy.export import export_onnx
from wam.envs.holding import HoldingEnv
from wam.sim.baxter import TORSO_HEIGHT

DEFAULT_POLICY = "upright-paper-wl"
"""A shipped policy's name (``reports/policies.json``) or a run folder."""


def record_inputs(run: Path, episodes: int) -> list[list[tuple[np.ndarray, dict]]]:
    """Joint angles and base-frame skeletons of ``episodes`` episodes driven by the policy."""
    cfg = load_run_config(run / "config.yaml")
    ctrl = HoldingController.load(run)
    env = HoldingEnv(**env_kwargs(cfg))
    out = []
    for seed in range(episodes):
        env.reset(seed=seed)
        ctrl.reset()
        steps, done = [], False
        while not done:
            scene = env.unwrapped.scene
            q = scene.arm_qpos()
            skeleton = {k: v - np.array([0.0, 0.0, TORSO_HEIGHT])
                        for k, v in scene.humanoid_keypoints().items()}
            steps.append((q, skeleton))
            target = ctrl.step_array(q, skeleton)
            _, _, done, _, _ = env.step(np.clip((target - q) / ctrl.action_scale, -1, 1))
        out.append(steps)
    return out


def time_steps(fn: Callable[[int, int], object], episodes: list[list], repeat: int
               ) -> list[float]:
    """Seconds of each call ``fn(episode, step)`` over ``repeat`` passes of all episodes."""
    times = []
    for _ in range(repeat):
        for e, steps in enumerate(episodes):
            for t in range(len(steps)):
                t0 = time.perf_counter()
                fn(e, t)
                times.append(time.perf_counter() - t0)
    return times


def _line(name: str, times: list[float]) -> str:
    ms = sorted(1e3 * t for t in times)
    p95 = ms[min(len(ms) - 1, int(0.95 * len(ms)))]
    return f"{name:34s} median {statistics.median(ms):7.3f} ms   p95 {p95:7.3f} ms   n={len(ms)}"


def run(iterations: int = 20, policy: str | Path = DEFAULT_POLICY, n_episodes: int = 5) -> None:
    """Record episodes, export the policy, time both back ends over ``iterations`` passes."""
    th.set_num_threads(1)
    run_dir = resolve_policy(policy)
    n_episodes = n_episodes if iterations > 1 else 1
    episodes = record_inputs(run_dir, n_episodes)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "policy.onnx"
        export_onnx(run_dir, path)
        ctrls = {"torch": HoldingController.load(run_dir), "onnx": HoldingController.load(path)}
    print(f"policy {run_dir}: {n_episodes} episodes x {len(episodes[0])} steps, "
          f"{iterations} passes, 1 thread each")
    for name, ctrl in ctrls.items():
        obs = [[ctrl.observe(q, sk) for q, sk in steps] for steps in episodes]
        state: dict = {}

        def policy_call(e: int, t: int, ctrl: HoldingController = ctrl, obs: list = obs,
                        state: dict = state) -> None:
            action, state["s"] = ctrl.model.predict(
                obs[e][t], state=None if t == 0 else state["s"],
                episode_start=np.array([t == 0]), deterministic=True)

        def controller_step(e: int, t: int, ctrl: HoldingController = ctrl) -> None:
            q, skeleton = episodes[e][t]
            ctrl.step_array(q, skeleton, reset=t == 0)

        print(_line(f"{name}: policy call", time_steps(policy_call, episodes, iterations)))
        print(_line(f"{name}: HoldingController.step", time_steps(controller_step, episodes,
                                                                  iterations)))


def main(argv: list[str] | None = None) -> None:
    """CLI: ``--policy``, ``--episodes``, ``--repeat``."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--policy", default=DEFAULT_POLICY)
    parser.add_argument("--episodes", type=int, default=5)
    parser.add_argument("--repeat", type=int, default=20)
    args = parser.parse_args(argv)
    run(args.repeat, args.policy, args.episodes)


if __name__ == "__main__":
    main()
