"""Build environments and the RecurrentPPO agent from a validated config."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np
from omegaconf import DictConfig, OmegaConf
from sb3_contrib import RecurrentPPO
from stable_baselines3.common.utils import LinearSchedule
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecEnv

from wam.agents.normalise import measure
from wam.agents.policy import TopologyExtractor, TopologyLstmPolicy
from wam.agents.rollout import EpisodeRecord, run_episodes
from wam.config import VEC_ENVS, body_params, domain_of
from wam.envs.holding import HoldingEnv
from wam.envs.reward import RewardParams
from wam.sim.controller import ControllerParams
from wam.sim.motion import MotionParams


def _mapping(node: DictConfig) -> dict[str, Any]:
    """A config node as a plain dict with string keys."""
    values = OmegaConf.to_container(node, resolve=True)
    assert isinstance(values, dict)
    return {str(k): v for k, v in values.items()}


def env_kwargs(cfg: DictConfig, **overrides: Any) -> dict[str, Any]:
    """Keyword arguments of ``HoldingEnv`` for a config (``overrides`` win)."""
    e = cfg.env
    kwargs: dict[str, Any] = {
        "scenario": cfg.scenario.name,
        "body": body_params(cfg),
        "motion": MotionParams(**_mapping(cfg.motion)),
        "obs": cfg.obs.name,
        "noise_sigma": float(cfg.noise.sigma),
        "max_steps": int(e.max_steps),
        "action_scale": float(e.action_scale),
        "reward_params": RewardParams(beta1=e.beta1, beta2=e.beta2, linking_ref=e.linking_ref),
        "controller": ControllerParams(max_time=e.controller_max_time),
        "laplacian_graph": str(e.laplacian_graph),
        "action": str(e.action),
        "domain": domain_of(cfg),
        "water": str(e.water),
    }
    kwargs.update(overrides)
    return kwargs


def _env_factory(kwargs: dict[str, Any]) -> Callable[[], gym.Env]:
    return lambda: HoldingEnv(**kwargs)


def make_vec_env(kwargs: dict[str, Any], n_envs: int, seed: int, kind: str = "subproc") -> VecEnv:
    """``n_envs`` copies of the env; env ``i`` is seeded ``seed + i`` at its first reset.

    Args:
        kwargs: ``HoldingEnv``'s keyword arguments.
        n_envs: how many envs.
        seed: the first env's seed.
        kind: one of ``VEC_ENVS`` (``wam.config``): ``subproc`` (one process per env; a single
            env stays in this process) or ``dummy`` (all in this process). The numbers are the
            same either way.

    Raises:
        ValueError: an unknown ``kind``.
    """
    if kind not in VEC_ENVS:
        raise ValueError(f"vec_env={kind!r} is not known; allowed: {', '.join(VEC_ENVS)}")
    fns = [_env_factory(kwargs) for _ in range(n_envs)]
    venv: VecEnv = SubprocVecEnv(fns, start_method="fork") if kind == "subproc" and n_envs > 1 \
        else DummyVecEnv(fns)
    venv.seed(seed)
    return venv


def fresh_episodes(model: RecurrentPPO, kwargs: dict[str, Any], n_envs: int, first_seed: int,
                   n: int, feed: str = "closed",
                   replay: list[list[dict[str, np.ndarray]]] | None = None,
                   kind: str = "subproc") -> list[EpisodeRecord]:
    """``n`` deterministic episodes of a new ``HoldingEnv(**kwargs)`` vector env, closed after.

    Args:
        model: the policy.
        kwargs: ``HoldingEnv``'s keyword arguments.
        n_envs: envs at a time (at most ``n``).
        first_seed: episode ``k`` is reset with seed ``first_seed + k``.
        n: how many episodes.
        feed: what the policy is fed (``wam.agents.rollout.FEEDS``).
        replay: the closed-loop observations a ``shuffled`` feed needs.
        kind: the env layout (``make_vec_env``; the same numbers either way).

    Returns:
        One ``EpisodeRecord`` per episode (``wam.agents.rollout.run_episodes``).
    """
    venv = make_vec_env(kwargs, min(n_envs, n), first_seed, kind)
    try:
        return run_episodes(model, venv, first_seed, n, feed, replay)
    finally:
        venv.close()


def fresh_draws(kwargs: dict[str, Any], first_seed: int, n: int) -> list[dict[str, Any]]:
    """What the env drew at the resets of ``fresh_episodes``' ``n`` episodes (placement, waves,
    drift, tilt: ``info["domain"]``), replayed from the same seeds without stepping. The draw
    happens at reset, before any action, so these are the values the episodes had, whatever
    the policy did; they say where a protocol's episodes fail without re-running them.

    Args:
        kwargs: ``HoldingEnv``'s keyword arguments, as given to ``fresh_episodes``.
        first_seed: episode ``k`` is reset with seed ``first_seed + k``.
        n: how many episodes.

    Returns:
        One ``info["domain"]`` dict per episode.
    """
    env = HoldingEnv(**kwargs)
    try:
        return [dict(env.reset(seed=first_seed + k)[1]["domain"]) for k in range(n)]
    finally:
        env.close()


def policy_kwargs(cfg: DictConfig) -> dict[str, Any]:
    """The policy's constructor arguments of a config (``algo.*``): the architecture that a
    saved state dict of the run fits."""
    a = cfg.algo
    kwargs: dict[str, Any] = {"initial_std": a.initial_std, "lstm_hidden_size": a.lstm_hidden_size}
    if a.obs_norm == "data":
        kwargs["features_extractor_kwargs"] = {"normalize": True}
    if a.critic == "separate":
        kwargs.update(shared_lstm=False, enable_critic_lstm=True)
    if a.memory == "none":
        kwargs["memory"] = False
    return kwargs


def build_model(cfg: DictConfig, venv: VecEnv, tensorboard_log: str | None,
                fit_normalisation: bool = True) -> RecurrentPPO:
    """RecurrentPPO with the paper's network, configured by ``cfg.algo``. With
    ``algo.obs_norm=data`` and ``fit_normalisation`` the observation scales are measured on the
    training env (``wam.agents.normalise``); pass ``False`` when a state dict will be loaded."""
    a = cfg.algo
    model = RecurrentPPO(
        TopologyLstmPolicy,
        venv,
        learning_rate=(LinearSchedule(a.learning_rate, 0.0, 1.0) if a.lr_schedule == "linear"
                       else a.learning_rate),
        n_steps=a.n_steps,
        batch_size=a.batch_size,
        n_epochs=a.n_epochs,
        gamma=a.gamma,
        gae_lambda=a.gae_lambda,
        clip_range=a.clip_range,
        ent_coef=a.ent_coef,
        vf_coef=a.vf_coef,
        max_grad_norm=a.max_grad_norm,
        policy_kwargs=policy_kwargs(cfg),
        tensorboard_log=tensorboard_log,
        seed=int(cfg.seed),
        device="cpu",
        verbose=0,
    )
    if a.obs_norm == "data" and fit_normalisation:
        stats = measure(env_kwargs(cfg), float(a.initial_std))
        extractor = model.policy.features_extractor
        assert isinstance(extractor, TopologyExtractor)
        extractor.set_normalisation(stats)
    return model
