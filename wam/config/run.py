"""Typed configuration: the single source of truth for every setting of a run.

The dataclasses are registered in Hydra's ConfigStore as the schema of ``conf/config.yaml``, so
type errors (``body.height=abc``) fail at composition. ``validate`` checks ranges and choices
and raises ``ConfigError`` with one line naming the key, the bad value and what is allowed.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hydra.core.config_store import ConfigStore
from omegaconf import DictConfig, OmegaConf

from wam.envs.domain import Domain, from_dict
from wam.envs.policy_io import ACTIONS
from wam.envs.representation import GRAPHS, OBS_MODES
from wam.envs.reward import RewardParams
from wam.sim.controller import ControllerParams
from wam.sim.humanoid import PRESETS, HumanoidParams, make_params
from wam.sim.motion import MOTIONS, MotionParams
from wam.sim.scene import SCENARIOS
from wam.sim.water import WATER_MODES


class ConfigError(ValueError):
    """A configuration value outside what is allowed."""


@dataclass
class ScenarioConf:
    """``upright`` (shoulder drag) or ``horizontal`` (cradle lift)."""

    name: str = "upright"


@dataclass
class BodyConf:
    """A humanoid preset; any parameter set here (``body.height=1.9``) overrides the preset's,
    ``None`` keeps the preset value (see ``wam.sim.humanoid.PRESETS``)."""

    name: str = "standard"
    height: float | None = None
    shoulder_width: float | None = None
    torso_width: float | None = None
    torso_depth: float | None = None
    upper_arm_length: float | None = None
    forearm_length: float | None = None
    arm_radius: float | None = None
    arm_abduction: float | None = None
    mass: float | None = None


@dataclass
class ObsConf:
    """Observation mode: ``wl`` (Writhe + Laplacian), ``w`` (Writhe), ``pos`` (positions)."""

    name: str = "wl"


@dataclass
class MotionConf:
    """Humanoid motion: ``waves`` (bobbing), ``still``, ``floating`` (fixed, tilted)."""

    name: str = MotionParams.name
    amplitude: float = MotionParams.amplitude
    period: float = MotionParams.period
    tilt_pitch: float = MotionParams.tilt_pitch
    tilt_roll: float = MotionParams.tilt_roll


@dataclass
class NoiseConf:
    """Perception noise on the humanoid skeleton points (metres)."""

    sigma: float = 0.0


@dataclass
class EnvConf:
    """Episode, action and reward settings (the paper's Table I values). ``action``: ``delta``
    (the paper's) or ``absolute`` joint targets (``wam.envs.policy_io.ACTIONS``)."""

    max_steps: int = 10
    action_scale: float = 0.5
    beta1: float = RewardParams.beta1
    beta2: float = RewardParams.beta2
    linking_ref: float = RewardParams.linking_ref
    controller_max_time: float = ControllerParams.max_time
    laplacian_graph: str = "step"
    water: str = "anchor"
    action: str = "delta"


@dataclass
class DomainBodyConf:
    """Ranges ``[low, high]`` of the body parameters (``HumanoidParams``); ``null`` = fixed."""

    height: list[float] | None = None
    shoulder_width: list[float] | None = None
    torso_width: list[float] | None = None
    torso_depth: list[float] | None = None
    upper_arm_length: list[float] | None = None
    forearm_length: list[float] | None = None
    arm_radius: list[float] | None = None
    arm_abduction: list[float] | None = None
    mass: list[float] | None = None


@dataclass
class DomainConf:
    """What varies per episode in training (``wam.envs.domain.Domain``; units and reasons in
    ``conf/domain/*.yaml``). The schema's values are ``paper``'s: the paper's protocol (placement
    and wave phase only); the recipe (``conf/config.yaml``) sets a 0.50 m square."""

    name: str = "paper"
    body: DomainBodyConf = field(default_factory=DomainBodyConf)
    square: float | None = None
    offset: list[float] | None = None
    dz: list[float] | None = None
    yaw: list[float] | None = None
    roll: list[float] | None = None
    pitch: list[float] | None = None
    amplitude: list[float] | None = None
    period: list[float] | None = None
    drift_prob: float = 0.0
    drift_distance: list[float] = field(default_factory=lambda: [0.0, 0.0])
    drift_duration: float = 1.0
    drift_steps: list[int] = field(default_factory=lambda: [2, 6])
    curriculum: float = 0.0
    noise: list[float] | None = None


LR_SCHEDULES = ("constant", "linear")
"""``constant``: the learning rate throughout; ``linear``: annealed linearly to 0 by the last
episode (progress is counted in timesteps, so a resumed run continues the same schedule)."""
VEC_ENVS = ("subproc", "dummy")
"""How a run's envs are laid out (``wam.agents.factory.make_vec_env``): ``subproc``, one process
each (a lone run uses more than one core); ``dummy``, all in the calling process (no pipes or
pickling: less CPU per step, the better layout when processes run side by side). Both give the
same numbers (``tests/test_run.py``), so the run's identity does not depend on it."""


@dataclass
class AlgoConf:
    """RecurrentPPO settings. The schema's values are ``fast``'s (tuned for this machine);
    ``perceive`` (the recipe's, ``conf/config.yaml``) adds standardised observations and a critic
    of its own; ``paper`` maps the paper's per-episode schedule (see ``conf/algo/*.yaml``)."""

    name: str = "fast"
    n_envs: int = 8
    n_steps: int = 20
    batch_size: int = 80
    n_epochs: int = 10
    learning_rate: float = 3e-4
    gamma: float = 0.99
    gae_lambda: float = 0.95
    clip_range: float = 0.2
    ent_coef: float = 0.01
    vf_coef: float = 0.5
    max_grad_norm: float = 0.5
    initial_std: float = 0.3679
    lstm_hidden_size: int = 128
    vec_env: str = "subproc"
    lr_schedule: str = "linear"
    obs_norm: str = "none"
    critic: str = "shared"
    memory: str = "lstm"


OBS_NORMS = ("none", "data")
"""``none``: raw observations (the paper); ``data``: each observation entry standardised with a
mean and scale measured before training (``wam.agents.normalise``), stored in the policy."""
MEMORIES = ("lstm", "none")
"""``lstm``: the paper's recurrent policy; ``none``: the same layers run from a zero LSTM state
at every step, a feed-forward policy on the current observation (a diagnosis baseline)."""
CRITICS = ("shared", "separate")
"""``shared``: one LSTM for actor and critic, the value head on its detached output (the
paper's network); ``separate``: the critic has its own LSTM and trains it."""


@dataclass
class TrainConf:
    """Budget (episodes), checkpoints, online evaluation and the final evaluation."""

    episodes: int = 2000
    checkpoint_every: int = 200
    eval_every: int = 10
    eval_episodes: int = 1
    final_eval_episodes: int = 100
    progress: bool = True
    torch_threads: int = 1


@dataclass
class Config:
    """One experiment. ``seed`` stays untyped so the range sweeper can expand ``seed=0-4``."""

    scenario: ScenarioConf = field(default_factory=ScenarioConf)
    body: BodyConf = field(default_factory=BodyConf)
    obs: ObsConf = field(default_factory=ObsConf)
    motion: MotionConf = field(default_factory=MotionConf)
    algo: AlgoConf = field(default_factory=AlgoConf)
    train: TrainConf = field(default_factory=TrainConf)
    noise: NoiseConf = field(default_factory=NoiseConf)
    env: EnvConf = field(default_factory=EnvConf)
    domain: DomainConf = field(default_factory=DomainConf)
    experiment: str = "default"
    runs_root: str = "runs"
    seed: Any = 0


def register_configs() -> None:
    """Store the schema under the name ``wam_schema`` (used by ``conf/config.yaml``)."""
    ConfigStore.instance().store(name="wam_schema", node=Config)


EXPERIMENT_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9._-]*")
"""An experiment is one folder below ``runs_root``: no path separators, no ``..``, not hidden
(``.sweeps`` is Hydra's bookkeeping)."""


def _check(ok: bool, key: str, value: object, allowed: str) -> None:
    if not ok:
        raise ConfigError(f"{key}={value!r} is not allowed; allowed: {allowed}")


def body_params(cfg: DictConfig) -> HumanoidParams:
    """The humanoid of a config: its preset with the parameters set in ``cfg.body``."""
    values = OmegaConf.to_container(cfg.body, resolve=True)
    assert isinstance(values, dict)
    name = values.pop("name")
    _check(name in PRESETS, "body", name, ", ".join(PRESETS))
    overrides = {str(k): v for k, v in values.items() if v is not None}
    try:
        return make_params(str(name), **overrides)
    except ValueError as err:
        raise ConfigError(str(err)) from None


def domain_of(cfg: DictConfig) -> Domain:
    """The training domain of a config, validated (``ConfigError`` names the bad key)."""
    values = OmegaConf.to_container(cfg.domain, resolve=True)
    assert isinstance(values, dict)
    try:
        domain = from_dict({str(k): v for k, v in values.items()})
        domain.validate(int(cfg.env.max_steps))
    except (ValueError, TypeError) as err:
        raise ConfigError(str(err)) from None
    _check(domain.is_paper or cfg.scenario.name == "upright", "domain", domain.name,
           "paper for scenario=horizontal (the randomised ranges are the upright person's)")
    _check(domain.curriculum == 0.0 or not (domain.is_paper and domain.square is None),
           "domain.curriculum", domain.curriculum, "0 for a domain that randomises nothing "
           "beyond the paper's protocol (a curriculum widens a domain's ranges from the paper's)")
    _check(domain.noise is None or float(cfg.noise.sigma) == 0.0, "noise.sigma", cfg.noise.sigma,
           "0 when domain.noise draws the noise per episode (one of the two sets it)")
    return domain


ADDED_KEYS = {"env.laplacian_graph": "step", "algo.lr_schedule": "constant",
              "algo.obs_norm": "none", "algo.critic": "shared", "algo.memory": "lstm",
              "domain.name": "paper", "env.water": "anchor", "env.action": "delta",
              "domain.curriculum": 0.0, "domain.noise": None}
"""Keys added to the schema after runs were first made, with the value those older runs used
implicitly (which need not be today's default)."""


def load_run_config(path: str | Path) -> DictConfig:
    """A run's saved ``config.yaml``, validated; a key added since the run was made gets the
    value the run used (``ADDED_KEYS``), so older runs keep loading and mean what they meant."""
    saved = OmegaConf.load(path)
    for key, value in ADDED_KEYS.items():
        if OmegaConf.select(saved, key) is None:
            OmegaConf.update(saved, key, value)
    merged = OmegaConf.merge(OmegaConf.structured(Config), saved)
    assert isinstance(merged, DictConfig)
    return validate(merged)


def validate(cfg: DictConfig) -> DictConfig:
    """Check every range and choice; return the config with ``seed`` as an int."""
    seed = cfg.seed
    try:
        seed_int = int(seed)
        ok = str(seed_int) == str(seed).strip() and seed_int >= 0
    except (TypeError, ValueError):
        ok = False
    _check(ok, "seed", seed, "a non-negative integer, or a range a-b in a sweep")
    _check(EXPERIMENT_NAME.fullmatch(str(cfg.experiment)) is not None, "experiment",
           cfg.experiment, "a folder name of letters, digits, '.', '_' and '-' that starts with "
           "a letter or digit (no path separators)")
    _check(cfg.scenario.name in SCENARIOS, "scenario", cfg.scenario.name, ", ".join(SCENARIOS))
    _check(cfg.obs.name in OBS_MODES, "obs", cfg.obs.name, ", ".join(OBS_MODES))
    _check(cfg.motion.name in MOTIONS, "motion", cfg.motion.name, ", ".join(MOTIONS))
    _check(0.0 <= cfg.noise.sigma <= 1.0, "noise.sigma", cfg.noise.sigma, "0 <= sigma <= 1 (m)")
    _check(0.0 <= cfg.motion.amplitude <= 0.5, "motion.amplitude", cfg.motion.amplitude,
           "0 <= amplitude <= 0.5 (m)")
    _check(cfg.motion.period > 0, "motion.period", cfg.motion.period, "> 0 (s)")
    _check(cfg.train.episodes >= 1, "train.episodes", cfg.train.episodes, "an integer >= 1")
    _check(cfg.train.checkpoint_every >= 1, "train.checkpoint_every",
           cfg.train.checkpoint_every, ">= 1 episodes")
    _check(cfg.train.eval_every >= 1, "train.eval_every", cfg.train.eval_every, ">= 1 episodes")
    _check(cfg.train.eval_episodes >= 0, "train.eval_episodes", cfg.train.eval_episodes, ">= 0")
    _check(cfg.train.final_eval_episodes >= 1, "train.final_eval_episodes",
           cfg.train.final_eval_episodes, ">= 1")
    _check(cfg.env.max_steps >= 1, "env.max_steps", cfg.env.max_steps, ">= 1")
    _check(0 < cfg.env.action_scale <= 1, "env.action_scale", cfg.env.action_scale,
           "0 < scale <= 1 (rad per unit action)")
    _check(0 < cfg.env.controller_max_time <= 10, "env.controller_max_time",
           cfg.env.controller_max_time, "0 < t <= 10 (s)")
    _check(cfg.env.laplacian_graph in GRAPHS, "env.laplacian_graph", cfg.env.laplacian_graph,
           ", ".join(GRAPHS))
    _check(cfg.env.water in WATER_MODES, "env.water", cfg.env.water, ", ".join(WATER_MODES))
    _check(cfg.env.action in ACTIONS, "env.action", cfg.env.action, ", ".join(ACTIONS))
    a = cfg.algo
    _check(a.n_envs >= 1, "algo.n_envs", a.n_envs, ">= 1")
    _check(a.n_steps >= 1, "algo.n_steps", a.n_steps, ">= 1")
    _check(1 <= a.batch_size <= a.n_envs * a.n_steps, "algo.batch_size", a.batch_size,
           f"1 .. n_envs*n_steps = {a.n_envs * a.n_steps}")
    _check(a.n_epochs >= 1, "algo.n_epochs", a.n_epochs, ">= 1")
    _check(0 < a.learning_rate < 1, "algo.learning_rate", a.learning_rate, "0 < lr < 1")
    _check(0 < a.gamma <= 1, "algo.gamma", a.gamma, "0 < gamma <= 1")
    _check(a.initial_std > 0.01, "algo.initial_std", a.initial_std, "> 0.01")
    _check(a.vec_env in VEC_ENVS, "algo.vec_env", a.vec_env, ", ".join(VEC_ENVS))
    _check(a.lr_schedule in LR_SCHEDULES, "algo.lr_schedule", a.lr_schedule,
           ", ".join(LR_SCHEDULES))
    _check(a.obs_norm in OBS_NORMS, "algo.obs_norm", a.obs_norm, ", ".join(OBS_NORMS))
    _check(a.critic in CRITICS, "algo.critic", a.critic, ", ".join(CRITICS))
    _check(a.memory in MEMORIES, "algo.memory", a.memory, ", ".join(MEMORIES))
    _validate_numbers(cfg)  # issue 12 §3: finiteness and the ranges below (kept apart for merges)
    body_params(cfg)
    domain_of(cfg)
    cfg = cfg.copy()
    cfg.seed = seed_int
    return cfg


def _finite_floats(node: Any, prefix: str = "") -> list[tuple[str, float]]:
    """``(key, value)`` of every float in a config that is NaN or infinite."""
    if isinstance(node, dict):
        return [bad for k, v in node.items()
                for bad in _finite_floats(v, f"{prefix}{k}.")]
    if isinstance(node, float) and not math.isfinite(node):
        return [(prefix.rstrip("."), node)]
    return []


def _validate_numbers(cfg: DictConfig) -> None:
    """Every float finite (``env.beta1=nan`` would crash mid-training); ranges of the training
    settings ``validate`` does not check elsewhere."""
    plain = OmegaConf.to_container(cfg, resolve=True)
    for key, value in _finite_floats(plain):
        _check(False, key, value, "a finite number")
    a = cfg.algo
    _check(cfg.train.torch_threads >= 1, "train.torch_threads", cfg.train.torch_threads,
           "an integer >= 1")
    _check(a.lstm_hidden_size >= 1, "algo.lstm_hidden_size", a.lstm_hidden_size,
           "an integer >= 1")
    _check(0 <= a.gae_lambda <= 1, "algo.gae_lambda", a.gae_lambda, "0 <= lambda <= 1")
    _check(a.ent_coef >= 0, "algo.ent_coef", a.ent_coef, ">= 0")
    _check(a.vf_coef >= 0, "algo.vf_coef", a.vf_coef, ">= 0")
    _check(a.clip_range > 0, "algo.clip_range", a.clip_range, "> 0")
    _check(a.max_grad_norm > 0, "algo.max_grad_norm", a.max_grad_norm, "> 0")

