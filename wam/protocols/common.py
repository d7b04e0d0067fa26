"""What every evaluation protocol shares: the paper's test domain, the run's policy, the seeds.

Every protocol but ``generalization`` runs the paper's test domain whatever the run was trained
on (placement in the square and wave phase only): ``env_kwargs``. Seeds are fixed per
protocol, so results are deterministic.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pandas as pd
from omegaconf import DictConfig
from sb3_contrib import RecurrentPPO

from wam.agents.factory import env_kwargs as run_env_kwargs
from wam.agents.storage import load_run_policy
from wam.envs.domain import Domain
from wam.files import atomic_write_text

SUCCESS_SEED, NOISE_SEED, PICTURE_SEED = 2_000_000, 3_000_000, 4_000_000


def env_kwargs(cfg: DictConfig, **overrides: Any) -> dict[str, Any]:
    """The run's env in the paper's test domain (``overrides`` win)."""
    return run_env_kwargs(cfg, **{"domain": Domain(), **overrides})


def load_run(run_dir: Path) -> tuple[DictConfig, RecurrentPPO]:
    """The validated config and the final policy of a run, loaded weights-only
    (``wam.agents.storage``; ``PolicyFileError`` for a file that cannot be)."""
    return load_run_policy(run_dir)


def write_csv(path: Path, frame: pd.DataFrame) -> None:
    """``frame`` as ``path`` (no index), written atomically (``wam.files``)."""
    atomic_write_text(path, frame.to_csv(index=False))
