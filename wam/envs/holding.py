"""Gymnasium environment: Baxter learns to hold a humanoid with both arms (the paper's task).

Action: ``a ∈ [-1, 1]^14``, by ``action`` (``wam.envs.policy_io.ACTIONS``) either a change of
desired joint angles (``delta``, the paper's), scaled by ``action_scale`` (radians per unit
action), target ``J + scale·a``; or a posture (``absolute``), target ``J0 + a·(upper − lower)/2``
with ``J0`` the episode's start joint angles. The target is clipped to the joint ranges and
handed to the compliant joint controller for at most 2 s of simulated time.

Observation (a Dict, by ``obs`` mode): ``wl`` → writhe + laplacian, ``w`` → writhe,
``pos`` → positions (the same landmark points as the Laplacian graph, world frame, metres).
Perception noise ``noise_sigma`` (metres) perturbs every humanoid skeleton point before the
observation is computed; reward, success and ``info`` always use the true geometry.

Episodes last ``max_steps`` steps and then end with ``terminated=True``: the task is defined
as a fixed-horizon hold and the observation carries no clock, so bootstrapping a value beyond
the last step would credit the policy for steps that never happen. A simulation instability
also ends the episode (``terminated=True``, ``info["unstable"] = True``).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from wam.envs import representation
from wam.envs.domain import DIFFICULTY_KEY, Domain, from_dict
from wam.envs.domain import sample as domain_sample
from wam.envs.policy_io import PolicyIO
from wam.envs.reward import RewardParams, reward
from wam.sim.baxter import POSES
from wam.sim.controller import ControllerParams
from wam.sim.humanoid import HumanoidParams, make_params
from wam.sim.motion import Drift, MotionParams
from wam.sim.scene import DEFAULT_PLACEMENTS, Placement, Scene
from wam.sim.water import check_water


def _as_body(body: str | HumanoidParams | dict[str, Any]) -> HumanoidParams:
    if isinstance(body, HumanoidParams):
        body.validate()
        return body
    if isinstance(body, str):
        return make_params(body)
    overrides = dict(body)
    return make_params(overrides.pop("name", "standard"), **overrides)


def _as_motion(motion: str | MotionParams | dict[str, Any]) -> MotionParams:
    if isinstance(motion, MotionParams):
        return motion
    if isinstance(motion, str):
        return MotionParams(name=motion)
    return MotionParams(**motion)


class HoldingEnv(gym.Env):
    """Hold an upright or horizontal humanoid (see the module docstring for the spaces).

    Args:
        scenario: ``upright`` (shoulder drag) or ``horizontal`` (cradle lift).
        body: a preset name (``standard``, ``slim``, ``stout``), ``HumanoidParams``, or a dict
            ``{"name": preset, **overrides}``.
        motion: ``waves`` (default), ``still``, ``floating``, or ``MotionParams``/dict.
        obs: observation mode ``wl``, ``w`` or ``pos``.
        noise_sigma: perception noise on the humanoid skeleton points, metres (>= 0).
        max_steps: episode length T_max.
        action_scale: radians of target change per unit action (``delta`` actions).
        reward_params: the reward's β1, β2, Γ_ref.
        controller: low-level controller settings.
        placement: centre/size of the placement square (defaults per scenario).
        start_pose: name of the arms' start pose in ``wam.sim.baxter.POSES``.
        laplacian_graph: ``step`` (Delaunay graph of the current points every step) or
            ``episode`` (the graph of the episode's first observation, kept for the episode).
        action: ``delta`` (targets relative to the current joint angles) or ``absolute``
            (relative to the episode's start joint angles, ±1 spanning each joint's range);
            see ``wam.envs.policy_io.ACTIONS``.
        domain: what varies per episode (``wam.envs.domain.Domain`` or a mapping); default the
            paper's protocol (placement in the square and the wave phase only).
        water: how the water holds the person: ``anchor`` (soft weld to the wave) or
            ``buoyant`` (buoyancy, drag, weak tether; ``wam.sim.water``).
        render_mode: ``rgb_array`` or ``human``.
        render_size: ``(height, width)`` of ``rgb_array`` images.
        scene_factory: builds the scene from ``(body, scenario, motion, controller,
            placement, water=water)``, at construction and again whenever an episode draws
            another body; default ``Scene``. A transport hold passes
            ``wam.sim.transport_scene.TransportScene.factory(task, ...)``.
    """

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 2}

    def __init__(
        self,
        scenario: str = "upright",
        body: str | HumanoidParams | dict[str, Any] = "standard",
        motion: str | MotionParams | dict[str, Any] = "waves",
        obs: str = "wl",
        noise_sigma: float = 0.0,
        max_steps: int = 10,
        action_scale: float = 0.5,
        reward_params: RewardParams | None = None,
        controller: ControllerParams | dict[str, Any] | None = None,
        placement: Placement | dict[str, Any] | None = None,
        start_pose: str = "spawn",
        laplacian_graph: str = "step",
        action: str = "delta",
        domain: Domain | dict[str, Any] | None = None,
        water: str = "anchor",
        render_mode: str | None = None,
        render_size: tuple[int, int] = (480, 640),
        scene_factory: Callable[..., Scene] = Scene,
    ) -> None:
        self.policy_io = PolicyIO(scenario, obs, action_scale, laplacian_graph, action)
        if not (noise_sigma >= 0.0 and np.isfinite(noise_sigma)):
            raise ValueError(f"noise_sigma={noise_sigma!r} must be a finite number >= 0 (metres)")
        if max_steps < 1:
            raise ValueError(f"max_steps={max_steps!r} must be >= 1")
        if start_pose not in POSES:
            raise ValueError(f"start_pose={start_pose!r} is not known; allowed: {', '.join(POSES)}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode={render_mode!r}; allowed: rgb_array, human")
        if isinstance(controller, dict):
            controller = ControllerParams(**controller)
        if isinstance(placement, dict):
            placement = dataclasses.replace(DEFAULT_PLACEMENTS[scenario], **placement)
        self.scenario, self.obs = scenario, obs
        self.noise_sigma, self.max_steps = float(noise_sigma), int(max_steps)
        self.action_scale = float(action_scale)
        self.laplacian_graph = laplacian_graph
        self.action = action
        self.reward_params = reward_params or RewardParams()
        self.body = _as_body(body)
        self.domain = from_dict(domain) if isinstance(domain, dict) else (domain or Domain())
        self.domain.validate(self.max_steps)
        check_water(water)
        self.water = water
        self._scene_args = (scenario, _as_motion(motion), controller, placement)
        self._scene_factory = scene_factory
        self.scene = scene_factory(self.body, *self._scene_args, water=water)
        self._scene_body = self.body
        self._drift: Drift | None = None
        self.difficulty = 1.0
        self._episode_domain = self.domain
        self._record: dict[str, float] = {}
        self.start_qpos = POSES[start_pose].copy()
        self.build = self.policy_io.build
        self.observation_space = spaces.Dict({
            key: spaces.Box(-0.5, 0.5, shape, np.float32) if key == "writhe"
            else spaces.Box(-np.inf, np.inf, shape, np.float32)
            for key, shape in self.policy_io.shapes.items()})
        self.action_space = spaces.Box(-1.0, 1.0, (14,), np.float32)
        self.render_mode, self.render_size = render_mode, render_size
        self._renderer: Any = None
        self._viewer: Any = None
        self._t = 0
        self._linking = 0.0
        self._last_obs: dict[str, np.ndarray] | None = None
        self._episode_sigma = self.noise_sigma
        """The perception noise σ of the current episode (the domain's draw or ``noise_sigma``)."""

    # --- geometry --------------------------------------------------------------------------
    def _reference_height(self) -> float:
        """Height above which arm points are penalised: the shoulders (upright) or the body's
        centre line (horizontal)."""
        return float(self.scene.humanoid_pose()[0][2])

    def _measure(self) -> tuple[representation.Representation, dict[str, np.ndarray],
                                dict[str, np.ndarray]]:
        robot, human = self.scene.robot_curves(), self.scene.humanoid_curves()
        return self.build(robot, human), robot, human

    def _observe(self, true_rep: representation.Representation, robot: dict[str, np.ndarray],
                 human: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        rep = true_rep
        sigma = self._episode_sigma
        if sigma > 0.0:
            noisy = {k: v + self.np_random.normal(0.0, sigma, v.shape)
                     for k, v in human.items()}
            rep = self.build(robot, noisy)
        return self.policy_io.observe(rep)

    def _info(self, rep: representation.Representation,
              robot: dict[str, np.ndarray]) -> dict[str, Any]:
        z_r, z_l = representation.arm_heights(robot, self._reference_height())
        return {
            "linking": rep.linking,
            "terms": dict(rep.terms),
            "z_r": z_r,
            "z_l": z_l,
            "success": bool(rep.linking > self.reward_params.linking_ref),
            "step": self._t,
        }

    def set_difficulty(self, difficulty: float) -> None:
        """Set the curriculum difficulty of the next resets: 0 draws the paper's protocol, 1
        (the default) the full domain (``wam.envs.domain.Domain.at``).

        Args:
            difficulty: in [0, 1].

        Raises:
            ValueError: outside [0, 1].
        """
        self._episode_domain = self.domain.at(float(difficulty), self.body,
                                              self.scene.placement.square,
                                              self.scene.motion_params)
        self.difficulty = float(difficulty)

    # --- gymnasium API ---------------------------------------------------------------------
    def reset(self, *, seed: int | None = None,
              options: dict[str, Any] | None = None) -> tuple[dict[str, np.ndarray], dict]:
        """New episode: humanoid placed uniformly in the square, random wave phase, and
        whatever else the env's domain randomises at the current difficulty (``info["domain"]``
        has the drawn values, and ``difficulty`` when the domain has a curriculum).
        ``options={"offset": [x, y]}`` fixes the placement offset."""
        super().reset(seed=seed)
        draw = domain_sample(self._episode_domain, self.np_random, self.body,
                             self.scene.placement.square, self.scene.motion_params)
        offset = draw.offset
        if options and "offset" in options:
            offset = np.asarray(options["offset"], dtype=float)
        if draw.body != self._scene_body:
            self.close()
            self.scene = self._scene_factory(draw.body, *self._scene_args, water=self.water)
            self._scene_body = draw.body
        self.scene.reset(self.start_qpos, offset, draw.phase, draw.condition)
        self._drift = draw.drift
        self._episode_sigma = self.noise_sigma if draw.noise is None else draw.noise
        self._record = dict(draw.record, offset_x=float(offset[0]), offset_y=float(offset[1]))
        if self.domain.curriculum > 0.0:
            self._record[DIFFICULTY_KEY] = self.difficulty
        self._t = 0
        self.policy_io.reset()
        rep, robot, human = self._measure()
        self._linking = rep.linking
        obs = self._observe(rep, robot, human)
        self._last_obs = obs
        info = self._info(rep, robot)
        info["offset"] = offset.copy()
        info["domain"] = dict(self._record)
        return obs, info

    def step(self, action: np.ndarray) -> tuple[dict[str, np.ndarray], float, bool, bool, dict]:
        """Move the arms towards the action's joint targets (``J + scale·a`` for ``delta``,
        ``J0 + a·(upper − lower)/2`` for ``absolute``) and score the resulting hold."""
        if self._last_obs is None:
            raise RuntimeError("call reset() before step()")
        target = self.policy_io.targets(self.scene.arm_qpos(), action, self.scene.lower,
                                        self.scene.upper)
        report = self.scene.move_arms(target)
        if report.stable and self._drift is not None and self._t == self._drift.step:
            report = self.scene.drift(self._drift)
        self._t += 1
        info: dict[str, Any]
        if not (report.stable and self.scene.is_finite()):
            info = {"linking": self._linking, "terms": {}, "z_r": 0.0, "z_l": 0.0,
                    "success": False, "is_success": False, "unstable": True, "step": self._t,
                    "settle_time": report.time, "settled": False, "contacts": 0.0,
                    "contact_force": 0.0, "domain": dict(self._record)}
            return self._last_obs, 0.0, True, False, info
        rep, robot, human = self._measure()
        info = self._info(rep, robot)
        r = reward(self.reward_params, rep.linking, self._linking, info["z_r"], info["z_l"])
        self._linking = rep.linking
        obs = self._observe(rep, robot, human)
        self._last_obs = obs
        terminated = self._t >= self.max_steps
        info.update(self.scene.contact_summary())
        info.update(settle_time=report.time, settled=report.settled, unstable=False,
                    domain=dict(self._record))
        if terminated:
            info["is_success"] = info["success"]
        if self.render_mode == "human":
            self.render()
        return obs, float(r), terminated, False, info

    # --- rendering -------------------------------------------------------------------------
    def render(self) -> np.ndarray | None:
        """``rgb_array``: an offscreen image; ``human``: the MuJoCo viewer (needs a display)."""
        if self.render_mode == "rgb_array":
            from wam.sim.render import render_frame

            if self._renderer is None:
                import mujoco

                self._renderer = mujoco.Renderer(self.scene.model, *self.render_size)
            return render_frame(self._renderer, self.scene)
        if self.render_mode == "human":
            import mujoco.viewer

            if self._viewer is None:
                self._viewer = mujoco.viewer.launch_passive(self.scene.model, self.scene.data)
            self._viewer.sync()
        return None

    def close(self) -> None:
        """Release the renderer and the viewer."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None
