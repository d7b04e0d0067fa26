"""``pictures``: rendered final holds per condition (Fig. 7, ``eval/holds/``) and the Fig. 4
matrices of one episode (``eval/matrices.npz``), of episodes chosen by a stated rule.

The rule (``RULE``, recorded in ``holds.json``): per condition, ``EPISODES`` deterministic
episodes with seeds ``PICTURE_SEED + k``, each placed by the condition's own draw (the paper's
test domain: a random placement in the square and wave phase), none rendered; then shown are
the first ``RANDOM`` of them whatever they did (random placements), the held one with the
lowest final Γ (the worst held) and the first failed one, where there is one (``choose``). Only
the chosen episodes are simulated again (deterministic by seed) and rendered. The matrices are
the first condition's first random placement. ``wam.protocols.video`` records the same choice.
"""

from __future__ import annotations

import io
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig

from wam.agents.rollout import deterministic_episode
from wam.envs.holding import HoldingEnv
from wam.files import atomic_write_bytes
from wam.protocols.common import PICTURE_SEED, env_kwargs

EPISODES, RANDOM = 20, 1
"""Episodes drawn per condition (N) and how many of the first are shown as they came (K)."""
RULE = ("per condition, {n} deterministic episodes (seeds {first}–{last}), each placed by the "
        "condition's own draw (the paper's test domain); shown: {shown}, the held one with the "
        "lowest final Γ (the worst held) and the first failed one, where there is one (held: "
        "final Γ above the success threshold)")


@dataclass(frozen=True)
class Drawn:
    """One drawn episode: its reset seed, final Γ and whether it was held (Γ-success)."""

    seed: int
    linking: float
    held: bool


@dataclass(frozen=True)
class Example:
    """A chosen episode: ``kind`` (``random``, ``worst-held``, ``failed``; the first a merged
    episode was chosen as) and ``why``, its caption (every reason it was chosen)."""

    kind: str
    episode: Drawn
    why: str


def rule(n: int = EPISODES, k: int = RANDOM, seed: int = PICTURE_SEED) -> str:
    """The rule's sentence for ``n`` episodes from ``seed``, ``k`` shown as they came."""
    shown = "the first (a random placement)" if k == 1 else f"the first {k} (random placements)"
    return RULE.format(n=n, first=seed, last=seed + n - 1, shown=shown)


def _state(ep: Drawn) -> str:
    return f"Γ {ep.linking:.2f} {'held' if ep.held else 'failed'}"


def choose(drawn: Sequence[Drawn], k: int = RANDOM) -> list[Example]:
    """The examples of ``drawn`` (in draw order): the first ``k``, the worst held, the first
    failed; an episode chosen twice is shown once, its ``why`` naming both reasons."""
    n, failed = len(drawn), [ep for ep in drawn if not ep.held]
    held = [ep for ep in drawn if ep.held]
    picks = [("random" if i == 0 else f"random-{i + 1}", ep,
              f"random placement, seed {ep.seed}: {_state(ep)}") for i, ep in enumerate(drawn[:k])]
    if held:
        worst = min(held, key=lambda ep: ep.linking)
        picks.append(("worst-held", worst, f"worst held of {n}: Γ {worst.linking:.2f}"))
    if failed:
        picks.append(("failed", failed[0], f"failed ({len(failed)} of {n} failed): "
                                           f"Γ {failed[0].linking:.2f}"))
    out: dict[int, Example] = {}
    for kind, ep, why in picks:
        if ep.seed in out:
            first = out[ep.seed]
            why = f"{first.why}; also the {why.split(':')[0]}"
            out[ep.seed] = Example(first.kind, ep, why)
        else:
            out[ep.seed] = Example(kind, ep, why)
    return list(out.values())


def draw(model: Any, env: Any, n: int = EPISODES, seed: int = PICTURE_SEED) -> list[Drawn]:
    """``n`` deterministic episodes of ``env`` (seeds ``seed + k``, the env's own placement)."""
    out = []
    for k in range(n):
        info = deterministic_episode(model, env, seed + k)[3]
        out.append(Drawn(seed + k, float(info["linking"]), bool(info["success"])))
    return out


def examples(cfg: DictConfig, model: Any, conditions: Mapping[str, dict], n: int = EPISODES,
             seed: int = PICTURE_SEED) -> dict[str, tuple[list[Drawn], list[Example]]]:
    """Per condition the drawn episodes and the chosen examples (``choose``)."""
    out = {}
    for condition, overrides in conditions.items():
        env = HoldingEnv(**env_kwargs(cfg, **overrides))
        drawn = draw(model, env, n, seed)
        env.close()
        out[condition] = (drawn, choose(drawn))
    return out


def image_name(condition: str, example: Example) -> str:
    """File stem of an example: the condition for the first random placement (the name the
    pictures always had), else ``<condition>-<kind>``."""
    return condition if example.kind == "random" else f"{condition}-{example.kind}"


def summary(drawn: Sequence[Drawn]) -> dict[str, int]:
    return {"drawn": len(drawn), "held": sum(ep.held for ep in drawn),
            "failed": sum(not ep.held for ep in drawn)}


def pictures(cfg: DictConfig, model: Any, conditions: dict[str, dict],
             out: Path, n: int = EPISODES) -> dict[str, Any]:
    """The rule's examples per condition rendered as ``holds/<name>.png`` and, for a W+L
    policy, the Fig. 4 matrices of the first condition's first example (``matrices.npz``);
    returns the ``holds.json`` content: ``rule``, ``matrices`` (which episode) and per
    condition the counts and its ``examples`` (``why``, seed, offset, Γ, held, image)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    holds: dict[str, Any] = {"rule": rule(n), "conditions": {}}
    chosen = examples(cfg, model, conditions, n)
    for condition, overrides in conditions.items():
        env = HoldingEnv(**env_kwargs(cfg, **overrides), render_mode="rgb_array")
        drawn, picks = chosen[condition]
        entry: dict[str, Any] = {**summary(drawn), "examples": []}
        for i, example in enumerate(picks):
            first, first_info, obs, info = deterministic_episode(model, env, example.episode.seed)
            if float(info["linking"]) != example.episode.linking:
                print(f"warning: {condition} seed {example.episode.seed} gave Γ "
                      f"{float(info['linking'])!r} again, {example.episode.linking!r} first",
                      file=sys.stderr)
            record = {"kind": example.kind, "why": example.why, "seed": example.episode.seed,
                      "offset": [float(x) for x in first_info["offset"]],
                      "linking": float(info["linking"]), "held": example.episode.held}
            try:
                image = env.render()
            except Exception as err:  # no OpenGL on this machine: keep the numbers, skip it
                print(f"warning: could not render {condition}: {err}", file=sys.stderr)
                image = None
            if image is not None:
                buf = io.BytesIO()
                plt.imsave(buf, image, format="png")
                name = f"holds/{image_name(condition, example)}.png"
                atomic_write_bytes(out / name, buf.getvalue())
                record["image"] = name
            entry["examples"].append(record)
            if i == 0 and condition == next(iter(conditions)) and cfg.obs.name == "wl":
                buf = io.BytesIO()
                np.savez(buf, writhe_first=first["writhe"], writhe_final=obs["writhe"],
                         laplacian_first=first["laplacian"], laplacian_final=obs["laplacian"],
                         linking_first=first_info["linking"], linking_final=info["linking"])
                atomic_write_bytes(out / "matrices.npz", buf.getvalue())
                holds["matrices"] = {"condition": condition, "why": example.why}
        holds["conditions"][condition] = entry
        env.close()
    return holds
