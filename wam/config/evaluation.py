"""The schemas of the protocols' command lines and their checks.

``python -m wam.evaluate`` (``EvalConf``, ``conf/evaluate.yaml``; its generalisation grid
``GeneralizationConf``, ``conf/generalization/*.yaml``) and ``python -m wam.transport``
(``TransportConf``, ``conf/transport.yaml``), registered in Hydra's ConfigStore as
``evaluate_schema`` and ``transport_schema``. ``validate_eval`` and ``validate_transport``
check the composed configs (``ValueError`` with one line naming the key, the bad value and what
is allowed); ``wam.cli.run_checked`` runs them before the command does anything.

The protocols' names are ``EVAL_PROTOCOLS`` (the evaluation code registers one runner per
name), the grid's condition kinds ``GRID_KINDS``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from hydra.core.config_store import ConfigStore
from omegaconf import DictConfig, OmegaConf

from wam.config.run import VEC_ENVS
from wam.envs.domain import Domain, from_dict
from wam.sim.humanoid import PRESETS
from wam.sim.transport_scene import LIFT_SELF_SUPPORT, LIFT_SQUEEZE, TASKS, check_lift_shares
from wam.sim.water import WATER_MODES

__all__ = ["EVAL_PROTOCOLS", "GRID_KINDS", "Condition", "EvalConf", "GeneralizationConf",
           "TransportConf", "TransportSettings", "body_list", "load_grid", "output_stem",
           "register_schemas", "validate_eval", "validate_transport"]

EVAL_PROTOCOLS = ("success", "floating", "noise", "controls", "pictures", "generalization", "video",
                  "water")
"""The protocols of ``python -m wam.evaluate`` (``protocols=[...]``), in the order they run."""
GRID_KINDS = ("training", "interpolation", "extrapolation")
"""What a generalisation condition is relative to the training domain."""


@dataclass
class GeneralizationConf:
    """The generalisation grid (``conf/generalization/*.yaml``; ``wam.protocols.generalization``):
    episodes per condition, control episodes (0: closed loop only) and the conditions, each a
    ``kind`` plus domain keys (checked by ``load_grid``)."""

    episodes: int = 100
    control_episodes: int = 50
    controls: bool = True
    conditions: dict[str, Any] = field(default_factory=dict)


@dataclass
class EvalConf:
    """``python -m wam.evaluate`` (see ``conf/evaluate.yaml``)."""

    run_dir: str | None = None
    protocols: list[str] = field(default_factory=lambda: ["success", "floating", "noise",
                                                          "pictures"])
    batches: int = 5
    episodes: int = 100
    sigmas: list[float] = field(default_factory=lambda: [0.0, 0.1, 0.2, 0.3])
    n_envs: int = 8
    vec_env: str = "subproc"
    generalization: GeneralizationConf = field(default_factory=GeneralizationConf)


@dataclass
class TransportConf:
    """``python -m wam.transport`` (see ``conf/transport.yaml``). ``bodies`` stays untyped so
    ``bodies=slim`` is accepted for ``[slim]``."""

    run_dir: str | None = None
    task: str = "drag"
    bodies: Any = field(default_factory=lambda: ["standard", "slim", "stout"])
    episodes: int = 50
    lift_self_support: float = 0.5
    lift_gravcomp: float = 0.0
    lift_squeeze: float = 0.25
    hold_keeping: bool = True
    water: str | None = None
    frames: bool = True
    video: bool = False


def register_schemas() -> None:
    """Store ``EvalConf`` and ``TransportConf`` as ``evaluate_schema`` / ``transport_schema``."""
    store = ConfigStore.instance()
    store.store(name="evaluate_schema", node=EvalConf)
    store.store(name="transport_schema", node=TransportConf)


@dataclass(frozen=True)
class Condition:
    """One grid condition: its name, ``interpolation``/``extrapolation`` and its domain."""

    name: str
    kind: str
    domain: Domain


def load_grid(node: DictConfig | dict[str, Any]) -> dict[str, Condition]:
    """The conditions of a grid config (``conditions: {name: {kind, **domain keys}}``).

    Args:
        node: the ``conditions`` mapping of a ``GeneralizationConf``.

    Returns:
        Name → condition, in the config's order (the order fixes the seeds).

    Raises:
        ValueError: naming a condition with an unknown kind or a bad domain key/range.
    """
    values = OmegaConf.to_container(node, resolve=True) if isinstance(node, DictConfig) else node
    assert isinstance(values, dict)
    grid: dict[str, Condition] = {}
    for key, spec in values.items():
        name, spec = str(key), dict(spec)
        kind = spec.pop("kind", None)
        if kind not in GRID_KINDS:
            raise ValueError(f"generalization.conditions.{name}.kind={kind!r}; allowed: "
                             f"{', '.join(GRID_KINDS)}")
        try:
            domain = from_dict({"name": name, **spec})
            domain.validate(10)
        except ValueError as err:
            raise ValueError(f"generalization.conditions.{name}: {err}") from None
        grid[name] = Condition(name, kind, domain)
    return grid


def validate_eval(ecfg: DictConfig) -> None:
    """Check the ranges and choices of a composed ``EvalConf``.

    Args:
        ecfg: the composed ``conf/evaluate.yaml``.

    Raises:
        ValueError: one line naming the key, its value and what is allowed.
    """
    bad = [p for p in ecfg.protocols if p not in EVAL_PROTOCOLS]
    if bad:
        raise ValueError(f"protocols={bad[0]!r} is not known; allowed: "
                         f"{', '.join(EVAL_PROTOCOLS)}")
    for key in ("batches", "episodes", "n_envs"):
        if ecfg[key] < 1:
            raise ValueError(f"{key}={ecfg[key]} is not allowed; allowed: an integer >= 1")
    if ecfg.vec_env not in VEC_ENVS:
        raise ValueError(f"vec_env={ecfg.vec_env!r} is not known; allowed: {', '.join(VEC_ENVS)}")
    for s in ecfg.sigmas:
        if not 0.0 <= s <= 1.0:
            raise ValueError(f"sigmas={s} is not allowed; allowed: 0 <= sigma <= 1 (m)")
    g = ecfg.generalization
    if g.episodes < 1 or not 0 <= g.control_episodes <= g.episodes:
        raise ValueError(f"generalization.control_episodes={g.control_episodes} is not allowed; "
                         f"allowed: 0 <= control_episodes <= episodes = {g.episodes} (>= 1)")
    load_grid(g.conditions)


def output_stem(task: str, self_support: float = LIFT_SELF_SUPPORT,
                water: str | None = None) -> str:
    """Name stem of a run's transport plot and frames.

    Args:
        task: the transport task.
        self_support: a lift's self-support.
        water: the water override (``None``: the run's own).

    Returns:
        ``transport_<task>`` for a drag and a lift at the default ``LIFT_SELF_SUPPORT``; a lift
        at another self-support gets ``-full`` (0, full weight) or ``-ss<percent>``, and a drag
        or lift in ``water=buoyant`` gets ``-buoyant``, so that none replaces the default
        files (``cradle`` is always buoyant and keeps its name).
    """
    stem = f"transport_{task}"
    if task == "lift" and not math.isclose(self_support, LIFT_SELF_SUPPORT):
        stem += "-full" if self_support == 0.0 else f"-ss{100 * self_support:g}"
    if water == "buoyant" and task != "cradle":
        stem += "-buoyant"
    return stem


@dataclass(frozen=True)
class TransportSettings:
    """What one transport protocol does with each body (``conf/transport.yaml``'s keys).

    Attributes:
        task: ``drag`` (slide the robot 1 m backwards through the water) or ``lift`` (raise
            its torso 0.15 m with the person seated under normal gravity); see ``TASKS``.
        episodes: holds (and transports) per body, >= 1.
        lift_self_support: lift only, share of its weight the person carries on its legs.
        lift_gravcomp: lift only, share of the weight compensated on top (a probe).
        lift_squeeze: lift only, with ``hold_keeping``, share of the hold's pressing the arms
            keep after release, in [0, 1].
        hold_keeping: at release the arms hold where they are (targets = measured angles)
            instead of keeping the policy's last targets, which usually lie inside the body.
        water: the water model of the hold and the transport (``wam.sim.water``); ``None``:
            the run's own (``env.water``). ``cradle`` needs ``buoyant``.

    Raises:
        ValueError: one line naming the bad key, its value and what is allowed.
    """

    task: str = "drag"
    episodes: int = 50
    lift_self_support: float = LIFT_SELF_SUPPORT
    lift_gravcomp: float = 0.0
    lift_squeeze: float = LIFT_SQUEEZE
    hold_keeping: bool = True
    water: str | None = None

    def __post_init__(self) -> None:
        if self.task not in TASKS:
            raise ValueError(f"task={self.task!r} is not known; allowed: {', '.join(TASKS)}")
        if self.water is not None and self.water not in WATER_MODES:
            raise ValueError(f"water={self.water!r} is not known; allowed: "
                             f"{', '.join(WATER_MODES)} (or null: the run's own)")
        if isinstance(self.episodes, bool) or not (isinstance(self.episodes, int)
                                                   and self.episodes >= 1):
            raise ValueError(f"episodes={self.episodes!r} must be an integer >= 1")
        check_lift_shares(self.lift_gravcomp, self.lift_self_support)
        if not 0.0 <= self.lift_squeeze <= 1.0:
            raise ValueError(f"lift_squeeze={self.lift_squeeze!r} out of range; allowed [0, 1]")

    @classmethod
    def from_conf(cls, tcfg: DictConfig) -> TransportSettings:
        """The settings of a ``python -m wam.transport`` config (checked).

        Args:
            tcfg: the composed ``conf/transport.yaml``.

        Returns:
            The settings, with ``episodes`` as given (not coerced, so a float is refused).
        """
        return cls(task=str(tcfg.task), episodes=tcfg.episodes,
                   lift_self_support=float(tcfg.lift_self_support),
                   lift_gravcomp=float(tcfg.lift_gravcomp),
                   lift_squeeze=float(tcfg.lift_squeeze), hold_keeping=bool(tcfg.hold_keeping),
                   water=None if tcfg.get("water") is None else str(tcfg.water))

    @property
    def stem(self) -> str:
        """Name stem of the plot and frames of this protocol (``output_stem``)."""
        return output_stem(self.task, self.lift_self_support, self.water)

    @property
    def self_support(self) -> float:
        """The ``self_support`` recorded in the CSV: the lift's share, NaN for a drag."""
        return self.lift_self_support if self.task == "lift" else np.nan


def body_list(tcfg: DictConfig) -> list[str]:
    """``tcfg.bodies`` as a list of names (``bodies=slim`` is accepted for ``[slim]``)."""
    bodies = tcfg.bodies
    return [str(bodies)] if isinstance(bodies, str) else [str(b) for b in bodies]


def validate_transport(tcfg: DictConfig) -> TransportSettings:
    """Check a composed ``TransportConf``; return its settings.

    Args:
        tcfg: the composed ``conf/transport.yaml``.

    Returns:
        The transport settings (the bodies and ``video`` are checked too).

    Raises:
        ValueError: one line naming the key, its value and what is allowed.
    """
    settings = TransportSettings.from_conf(tcfg)
    bad = [b for b in body_list(tcfg) if b not in PRESETS]
    if bad:
        raise ValueError(f"bodies={bad[0]!r} is not a preset; allowed: {', '.join(PRESETS)}")
    if not isinstance(tcfg.get("video", False), bool):
        raise ValueError(f"video={tcfg.video!r} is not allowed; allowed: true, false")
    return settings
