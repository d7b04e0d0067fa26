"""Training-time randomisation: what varies from one episode to the next, and by how much.

A ``Domain`` holds ranges ``(low, high)`` for the body parameters, the placement, the person's
orientation, the waves and a mid-episode drift; ``None`` keeps the env's fixed value. The
``paper`` domain randomises only what the paper does (placement in the square, wave phase), so
the paper's protocol is reproduced draw for draw. ``sample`` draws one episode's values from the
env's generator; the drawn values are returned flat (``record``) for ``info`` and
``episodes.csv``. The named domains (``paper``, ``wide``) and the units of every key are in
``conf/domain/``; the generalisation grid's conditions are domains too (degenerate ranges).

A curriculum (``Domain.curriculum``) widens the ranges during training: ``Domain.at`` is the
domain at a difficulty between 0 (the paper's protocol) and 1 (the domain itself).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from wam.sim.humanoid import HumanoidParams
from wam.sim.motion import Drift, MotionParams
from wam.sim.scene import EpisodeCondition

Range = tuple[float, float]
BODY_KEYS = tuple(f.name for f in dataclasses.fields(HumanoidParams))
RECORD_KEYS = ("offset_x", "offset_y", "phase", "dz", "yaw", "roll", "pitch", "amplitude",
               "period", "drift_step", "drift_dx", "drift_dy", *(f"body_{k}" for k in BODY_KEYS))
"""The per-episode values a randomised episode records (``info["domain"]``, ``episodes.csv``)."""
DIFFICULTY_KEY = "difficulty"
"""The record's curriculum difficulty (``HoldingEnv.set_difficulty``), recorded only by an env
whose domain has a curriculum (so the logs of every other run keep their columns)."""
NOISE_KEY = "noise_sigma"
"""The record's perception noise σ (m) of the episode, recorded only by an env whose domain draws
it (``Domain.noise``), for the same reason."""


@dataclass(frozen=True)
class Domain:
    """Per-episode ranges (``None``: fixed at the env's value).

    Attributes:
        name: the domain's name (``paper``, ``wide``, or a grid condition's).
        body: ranges of ``HumanoidParams`` fields (m, rad, kg); an empty dict keeps the body.
        square: side of the placement square (m); ``None``: the scenario's.
        offset: a fixed placement offset ``(x, y)`` from the square's centre (m), instead of a
            uniform draw in the square (grid conditions such as "farther").
        dz: shift of the shoulder height (m).
        yaw: rotation about the vertical (rad).
        roll, pitch: tilt of the person (rad), applied in every motion when either is set.
        amplitude: half the peak-to-peak bob of the waves (m).
        period: wave period (s).
        drift_prob: probability that a current carries the person in an episode.
        drift_distance: how far it carries them (m), in a uniformly random horizontal direction.
        drift_duration: seconds over which the drift builds up.
        drift_steps: first and last env step (0-based) after whose arm move the drift may come.
        curriculum: the fraction of the training episodes over which the ranges widen linearly
            from the paper's protocol to their full width (``at``); 0: no curriculum.
        noise: perception noise σ (m) on the humanoid's skeleton points, drawn once per
            episode (instead of the env's fixed ``noise_sigma``): a policy that meets every
            noise level in training learns how far to trust what it sees.
    """

    name: str = "paper"
    body: dict[str, Range] = field(default_factory=dict)
    square: float | None = None
    offset: tuple[float, float] | None = None
    dz: Range | None = None
    yaw: Range | None = None
    roll: Range | None = None
    pitch: Range | None = None
    amplitude: Range | None = None
    period: Range | None = None
    drift_prob: float = 0.0
    drift_distance: Range = (0.0, 0.0)
    drift_duration: float = 1.0
    drift_steps: tuple[int, int] = (2, 6)
    curriculum: float = 0.0
    noise: Range | None = None

    def validate(self, max_steps: int) -> None:
        """Raise ``ValueError`` naming the first bad range and what is allowed."""
        ranges: dict[str, Range | None] = {f"body.{k}": v for k, v in self.body.items()}
        ranges.update(dz=self.dz, yaw=self.yaw, roll=self.roll, pitch=self.pitch,
                      amplitude=self.amplitude, period=self.period,
                      drift_distance=self.drift_distance, noise=self.noise)
        for key, r in ranges.items():
            if r is None:
                continue
            if len(r) != 2 or not all(math.isfinite(v) for v in r) or r[0] > r[1]:
                raise ValueError(f"domain.{key}={list(r)!r} is not a range; allowed: "
                                 f"[low, high] with finite low <= high")
        for key in self.body:
            if key not in BODY_KEYS:
                raise ValueError(f"domain.body.{key} is not a body parameter; allowed: "
                                 f"{', '.join(BODY_KEYS)}")
        if self.square is not None and not 0.0 <= self.square <= 1.0:
            raise ValueError(f"domain.square={self.square!r}; allowed: 0 <= square <= 1 (m)")
        if self.amplitude is not None and not 0.0 <= self.amplitude[0] <= self.amplitude[1] <= 0.5:
            raise ValueError(f"domain.amplitude={list(self.amplitude)!r}; "
                             f"allowed: within [0, 0.5] m")
        if self.noise is not None and not 0.0 <= self.noise[0] <= self.noise[1] <= 1.0:
            raise ValueError(f"domain.noise={list(self.noise)!r}; allowed: within [0, 1] m")
        if self.period is not None and not self.period[0] > 0.0:
            raise ValueError(f"domain.period={list(self.period)!r}; allowed: periods > 0 s")
        if not 0.0 <= self.drift_prob <= 1.0:
            raise ValueError(f"domain.drift_prob={self.drift_prob!r}; allowed: 0 <= p <= 1")
        if not self.drift_duration > 0.0:
            raise ValueError(f"domain.drift_duration={self.drift_duration!r}; allowed: > 0 s")
        lo, hi = self.drift_steps
        if self.drift_prob > 0.0 and not 0 <= lo <= hi < max_steps:
            raise ValueError(f"domain.drift_steps={[lo, hi]!r}; allowed: 0 <= first <= last < "
                             f"env.max_steps = {max_steps}")
        if not (isinstance(self.curriculum, int | float) and 0.0 <= self.curriculum <= 1.0):
            raise ValueError(f"domain.curriculum={self.curriculum!r}; allowed: 0 <= fraction <= 1 "
                             f"of the training episodes (0: no curriculum)")
        if self.curriculum > 0.0 and self.offset is not None:
            raise ValueError(f"domain.curriculum={self.curriculum!r} with a fixed domain.offset; "
                             f"allowed: a curriculum only with offset=null (a uniform placement)")

    @property
    def is_paper(self) -> bool:
        """True when nothing beyond the paper's placement and phase is randomised."""
        return self == Domain(name=self.name, square=self.square, curriculum=self.curriculum)

    def at(self, difficulty: float, body: HumanoidParams, square: float,
           motion: MotionParams) -> Domain:
        """The domain at a curriculum difficulty: every range shrunk toward the paper's value.

        A range ``(lo, hi)`` becomes ``(c + d·(lo − c), c + d·(hi − c))``, where ``c`` is the
        value the paper's protocol uses, clipped into ``[lo, hi]``: the env's body parameter,
        0 for ``dz``, ``yaw``, ``roll`` and ``pitch`` (the ``floating`` motion's own tilt for
        that motion), the motion's amplitude and period for the waves. The square goes from
        the scenario's to the domain's, ``drift_prob`` is scaled by ``d``. A range that
        collapses onto the env's own value is dropped (``None``), so at ``d = 0`` a domain
        whose ranges hold the paper's values is the paper's protocol, draw for draw.

        Args:
            difficulty: ``d`` in [0, 1]; 1 returns the domain itself.
            body: the env's fixed body.
            square: the scenario's placement square (m).
            motion: the env's motion.

        Returns:
            The shrunk domain (same name and ``curriculum``).

        Raises:
            ValueError: ``difficulty`` outside [0, 1].
        """
        d = difficulty
        if not (isinstance(d, int | float) and 0.0 <= d <= 1.0):
            raise ValueError(f"difficulty={d!r}; allowed: 0 <= difficulty <= 1")
        if d == 1.0:
            return self
        floating = motion.name == "floating"

        def shrink(r: Range | None, c: float, drop: bool = True) -> Range | None:
            if r is None:
                return None
            lo, hi = r
            centre = min(max(c, lo), hi)
            out = (centre + d * (lo - centre), centre + d * (hi - centre))
            return None if drop and out == (c, c) else out

        shrunk_body = {k: shrink(r, float(getattr(body, k))) for k, r in self.body.items()}
        new_square = None
        if self.square is not None:
            new_square = square + d * (self.square - square)
            new_square = None if new_square == square else new_square
        # roll and pitch are applied together (a set one makes the other 0): dropped together
        tilt = (motion.tilt_roll, motion.tilt_pitch) if floating else (0.0, 0.0)
        roll, pitch = shrink(self.roll, tilt[0], False), shrink(self.pitch, tilt[1], False)
        if roll in (None, (tilt[0],) * 2) and pitch in (None, (tilt[1],) * 2):
            roll = pitch = None
        return dataclasses.replace(
            self, body={k: r for k, r in shrunk_body.items() if r is not None},
            square=new_square, dz=shrink(self.dz, 0.0), yaw=shrink(self.yaw, 0.0),
            roll=roll, pitch=pitch, amplitude=shrink(self.amplitude, motion.amplitude),
            period=shrink(self.period, motion.period), drift_prob=d * self.drift_prob,
            noise=shrink(self.noise, 0.0))


@dataclass(frozen=True)
class EpisodeDraw:
    """One episode's drawn values: what the env applies and what it records."""

    body: HumanoidParams
    offset: np.ndarray
    phase: float
    condition: EpisodeCondition
    drift: Drift | None
    record: dict[str, float]
    noise: float | None = None
    """The episode's perception noise σ (m); ``None``: the env's own."""


def _uniform(rng: np.random.Generator, r: Range | None, default: float) -> float:
    if r is None:
        return default
    return float(rng.uniform(r[0], r[1])) if r[1] > r[0] else float(r[0])


def sample(domain: Domain, rng: np.random.Generator, body: HumanoidParams, square: float,
           motion: MotionParams) -> EpisodeDraw:
    """Draw one episode's body, placement, orientation, waves and drift.

    The placement offset and the wave phase are drawn first, as in the paper's protocol, so the
    ``paper`` domain consumes the generator exactly as the env always has.

    Args:
        domain: the ranges.
        rng: the env's generator (``env.np_random``).
        body: the env's fixed body (the values of parameters without a range).
        square: the scenario's placement square (m), used when ``domain.square`` is ``None``.
        motion: the env's motion (its values are kept where the domain has no range).

    Returns:
        The draw; ``record`` has every key of ``RECORD_KEYS`` (and ``NOISE_KEY`` when the
        domain draws the noise).
    """
    half = (square if domain.square is None else domain.square) / 2
    offset = rng.uniform(-half, half, size=2)
    phase = float(rng.uniform(0.0, 2 * np.pi))
    if domain.offset is not None:
        offset = np.asarray(domain.offset, dtype=float)
    values = {k: _uniform(rng, domain.body.get(k), getattr(body, k)) for k in BODY_KEYS}
    drawn_body = dataclasses.replace(body, **values) if domain.body else body
    if domain.body:
        drawn_body = _fit_torso(drawn_body)
    dz = _uniform(rng, domain.dz, 0.0)
    yaw = _uniform(rng, domain.yaw, 0.0)
    tilted = domain.roll is not None or domain.pitch is not None
    roll = _uniform(rng, domain.roll, 0.0)
    pitch = _uniform(rng, domain.pitch, 0.0)
    amplitude = _uniform(rng, domain.amplitude, motion.amplitude)
    period = _uniform(rng, domain.period, motion.period)
    episode_motion = None
    if domain.amplitude is not None or domain.period is not None:
        episode_motion = dataclasses.replace(motion, amplitude=amplitude, period=period)
    drift = None
    if domain.drift_prob > 0.0 and rng.uniform() < domain.drift_prob:
        distance = _uniform(rng, domain.drift_distance, 0.0)
        angle = float(rng.uniform(0.0, 2 * np.pi))
        step = int(rng.integers(domain.drift_steps[0], domain.drift_steps[1] + 1))
        drift = Drift(step, distance * math.cos(angle), distance * math.sin(angle),
                      domain.drift_duration)
    condition = EpisodeCondition(motion=episode_motion, dz=dz, yaw=yaw,
                                 tilt=(roll, pitch) if tilted else None)
    record: dict[str, float] = {
        "offset_x": float(offset[0]), "offset_y": float(offset[1]), "phase": phase, "dz": dz,
        "yaw": yaw, "roll": roll, "pitch": pitch, "amplitude": amplitude, "period": period,
        "drift_step": float(drift.step) if drift else -1.0,
        "drift_dx": drift.dx if drift else 0.0, "drift_dy": drift.dy if drift else 0.0,
    }
    record.update({f"body_{k}": float(getattr(drawn_body, k)) for k in BODY_KEYS})
    noise = None
    if domain.noise is not None:  # drawn last: every other draw stays as without it
        noise = _uniform(rng, domain.noise, 0.0)
        record[NOISE_KEY] = noise
    return EpisodeDraw(drawn_body, offset, phase, condition, drift, record, noise)


def _fit_torso(body: HumanoidParams) -> HumanoidParams:
    """Independent draws can give a torso wider than the shoulders allow; narrow it to the
    limit ``HumanoidParams.validate`` enforces (shoulder width + 0.15 m)."""
    limit = body.shoulder_width + 0.15
    return body if body.torso_width <= limit else dataclasses.replace(body, torso_width=limit)


def from_dict(values: dict[str, Any]) -> Domain:
    """A ``Domain`` from a plain mapping (a config node): lists become tuples, ``None`` stays."""
    kwargs: dict[str, Any] = {}
    for f in dataclasses.fields(Domain):
        if f.name not in values:
            continue
        v = values[f.name]
        if f.name == "body":
            kwargs["body"] = {k: tuple(float(x) for x in r) for k, r in (v or {}).items()
                              if r is not None}
        elif isinstance(v, list | tuple):
            kwargs[f.name] = tuple(v)
        else:
            kwargs[f.name] = v
    unknown = set(values) - {f.name for f in dataclasses.fields(Domain)}
    if unknown:
        raise ValueError(f"domain.{sorted(unknown)[0]} is not a domain key; allowed: "
                         f"{', '.join(f.name for f in dataclasses.fields(Domain))}")
    return Domain(**kwargs)
