"""Gymnasium environments for whole-arm holding: ``wam/HoldUpright-v0``, ``wam/HoldHorizontal-v0``.

Registering needs only gymnasium; MuJoCo is imported when an environment is made.
"""

from __future__ import annotations

import gymnasium as gym

ENV_IDS = {"upright": "wam/HoldUpright-v0", "horizontal": "wam/HoldHorizontal-v0"}


def register() -> None:
    """Register both environments with gymnasium (idempotent)."""
    for scenario, env_id in ENV_IDS.items():
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point="wam.envs.holding:HoldingEnv",
                         kwargs={"scenario": scenario})


register()
