"""The training logs of a run folder: the columns of ``episodes.csv`` and ``online_eval.csv``.

Defined here, beside the callback that writes them (``wam.agents.callbacks``), in a module with
no heavy imports, so the report reads them without loading torch.
"""

from __future__ import annotations

import csv
from pathlib import Path

from wam.envs.domain import DIFFICULTY_KEY, NOISE_KEY
from wam.envs.domain import RECORD_KEYS as DOMAIN_RECORD_KEYS
from wam.files import atomic_path

OUTCOME_FIELDS = ["episode", "timesteps", "reward_mean", "reward_sum", "final_linking", "success",
                  "wall_time"]
"""The first columns of ``episodes.csv``: the episode's outcome (every run has them)."""
EPISODE_FIELDS = [*OUTCOME_FIELDS, *DOMAIN_RECORD_KEYS]
"""Columns of ``episodes.csv``: one row per training episode, its outcome and then what its
domain drew (``wam.envs.domain``; runs made before these existed lack them)."""


def episode_fields(curriculum: bool = False, noise: bool = False) -> list[str]:
    """The columns of a run's ``episodes.csv``.

    Args:
        curriculum: the run has a curriculum (``domain.curriculum > 0``): its episodes record
            their difficulty, the last column.
        noise: the run's domain draws the perception noise per episode (``domain.noise``): its
            episodes record their σ (``noise_sigma``), before the difficulty.

    Returns:
        ``EPISODE_FIELDS``, plus ``noise_sigma`` and ``difficulty`` where they apply.
    """
    return [*EPISODE_FIELDS, *([NOISE_KEY] if noise else []),
            *([DIFFICULTY_KEY] if curriculum else [])]


EVAL_FIELDS = ["episode", "linking", "success_rate", "n"]
"""Columns of ``online_eval.csv``: one row per online evaluation."""


def truncate_csv(path: Path, fields: list[str], max_episode: int) -> None:
    """Keep the header and the rows with ``episode <= max_episode`` (resume consistency).

    Args:
        path: a log CSV of a run (nothing happens when it does not exist).
        fields: its columns (``episode_fields(...)`` or ``EVAL_FIELDS``).
        max_episode: the episode count of the checkpoint the run resumes from.
    """
    if not path.exists():
        return
    with path.open(newline="") as f:
        rows = [r for r in csv.DictReader(f) if int(r["episode"]) <= max_episode]
    with atomic_path(path) as tmp, tmp.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=fields)
        writer.writeheader()
        writer.writerows(rows)
