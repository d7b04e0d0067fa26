"""The two fully-connected base layers of the paper's network (one first layer per observation
key, then a merging layer): the features extractor of ``wam.agents.policy.TopologyLstmPolicy``.

Nothing here knows about the simulator or the environment.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from torch import nn

__all__ = ["TopologyExtractor"]


class TopologyExtractor(BaseFeaturesExtractor):
    """The two fully-connected base layers of the paper's network.

    Each observation key (e.g. ``"writhe"`` ``(20, 14)``, ``"laplacian"`` ``(38, 3)``,
    ``"positions"`` ``(38, 3)``) is flattened and goes through its own ``Linear + ReLU`` first layer
    of width ``branch_dim``; the branch outputs are concatenated and passed through a second
    ``Linear + ReLU`` of width ``features_dim``. Keys are processed in sorted order so that the
    parameter layout (and the concatenation order) does not depend on the order of the ``Dict``.

    With ``normalize=True`` every observation entry is first standardised,
    ``(x - mean) / scale``, with per-entry buffers ``obs_mean_<key>``/``obs_scale_<key>`` (identity
    until ``set_normalisation`` fills them; saved in the ``state_dict``, so a deployed or
    exported policy carries its own normalisation).

    Args:
        observation_space: ``spaces.Dict`` of ``Box`` spaces, at least one key.
        branch_dim: width of each per-key first layer.
        features_dim: width of the second (merging) layer, i.e. the LSTM input size.
        normalize: standardise the inputs with the stored per-entry mean and scale.
    """

    def __init__(
        self,
        observation_space: gym.Space,
        branch_dim: int = 128,
        features_dim: int = 128,
        normalize: bool = False,
    ) -> None:
        if not isinstance(observation_space, spaces.Dict) or len(observation_space.spaces) == 0:
            raise ValueError(
                f"TopologyExtractor needs a non-empty spaces.Dict, got {observation_space!r}"
            )
        for key, space in observation_space.spaces.items():
            if not isinstance(space, spaces.Box):
                raise ValueError(f"observation key {key!r} must be a Box, got {space!r}")
        super().__init__(observation_space, features_dim)
        self.keys: list[str] = sorted(observation_space.spaces)
        self.branches = nn.ModuleDict(
            {
                key: nn.Sequential(
                    nn.Flatten(),
                    nn.Linear(
                        int(np.prod(_shape(observation_space.spaces[key]))),
                        branch_dim,
                    ),
                    nn.ReLU(),
                )
                for key in self.keys
            }
        )
        self.merge = nn.Sequential(
            nn.Linear(branch_dim * len(self.keys), features_dim),
            nn.ReLU(),
        )
        self.normalize = bool(normalize)
        if self.normalize:
            for key in self.keys:
                shape = _shape(observation_space.spaces[key])
                self.register_buffer(f"obs_mean_{key}", th.zeros(shape))
                self.register_buffer(f"obs_scale_{key}", th.ones(shape))

    def set_normalisation(self, stats: dict[str, tuple[np.ndarray, np.ndarray]]) -> None:
        """Store per-entry ``(mean, scale)`` arrays (each of the key's shape, scale > 0)."""
        if not self.normalize:
            raise ValueError("this extractor was built with normalize=False")
        for key in self.keys:
            mean, scale = stats[key]
            if not (np.all(np.isfinite(mean)) and np.all(np.asarray(scale) > 0)):
                raise ValueError(f"normalisation of {key!r} needs finite means and scales > 0")
            getattr(self, f"obs_mean_{key}").copy_(th.as_tensor(mean, dtype=th.float32))
            getattr(self, f"obs_scale_{key}").copy_(th.as_tensor(scale, dtype=th.float32))

    def forward(self, observations: dict[str, th.Tensor]) -> th.Tensor:
        """Map a batch of observations to features.

        Args:
            observations: ``{key: (B, *shape)}`` float tensors (the keys of the space).

        Returns:
            ``(B, features_dim)`` features.
        """
        branch_out = []
        for key in self.keys:
            x = observations[key]
            if self.normalize:
                x = (x - getattr(self, f"obs_mean_{key}")) / getattr(self, f"obs_scale_{key}")
            branch_out.append(self.branches[key](x))
        return self.merge(th.cat(branch_out, dim=1))


def _shape(space: gym.Space) -> tuple[int, ...]:
    """The shape of a Box observation space (checked to be set)."""
    if space.shape is None:
        raise ValueError(f"observation space {space!r} has no shape")
    return tuple(space.shape)
