"""The paper's reward: linking level, its increment, and a penalty for arms above the shoulders."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class RewardParams:
    """``r_t = β1 (κ Δ_t + Γ_t − Γ_ref) − β2 (max(0, z_r) + max(0, z_l))`` with κ = 10."""

    beta1: float = 5.0
    beta2: float = 1.0
    linking_ref: float = 1.5
    delta_gain: float = 10.0


def reward(params: RewardParams, linking: float, previous_linking: float,
           z_r: float, z_l: float) -> float:
    """One step's reward; ``z_r``/``z_l`` are arm heights above the shoulders (clipped at 0)."""
    delta = linking - previous_linking
    level = params.beta1 * (params.delta_gain * delta + linking - params.linking_ref)
    return level - params.beta2 * (max(0.0, z_r) + max(0.0, z_l))
