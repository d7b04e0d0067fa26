"""``pictures``: a rendered final hold per condition (Fig. 7, ``eval/holds/``) and the Fig. 4
matrices of one episode (``eval/matrices.npz``)."""

from __future__ import annotations

import io
import sys
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig
from sb3_contrib import RecurrentPPO

from wam.agents.rollout import deterministic_episode
from wam.envs.holding import HoldingEnv
from wam.files import atomic_write_bytes
from wam.protocols.common import PICTURE_SEED, env_kwargs


def pictures(cfg: DictConfig, model: RecurrentPPO, conditions: dict[str, dict],
             out: Path) -> dict[str, Any]:
    """A rendered final hold per condition (``holds/<condition>.png``) and, for a W+L policy,
    the Fig. 4 matrices of the first condition's episode (``matrices.npz``); returns the
    ``holds.json`` content."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    holds: dict[str, Any] = {}
    for condition, overrides in conditions.items():
        kwargs = env_kwargs(cfg, **overrides)
        env = HoldingEnv(**kwargs, render_mode="rgb_array")
        first, first_info, obs, info = deterministic_episode(
            model, env, PICTURE_SEED, {"offset": [0.0, 0.0]})
        first_linking = first_info["linking"]
        try:
            image = env.render()
        except Exception as err:  # no OpenGL on this machine: keep the numbers, skip the picture
            print(f"warning: could not render {condition}: {err}", file=sys.stderr)
            image = None
        if image is not None:
            buf = io.BytesIO()
            plt.imsave(buf, image, format="png")
            atomic_write_bytes(out / "holds" / f"{condition}.png", buf.getvalue())
            holds[condition] = {"linking": float(info["linking"]),
                                "image": f"holds/{condition}.png"}
        if condition == next(iter(conditions)) and cfg.obs.name == "wl":
            buf = io.BytesIO()
            np.savez(buf, writhe_first=first["writhe"], writhe_final=obs["writhe"],
                     laplacian_first=first["laplacian"], laplacian_final=obs["laplacian"],
                     linking_first=first_linking, linking_final=info["linking"])
            atomic_write_bytes(out / "matrices.npz", buf.getvalue())
        env.close()
    return holds
