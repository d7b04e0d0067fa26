"""Wall time of one RecurrentPPO update (``train()`` call) with ``TopologyLstmPolicy``.

Compares the policy's single-call LSTM ``_process_sequence`` with sb3-contrib's stock one (which
unrolls the LSTM step by step in Python whenever an episode start is in the batch -- always, with
10-step episodes) on a dummy env with the upright ``wl`` shapes. Also checks that both variants
end with the same parameters for the same seed. Prints timings only.

Run: ``python benchmarks/bench_policy.py [--updates N]``; ``run(iterations=N)`` is the same
without the command line (tests call it with one update).
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th
from gymnasium import spaces
from sb3_contrib import RecurrentPPO
from sb3_contrib.common.recurrent.policies import RecurrentActorCriticPolicy
from stable_baselines3.common.vec_env import DummyVecEnv

from wam.agents.policy import TopologyLstmPolicy


class UprightWlEnv(gym.Env):
    """Random upright ``wl`` observations, 10-step episodes ending with ``terminated=True``."""

    def __init__(self, horizon: int = 10) -> None:
        self.observation_space = spaces.Dict(
            {
                "writhe": spaces.Box(-0.5, 0.5, (20, 14), np.float32),
                "laplacian": spaces.Box(-np.inf, np.inf, (38, 3), np.float32),
            }
        )
        self.action_space = spaces.Box(-1.0, 1.0, (14,), np.float32)
        self.horizon = horizon
        self._t = 0

    def _obs(self) -> dict[str, np.ndarray]:
        return {
            "writhe": self.np_random.uniform(-0.5, 0.5, (20, 14)).astype(np.float32),
            "laplacian": self.np_random.normal(size=(38, 3)).astype(np.float32),
        }

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        super().reset(seed=seed)
        self._t = 0
        return self._obs(), {}

    def step(
        self, action: np.ndarray
    ) -> tuple[dict[str, np.ndarray], float, bool, bool, dict[str, Any]]:
        self._t += 1
        reward = -float(np.mean((action - 0.5) ** 2))
        return self._obs(), reward, self._t >= self.horizon, False, {}


class StockSequencePolicy(TopologyLstmPolicy):
    """Same network, with sb3-contrib's original (Python-loop) ``_process_sequence``."""

    _process_sequence = staticmethod(RecurrentActorCriticPolicy._process_sequence)


def time_updates(
    policy_class: type[TopologyLstmPolicy],
    n_envs: int,
    n_steps: int,
    batch_size: int,
    n_epochs: int,
    updates: int,
) -> tuple[list[float], dict[str, th.Tensor]]:
    """Run ``updates`` rollout+train iterations; return per-``train()`` seconds and parameters."""
    env = DummyVecEnv([UprightWlEnv] * n_envs)
    model = RecurrentPPO(
        policy_class,
        env,
        n_steps=n_steps,
        batch_size=batch_size,
        n_epochs=n_epochs,
        seed=0,
        device="cpu",
    )
    times: list[float] = []
    train: Callable[[], None] = model.train

    def timed_train() -> None:
        start = time.perf_counter()
        train()
        times.append(time.perf_counter() - start)

    model.train = timed_train  # type: ignore[method-assign]
    model.learn(total_timesteps=updates * n_envs * n_steps)
    return times, model.policy.state_dict()


def run(iterations: int = 6) -> None:
    """Time both ``_process_sequence`` variants in three PPO settings and print the figures.

    Args:
        iterations: ``train()`` calls per measurement (the first is warm-up when there are more).
    """
    settings = [
        (8, 20, 80, 4),
        (8, 10, 80, 4),
        (8, 20, 80, 10),
    ]
    print(f"torch {th.__version__}, threads={th.get_num_threads()}, updates={iterations}")
    print(
        f"{'n_envs':>6} {'n_steps':>7} {'batch':>5} {'epochs':>6} | "
        f"{'stock ms/train':>14} {'ours ms/train':>13} {'speed-up':>8} | max|param diff|"
    )
    for n_envs, n_steps, batch_size, n_epochs in settings:
        results = {}
        for name, cls in (("stock", StockSequencePolicy), ("ours", TopologyLstmPolicy)):
            times, params = time_updates(cls, n_envs, n_steps, batch_size, n_epochs, iterations)
            # The first update includes warm-up (allocations, lazy init); report the median.
            results[name] = (statistics.median(times[1:] or times), params)
        stock_t, stock_p = results["stock"]
        ours_t, ours_p = results["ours"]
        diff = max((stock_p[k] - ours_p[k]).abs().max().item() for k in stock_p)
        print(
            f"{n_envs:>6} {n_steps:>7} {batch_size:>5} {n_epochs:>6} | "
            f"{1e3 * stock_t:>14.1f} {1e3 * ours_t:>13.1f} {stock_t / ours_t:>7.2f}x | {diff:.2e}"
        )


def main(argv: Sequence[str] | None = None) -> None:
    """The command line: one torch thread, then ``run`` with ``--updates``."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--updates", type=int, default=6, help="train() calls per measurement")
    args = parser.parse_args(argv)
    th.set_num_threads(1)
    run(args.updates)


if __name__ == "__main__":
    main()
