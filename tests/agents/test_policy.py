"""Tests of the paper's recurrent actor-critic (``wam.agents.policy``) on tiny dummy envs."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from gymnasium import spaces
from sb3_contrib import RecurrentPPO
from sb3_contrib.common.recurrent.policies import RecurrentActorCriticPolicy
from sb3_contrib.common.recurrent.type_aliases import RNNStates
from stable_baselines3.common.vec_env import DummyVecEnv
from torch.distributions import Normal

from wam.agents.policy import TopologyExtractor, TopologyLstmPolicy

th.set_num_threads(1)

N_ACT = 14
SHAPES = {
    "upright": {"writhe": (20, 14), "laplacian": (38, 3), "positions": (38, 3)},
    "horizontal": {"writhe": (15, 14), "laplacian": (49, 3), "positions": (49, 3)},
}
MODES = {"wl": ("writhe", "laplacian"), "w": ("writhe",), "pos": ("positions",)}


def obs_space(mode: str = "wl", posture: str = "upright") -> spaces.Dict:
    """The Dict observation space of an obs mode and a posture."""
    boxes = {}
    for key in MODES[mode]:
        shape = SHAPES[posture][key]
        if key == "writhe":
            boxes[key] = spaces.Box(-0.5, 0.5, shape, np.float32)
        else:
            boxes[key] = spaces.Box(-np.inf, np.inf, shape, np.float32)
    return spaces.Dict(boxes)


ACT_SPACE = spaces.Box(-1.0, 1.0, (N_ACT,), np.float32)


class DummyTopologyEnv(gym.Env):
    """10-step episodes of random observations; reward favours actions near 0.5."""

    metadata: dict[str, Any] = {"render_modes": []}

    def __init__(self, mode: str = "wl", posture: str = "upright", horizon: int = 10) -> None:
        self.observation_space = obs_space(mode, posture)
        self.action_space = ACT_SPACE
        self.horizon = horizon
        self._t = 0

    def _obs(self) -> dict[str, np.ndarray]:
        out = {}
        for key, box in self.observation_space.spaces.items():
            scale = 0.5 if key == "writhe" else 1.0
            out[key] = (scale * self.np_random.uniform(-1, 1, box.shape)).astype(np.float32)
        return out

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        super().reset(seed=seed)
        self._t = 0
        return self._obs(), {}

    def step(
        self, action: np.ndarray
    ) -> tuple[dict[str, np.ndarray], float, bool, bool, dict[str, Any]]:
        self._t += 1
        reward = -float(np.mean((np.asarray(action) - 0.5) ** 2))
        return self._obs(), reward, self._t >= self.horizon, False, {}


def make_policy(mode: str = "wl", posture: str = "upright", **kwargs: Any) -> TopologyLstmPolicy:
    th.manual_seed(0)
    return TopologyLstmPolicy(obs_space(mode, posture), ACT_SPACE, lambda _: 3e-4, **kwargs)


def random_obs(space: spaces.Dict, batch: int, seed: int = 0) -> dict[str, th.Tensor]:
    gen = th.Generator().manual_seed(seed)
    return {
        key: th.rand((batch, *box.shape), generator=gen) * 2.0 - 1.0
        for key, box in space.spaces.items()
    }


def zero_states(policy: TopologyLstmPolicy, batch: int) -> tuple[th.Tensor, th.Tensor]:
    shape = (policy.lstm_actor.num_layers, batch, policy.lstm_actor.hidden_size)
    return th.zeros(shape), th.zeros(shape)


def random_states(policy: TopologyLstmPolicy, batch: int) -> tuple[th.Tensor, th.Tensor]:
    shape = (policy.lstm_actor.num_layers, batch, policy.lstm_actor.hidden_size)
    return th.randn(shape), th.randn(shape)


def make_model(seed: int = 0, n_steps: int = 20, batch_size: int = 40) -> RecurrentPPO:
    env = DummyVecEnv([DummyTopologyEnv, DummyTopologyEnv])
    return RecurrentPPO(
        TopologyLstmPolicy,
        env,
        n_steps=n_steps,
        batch_size=batch_size,
        n_epochs=2,
        seed=seed,
        device="cpu",
    )


@pytest.mark.parametrize("posture", ["upright", "horizontal"])
@pytest.mark.parametrize("mode", ["wl", "w", "pos"])
def test_architecture(mode: str, posture: str) -> None:
    policy = make_policy(mode, posture)
    extractor = policy.features_extractor
    assert isinstance(extractor, TopologyExtractor)
    assert extractor.keys == sorted(MODES[mode])
    assert list(extractor.branches.keys()) == sorted(MODES[mode])
    for key in MODES[mode]:
        first = extractor.branches[key][1]
        assert isinstance(first, th.nn.Linear)
        assert first.in_features == math.prod(SHAPES[posture][key])
        assert first.out_features == 128
        assert isinstance(extractor.branches[key][2], th.nn.ReLU)
    assert extractor.merge[0].in_features == 128 * len(MODES[mode])
    assert extractor.merge[0].out_features == 128
    assert isinstance(extractor.merge[1], th.nn.ReLU)
    # One LSTM shared by actor and critic, heads directly on the LSTM output.
    assert policy.lstm_critic is None and policy.critic is None and policy.shared_lstm
    assert policy.lstm_actor.input_size == 128 and policy.lstm_actor.hidden_size == 128
    assert (policy.value_net.in_features, policy.value_net.out_features) == (128, 1)
    assert (policy.action_net[0].in_features, policy.action_net[0].out_features) == (128, N_ACT)
    assert (policy.std_net[0].in_features, policy.std_net[0].out_features) == (128, N_ACT)
    assert not hasattr(policy, "log_std")

    batch = 6
    obs = random_obs(policy.observation_space, batch)
    with th.no_grad():
        actions, values, log_prob, _ = policy(
            obs, RNNStates(zero_states(policy, batch), zero_states(policy, batch)), th.zeros(batch)
        )
    assert actions.shape == (batch, N_ACT)
    assert values.shape == (batch, 1)
    assert log_prob.shape == (batch,)

    # Blow up the mean head: without the Tanh the mean would leave [-1, 1].
    with th.no_grad():
        policy.action_net[0].weight.mul_(1e4)
        dist, _ = policy.get_distribution(obs, zero_states(policy, batch), th.zeros(batch))
    mean = dist.distribution.mean
    assert mean.shape == (batch, N_ACT)
    assert mean.abs().max() <= 1.0
    assert mean.abs().max() > 0.9


@pytest.mark.parametrize("initial_std", [math.exp(-1), 0.5])
def test_std_initial_and_state_dependent(initial_std: float) -> None:
    policy = make_policy(initial_std=initial_std)
    batch = 16
    obs = random_obs(policy.observation_space, batch, seed=1)
    with th.no_grad():
        dist, _ = policy.get_distribution(obs, random_states(policy, batch), th.zeros(batch))
    std = dist.distribution.stddev
    assert std.shape == (batch, N_ACT)
    np.testing.assert_allclose(std.numpy(), initial_std, rtol=1e-3)

    with th.no_grad():
        policy.std_net[0].weight.normal_(0.0, 0.5)
        dist, _ = policy.get_distribution(obs, zero_states(policy, batch), th.zeros(batch))
    std = dist.distribution.stddev
    # Different observations now give different std, all above the floor.
    assert std.std(dim=0).min() > 1e-3
    assert std.min() >= policy.std_floor


def test_log_prob_consistency() -> None:
    policy = make_policy()
    with th.no_grad():
        policy.std_net[0].weight.normal_(0.0, 0.3)
        policy.action_net[0].weight.normal_(0.0, 0.3)
    batch = 8
    obs = random_obs(policy.observation_space, batch, seed=2)
    th.manual_seed(3)
    pi_states = random_states(policy, batch)
    states = RNNStates(pi_states, pi_states)
    episode_starts = th.tensor([1, 0, 0, 1, 0, 1, 1, 0], dtype=th.float32)

    with th.no_grad():
        actions, values, log_prob, _ = policy(obs, states, episode_starts)
        values_eval, log_prob_eval, entropy = policy.evaluate_actions(
            obs, actions, states, episode_starts
        )
    np.testing.assert_allclose(log_prob_eval.numpy(), log_prob.numpy(), atol=1e-5)
    np.testing.assert_allclose(values_eval.numpy(), values.numpy(), atol=1e-6)

    # By hand: base layers, LSTM step with reset states, heads, Normal of the unsquashed sample.
    with th.no_grad():
        feats = policy.features_extractor({k: v.float() for k, v in obs.items()})
        keep = (1.0 - episode_starts).view(1, batch, 1)
        out, _ = policy.lstm_actor(feats.unsqueeze(0), (keep * pi_states[0], keep * pi_states[1]))
        latent = out[0]
        mean = th.tanh(policy.action_net[0](latent))
        std = th.nn.functional.softplus(policy.std_net[0](latent)) + policy.std_floor
        expected = Normal(mean, std).log_prob(actions).sum(dim=-1)
        expected_entropy = Normal(mean, std).entropy().sum(dim=-1)
    assert std.std(dim=0).min() > 1e-3
    np.testing.assert_allclose(log_prob.numpy(), expected.numpy(), atol=1e-5)
    np.testing.assert_allclose(entropy.numpy(), expected_entropy.numpy(), atol=1e-5)
    np.testing.assert_allclose(values.numpy(), policy.value_net(latent).detach().numpy(), atol=1e-6)
    with th.no_grad():
        values_pred = policy.predict_values(obs, pi_states, episode_starts)
    np.testing.assert_allclose(values_pred.numpy(), values.numpy(), atol=1e-6)


def _episode_actions(
    policy: TopologyLstmPolicy, env: DummyTopologyEnv, seed: int, carry: bool = True
) -> list[np.ndarray]:
    obs, _ = env.reset(seed=seed)
    state = None
    actions = []
    for t in range(env.horizon):
        action, new_state = policy.predict(
            obs, state=state, episode_start=np.array([t == 0]), deterministic=True
        )
        state = new_state if carry else None
        actions.append(action)
        obs, *_ = env.step(action)
    return actions


def test_predict_carries_lstm_state() -> None:
    policy = make_policy()
    with th.no_grad():
        policy.action_net[0].weight.normal_(0.0, 0.3)
    env = DummyTopologyEnv()

    first = _episode_actions(policy, env, seed=5)
    second = _episode_actions(policy, env, seed=5)
    assert first[0].shape == (N_ACT,)
    for a, b in zip(first, second, strict=True):
        np.testing.assert_array_equal(a, b)

    stateless = _episode_actions(policy, env, seed=5, carry=False)
    np.testing.assert_allclose(first[0], stateless[0], atol=1e-7)
    assert all(np.abs(a - b).max() > 1e-4 for a, b in zip(first[1:], stateless[1:], strict=True))

    # episode_start=True resets a non-zero state: same as starting from state=None.
    obs, _ = env.reset(seed=6)
    rng = np.random.default_rng(0)
    state = tuple(rng.normal(size=(1, 1, 128)).astype(np.float32) for _ in range(2))
    reset_action, reset_state = policy.predict(
        obs, state=state, episode_start=np.array([True]), deterministic=True
    )
    fresh_action, fresh_state = policy.predict(
        obs, state=None, episode_start=np.array([False]), deterministic=True
    )
    kept_action, _ = policy.predict(
        obs, state=state, episode_start=np.array([False]), deterministic=True
    )
    np.testing.assert_allclose(reset_action, fresh_action, atol=1e-7)
    np.testing.assert_allclose(reset_state[0], fresh_state[0], atol=1e-7)
    assert np.abs(kept_action - fresh_action).max() > 1e-4


def _sequence_predictions(model: RecurrentPPO, seed: int = 11) -> tuple[np.ndarray, np.ndarray]:
    env = DummyTopologyEnv()
    obs, _ = env.reset(seed=seed)
    state = None
    actions, stds = [], []
    for t in range(env.horizon):
        start = np.array([t == 0])
        obs_t, _ = model.policy.obs_to_tensor(obs)
        states_t = state if state is not None else (np.zeros((1, 1, 128)),) * 2
        with th.no_grad():
            dist, _ = model.policy.get_distribution(
                obs_t,
                tuple(th.as_tensor(s, dtype=th.float32) for s in states_t),
                th.as_tensor(start, dtype=th.float32),
            )
        stds.append(dist.distribution.stddev.numpy())
        action, state = model.predict(obs, state=state, episode_start=start, deterministic=True)
        actions.append(action)
        obs, *_ = env.step(action)
    return np.stack(actions), np.stack(stds)


def test_learn_save_load_round_trip(tmp_path: Path) -> None:
    model = make_model()
    init_std_weight = model.policy.std_net[0].weight.detach().clone()
    model.learn(total_timesteps=200)
    learned_std_weight = model.policy.std_net[0].weight.detach()
    assert not th.equal(init_std_weight, learned_std_weight)  # the std head is trained

    path = tmp_path / "model.zip"
    model.save(path)
    loaded = RecurrentPPO.load(path, device="cpu")
    assert isinstance(loaded.policy, TopologyLstmPolicy)
    assert loaded.policy.initial_std == model.policy.initial_std
    for key, value in model.policy.state_dict().items():
        assert th.equal(value, loaded.policy.state_dict()[key]), key

    actions, stds = _sequence_predictions(model)
    actions_loaded, stds_loaded = _sequence_predictions(loaded)
    np.testing.assert_array_equal(actions, actions_loaded)
    np.testing.assert_array_equal(stds, stds_loaded)
    assert np.ptp(stds, axis=0).max() > 0  # std varies along the sequence

    policy_path = tmp_path / "policy.pt"
    model.policy.save(policy_path)
    policy_loaded = TopologyLstmPolicy.load(policy_path, device="cpu")
    assert policy_loaded.lstm_actor.hidden_size == 128
    assert policy_loaded.std_floor == model.policy.std_floor


def test_same_seed_same_parameters(monkeypatch: pytest.MonkeyPatch) -> None:
    stock = RecurrentActorCriticPolicy._process_sequence
    fallback_calls = []

    def counting(*args: Any) -> Any:
        fallback_calls.append(1)
        return stock(*args)

    # Our fast path must cover every call RecurrentPPO makes (collection and training).
    monkeypatch.setattr(RecurrentActorCriticPolicy, "_process_sequence", staticmethod(counting))
    params = []
    for seed in (0, 0, 1):
        model = make_model(seed=seed)
        model.learn(total_timesteps=80)
        params.append(model.policy.state_dict())
    assert fallback_calls == []
    for key in params[0]:
        assert th.equal(params[0][key], params[1][key]), key
    assert any(not th.equal(params[0][k], params[2][k]) for k in params[0])


def _start_patterns(n_seq: int, length: int, gen: th.Generator) -> list[th.Tensor]:
    """Episode-start patterns: first step only (fast path), anywhere (fallback), none."""
    first_only = th.zeros(n_seq, length)
    first_only[:, 0] = (th.rand(n_seq, generator=gen) < 0.5).float()
    anywhere = (th.rand(n_seq, length, generator=gen) < 0.2).float()
    all_first = th.zeros(n_seq, length)
    all_first[:, 0] = 1.0
    return [first_only, anywhere, all_first, th.zeros(n_seq, length)]


@pytest.mark.parametrize("n_layers", [1, 2])
@pytest.mark.parametrize(("n_seq", "length"), [(5, 10), (8, 1), (3, 7)])
def test_process_sequence_matches_stock(n_layers: int, n_seq: int, length: int) -> None:
    th.manual_seed(n_layers * 100 + n_seq)
    lstm = th.nn.LSTM(12, 16, num_layers=n_layers)
    gen = th.Generator().manual_seed(length)
    for starts in _start_patterns(n_seq, length, gen):
        features = th.randn(n_seq * length, 12, requires_grad=True)
        h0 = th.randn(n_layers, n_seq, 16)
        c0 = th.randn(n_layers, n_seq, 16)
        outs, grads = [], []
        for fn in (
            RecurrentActorCriticPolicy._process_sequence,
            TopologyLstmPolicy._process_sequence,
        ):
            lstm.zero_grad()
            features.grad = None
            out, (h, c) = fn(features, (h0, c0), starts.flatten(), lstm)
            (out.square().sum() + h.sum() + c.sum()).backward()
            outs.append((out.detach(), h.detach(), c.detach()))
            grads.append([features.grad.clone()] + [p.grad.clone() for p in lstm.parameters()])
        assert outs[1][0].shape == (n_seq * length, 16)
        for a, b in zip(outs[0], outs[1], strict=True):
            np.testing.assert_allclose(a.numpy(), b.numpy(), atol=1e-6)
        for a, b in zip(grads[0], grads[1], strict=True):
            np.testing.assert_allclose(a.numpy(), b.numpy(), atol=1e-5)


def test_invalid_configurations() -> None:
    with pytest.raises(ValueError):
        TopologyExtractor(spaces.Dict({}))
    with pytest.raises(ValueError):
        make_policy(use_sde=True)
    with pytest.raises(ValueError):
        make_policy(initial_std=1e-4)


def test_normalising_extractor_standardises_and_round_trips(tmp_path: Path) -> None:
    """``normalize=True``: features of x under (mean, scale) equal those of (x - mean) / scale
    without normalisation; the buffers are saved and loaded with the policy."""
    space = obs_space("wl", "upright")
    plain = make_policy("wl")
    norm = make_policy("wl", features_extractor_kwargs={"normalize": True})
    norm.load_state_dict(plain.state_dict(), strict=False)
    rng = np.random.default_rng(0)
    stats = {k: (rng.normal(0, 0.01, b.shape), rng.uniform(0.001, 0.01, b.shape))
             for k, b in space.spaces.items()}
    norm.features_extractor.set_normalisation(stats)
    obs = random_obs(space, 3)
    shifted = {k: (v - th.as_tensor(stats[k][0], dtype=th.float32))
               / th.as_tensor(stats[k][1], dtype=th.float32) for k, v in obs.items()}
    with th.no_grad():
        th.testing.assert_close(norm.features_extractor(obs), plain.features_extractor(shifted))
    assert "features_extractor.obs_scale_writhe" in norm.state_dict()
    with pytest.raises(ValueError, match="normalize=False"):
        plain.features_extractor.set_normalisation(stats)
    bad = dict(stats, writhe=(stats["writhe"][0], np.zeros(space["writhe"].shape)))
    with pytest.raises(ValueError, match="scales > 0"):
        norm.features_extractor.set_normalisation(bad)


def test_separate_critic_trains_its_own_lstm() -> None:
    """``shared_lstm=False, enable_critic_lstm=True``: the critic has an LSTM, and a value-loss
    step changes it (the shared variant detaches the LSTM before the value head)."""
    env = DummyVecEnv([DummyTopologyEnv, DummyTopologyEnv])
    model = RecurrentPPO(TopologyLstmPolicy, env, n_steps=20, batch_size=40, n_epochs=2,
                         seed=0, device="cpu",
                         policy_kwargs={"shared_lstm": False, "enable_critic_lstm": True})
    assert model.policy.lstm_critic is not None
    before = {k: v.clone() for k, v in model.policy.lstm_critic.state_dict().items()}
    model.learn(total_timesteps=80)
    after = model.policy.lstm_critic.state_dict()
    assert any(not th.equal(before[k], after[k]) for k in before)


def test_memoryless_policy_ignores_the_past() -> None:
    """``memory=False``: the action at a step depends on that step's observation only; the
    same policy with memory gives another action when the past differs."""
    space = obs_space("wl", "upright")
    ff = make_policy("wl", memory=False)
    rnn = make_policy("wl")
    a, b = random_obs(space, 1, seed=1), random_obs(space, 1, seed=2)
    now = random_obs(space, 1, seed=3)
    np_obs = {k: v.numpy() for k, v in now.items()}
    for policy, same in ((ff, True), (rnn, False)):
        results = []
        for past in (a, b):
            _, state = policy.predict({k: v.numpy() for k, v in past.items()},
                                      episode_start=np.ones(1), deterministic=True)
            act, _ = policy.predict(np_obs, state=state, episode_start=np.zeros(1),
                                    deterministic=True)
            results.append(act)
        assert np.array_equal(results[0], results[1]) == same
