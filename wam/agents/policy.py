"""The paper's recurrent actor-critic network as an sb3-contrib ``RecurrentPPO`` policy.

Yuan et al. (ICRA 2019) feed the Writhe matrix and the Laplacian coordinates into separate first
layers, merge them in a second fully-connected layer, run an LSTM on the result and map the LSTM
state with three independent linear layers to the value, the action mean (Tanh) and the action
standard deviation (Softplus). The base layers use ReLU.

Two classes implement this on top of sb3-contrib without forking it:

* ``TopologyExtractor`` -- the two-layer base (one first layer per observation key;
  ``wam.agents.extractor``, imported here).
* ``TopologyLstmPolicy`` -- a ``RecurrentActorCriticPolicy`` with a single LSTM shared by
  actor and critic, no MLP between LSTM and heads, and a *state-dependent* standard deviation
  (sb3-contrib only offers a state-independent ``log_std`` parameter). It also replaces the LSTM
  unrolling with a single ``nn.LSTM`` call whenever episode starts only occur at the first step of
  each sequence, which is always the case for the batches built by ``RecurrentPPO``.

Nothing here knows about the simulator or the environment.
"""

from __future__ import annotations

import math
from functools import partial
from typing import Any

import numpy as np
import torch as th
from gymnasium import spaces
from sb3_contrib.common.recurrent.policies import RecurrentActorCriticPolicy
from stable_baselines3.common.distributions import DiagGaussianDistribution, Distribution
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor, MlpExtractor
from stable_baselines3.common.type_aliases import Schedule
from torch import nn
from torch.distributions import Normal

from wam.agents.extractor import TopologyExtractor

__all__ = ["TopologyExtractor", "TopologyLstmPolicy"]


def _inverse_softplus(y: float) -> float:
    """Return ``x`` with ``softplus(x) == y`` (``y > 0``), computed stably as ``log(expm1(y))``."""
    return y + math.log(-math.expm1(-y))


class TopologyLstmPolicy(RecurrentActorCriticPolicy):
    """Recurrent actor-critic of Yuan et al. (2019) for ``RecurrentPPO``.

    Architecture (``B`` = batch, ``h`` = ``lstm_hidden_size``, ``A`` = 14 action dims)::

        obs dict --TopologyExtractor--> (B, features_dim) --LSTM--> latent (B, h)
        latent --Linear(h, 1)----------------------> value            (B, 1)
        latent --Linear(h, A)--Tanh----------------> action mean      (B, A) in [-1, 1]
        latent --Linear(h, A)--Softplus-- + floor -> action std       (B, A) > std_floor

    Actions are sampled from ``Normal(mean, std)`` *without* squashing; the log-probability is
    that of the unsquashed Gaussian sample and SB3 clips the action to the ``Box`` outside the
    policy, as for its standard Gaussian policies.

    The LSTM is shared by actor and critic (``shared_lstm=True, enable_critic_lstm=False``). Note
    that in that configuration sb3-contrib *detaches* the LSTM output before the value head: the
    value loss only trains ``value_net``; the LSTM and the base layers are trained by the policy
    (and entropy) loss alone.

    sb3-contrib's policy has a state-independent ``log_std`` parameter. This class overrides:

    * ``_build`` -- builds the Tanh mean head, the Softplus std head and the value head (no
      ``log_std`` parameter is created), applies the usual orthogonal initialisation to the other
      layers, and initialises the std head so that the initial std equals ``initial_std`` for every
      input (zero weights, bias ``softplus^-1(initial_std - std_floor)``).
    * ``_get_action_dist_from_latent`` -- returns the ``DiagGaussianDistribution`` with the
      per-sample mean and std. ``forward``, ``get_distribution`` (hence ``predict``) and
      ``evaluate_actions`` all build their distribution through it.
    * ``_process_sequence`` -- same result as sb3-contrib's, but one ``nn.LSTM`` call over the
      whole padded batch when episode starts occur only at the first step of each sequence.
    * ``_get_constructor_parameters`` -- so that ``policy.save``/``load`` rebuild the same network.

    Args:
        initial_std: std of the action distribution at initialisation, for any input. An
            initial std near ``e^-1`` worked well with actions clipped to ``[-1, 1]``.
        std_floor: constant added to the Softplus output so that the std never collapses to 0.
        net_arch: hidden layers between the LSTM and the heads; empty (the paper's network) by
            default.
        lstm_hidden_size: LSTM width ``h``.
        memory: ``False`` runs the LSTM cell from a zero state at every step: the
            feed-forward baseline on the current observation (``algo.memory=none``).

    All other parameters are those of ``RecurrentActorCriticPolicy``; ``use_sde`` must be
    False and ``log_std_init`` is ignored (kept for SB3's save/load plumbing).
    """

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Space,
        lr_schedule: Schedule,
        net_arch: list[int] | dict[str, list[int]] | None = None,
        activation_fn: type[nn.Module] = nn.ReLU,
        ortho_init: bool = True,
        use_sde: bool = False,
        log_std_init: float = 0.0,
        full_std: bool = True,
        use_expln: bool = False,
        squash_output: bool = False,
        features_extractor_class: type[BaseFeaturesExtractor] = TopologyExtractor,
        features_extractor_kwargs: dict[str, Any] | None = None,
        share_features_extractor: bool = True,
        normalize_images: bool = True,
        optimizer_class: type[th.optim.Optimizer] = th.optim.Adam,
        optimizer_kwargs: dict[str, Any] | None = None,
        lstm_hidden_size: int = 128,
        n_lstm_layers: int = 1,
        shared_lstm: bool = True,
        enable_critic_lstm: bool = False,
        lstm_kwargs: dict[str, Any] | None = None,
        initial_std: float = math.exp(-1),
        std_floor: float = 1e-3,
        memory: bool = True,
    ) -> None:
        if use_sde:
            raise ValueError("TopologyLstmPolicy has its own state-dependent std; use_sde=False")
        if not isinstance(action_space, spaces.Box):
            raise ValueError(f"TopologyLstmPolicy needs a Box action space, got {action_space!r}")
        if not initial_std > std_floor >= 0.0:
            raise ValueError(f"need initial_std > std_floor >= 0, got {initial_std}, {std_floor}")
        # Read by _build(), which the parent constructor calls.
        self.initial_std = float(initial_std)
        self.std_floor = float(std_floor)
        self.memory = bool(memory)
        super().__init__(
            observation_space,
            action_space,
            lr_schedule,
            [] if net_arch is None else net_arch,
            activation_fn,
            ortho_init,
            use_sde,
            log_std_init,
            full_std,
            use_expln,
            squash_output,
            features_extractor_class,
            features_extractor_kwargs,
            share_features_extractor,
            normalize_images,
            optimizer_class,
            optimizer_kwargs,
            lstm_hidden_size,
            n_lstm_layers,
            shared_lstm,
            enable_critic_lstm,
            lstm_kwargs,
        )
        if not self.memory:
            self._build_lstm_free()

    def _build(self, lr_schedule: Schedule) -> None:
        """Create the heads (value, Tanh mean, Softplus std) and the optimizer.

        Replaces ``ActorCriticPolicy._build`` so that no ``log_std`` parameter exists. The
        ``mlp_extractor`` maps the LSTM output (``lstm_output_dim``) to the heads' input; with the
        default empty ``net_arch`` it is the identity. The LSTM itself is created afterwards by
        ``RecurrentActorCriticPolicy.__init__``, which also rebuilds the optimizer over all
        parameters.
        """
        if not isinstance(self.action_dist, DiagGaussianDistribution):
            raise ValueError("TopologyLstmPolicy only supports a diagonal Gaussian action dist")
        self._build_mlp_extractor()
        assert isinstance(self.mlp_extractor, MlpExtractor)
        latent_dim_pi = self.mlp_extractor.latent_dim_pi
        action_dim = self.action_dist.action_dim

        self.action_net = nn.Sequential(nn.Linear(latent_dim_pi, action_dim), nn.Tanh())
        self.std_net = nn.Sequential(nn.Linear(latent_dim_pi, action_dim), nn.Softplus())
        self.value_net = nn.Linear(self.mlp_extractor.latent_dim_vf, 1)

        if self.ortho_init:
            # Same gains as SB3's ActorCriticPolicy (sqrt(2) suits the ReLU base layers).
            module_gains: dict[nn.Module, float] = {
                self.mlp_extractor: np.sqrt(2),
                self.action_net: 0.01,
                self.value_net: 1.0,
            }
            if self.share_features_extractor:
                module_gains[self.features_extractor] = np.sqrt(2)
            else:
                module_gains[self.pi_features_extractor] = np.sqrt(2)
                module_gains[self.vf_features_extractor] = np.sqrt(2)
            for module, gain in module_gains.items():
                module.apply(partial(self.init_weights, gain=gain))

        # The std head starts input-independent: std == initial_std exactly for any latent.
        std_linear = self.std_net[0]
        assert isinstance(std_linear, nn.Linear)
        nn.init.zeros_(std_linear.weight)
        nn.init.constant_(std_linear.bias, _inverse_softplus(self.initial_std - self.std_floor))

        self.optimizer = self.optimizer_class(  # type: ignore[call-arg]
            self.parameters(), lr=lr_schedule(1), **self.optimizer_kwargs
        )

    def action_mean_std(self, latent_pi: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
        """Action mean and std from the actor latent.

        Args:
            latent_pi: ``(B, latent_dim_pi)`` output of ``mlp_extractor.forward_actor``.

        Returns:
            Mean ``(B, A)`` in ``[-1, 1]`` and std ``(B, A)`` ``> std_floor``.
        """
        return self.action_net(latent_pi), self.std_net(latent_pi) + self.std_floor

    def _get_action_dist_from_latent(self, latent_pi: th.Tensor) -> Distribution:
        """Diagonal Gaussian with per-sample mean and std (replaces the ``log_std`` parameter).

        Args:
            latent_pi: ``(B, latent_dim_pi)`` actor latent.

        Returns:
            ``self.action_dist`` holding ``Normal(mean, std)`` with ``(B, A)`` parameters;
            its ``log_prob`` sums over the action dims and gives ``(B,)``.
        """
        mean, std = self.action_mean_std(latent_pi)
        # Set the Normal directly: DiagGaussianDistribution.proba_distribution takes a log std and
        # would exponentiate it, a needless log/exp round trip for a per-sample std.
        self.action_dist.distribution = Normal(mean, std)
        return self.action_dist

    @staticmethod
    def _process_sequence(  # type: ignore[override]
        features: th.Tensor,
        lstm_states: tuple[th.Tensor, th.Tensor],
        episode_starts: th.Tensor,
        lstm: nn.LSTM,
    ) -> tuple[th.Tensor, tuple[th.Tensor, th.Tensor]]:
        """Run the LSTM over padded sequences, resetting the state at episode starts.

        Equal to ``RecurrentActorCriticPolicy._process_sequence``, which unrolls the LSTM step by
        step in Python as soon as any episode start is present. ``RecurrentPPO``'s buffer cuts
        sequences at every episode start, and during collection/prediction sequences have length
        1, so episode starts only ever occur at the first step of a sequence. Then resetting the
        initial state of those sequences and running one ``nn.LSTM`` call over the whole batch is
        exactly the same computation; other patterns fall back to the stock loop.

        Args:
            features: ``(n_seq * max_len, features_dim)``, sequence-major (as in sb3-contrib).
            lstm_states: hidden and cell states, each ``(n_layers, n_seq, h)``.
            episode_starts: ``(n_seq * max_len,)``, 1.0 where a new episode starts.
            lstm: the ``nn.LSTM`` to run.

        Returns:
            Output ``(n_seq * max_len, h)`` and final states, each ``(n_layers, n_seq, h)``.
        """
        n_seq = lstm_states[0].shape[1]
        starts = episode_starts.reshape((n_seq, -1))
        if starts.shape[1] > 1 and th.any(starts[:, 1:] != 0.0):
            return RecurrentActorCriticPolicy._process_sequence(  # type: ignore[return-value]
                features, lstm_states, episode_starts, lstm
            )
        # (n_seq * max_len, f) -> (max_len, n_seq, f)
        features_sequence = features.reshape((n_seq, -1, lstm.input_size)).swapaxes(0, 1)
        keep = (1.0 - starts[:, 0]).view(1, n_seq, 1)
        lstm_output, new_states = lstm(
            features_sequence, (keep * lstm_states[0], keep * lstm_states[1])
        )
        # (max_len, n_seq, h) -> (n_seq * max_len, h)
        lstm_output = th.flatten(lstm_output.transpose(0, 1), start_dim=0, end_dim=1)
        return lstm_output, new_states

    def _build_lstm_free(self) -> None:
        """``memory=False``: every step runs the LSTM cell from a zero state (the feed-forward
        baseline: same layers and parameters, no recurrence)."""
        self._process_sequence = self._feed_forward  # type: ignore[method-assign]

    @staticmethod
    def _feed_forward(
        features: th.Tensor,
        lstm_states: tuple[th.Tensor, th.Tensor],
        episode_starts: th.Tensor,
        lstm: nn.LSTM,
    ) -> tuple[th.Tensor, tuple[th.Tensor, th.Tensor]]:
        """Each of the ``N`` rows of ``features`` as its own length-1 sequence from a zero state;
        returns ``(N, h)`` and zero states of ``lstm_states``' shape (nothing is remembered)."""
        n = features.shape[0]
        zeros = th.zeros((lstm.num_layers, n, lstm.hidden_size), device=features.device)
        output, _ = lstm(features.unsqueeze(0), (zeros, zeros))
        return output.squeeze(0), (th.zeros_like(lstm_states[0]), th.zeros_like(lstm_states[1]))

    def _get_constructor_parameters(self) -> dict[str, Any]:
        """Constructor kwargs for ``policy.save``/``load`` (adds the LSTM and std-head ones)."""
        data = super()._get_constructor_parameters()
        data.update(
            dict(
                lstm_hidden_size=self.lstm_actor.hidden_size,
                n_lstm_layers=self.lstm_actor.num_layers,
                shared_lstm=self.shared_lstm,
                enable_critic_lstm=self.enable_critic_lstm,
                lstm_kwargs=self.lstm_kwargs,
                initial_std=self.initial_std,
                std_floor=self.std_floor,
                memory=self.memory,
                share_features_extractor=self.share_features_extractor,
            )
        )
        return data
