"""What a holding policy sees and what its action does, for the env and for ``wam.deploy``.

A policy is trained in ``HoldingEnv`` and run on a robot by ``wam.deploy.HoldingController``;
both must turn the measured curves into exactly the same observation and the policy's action
into exactly the same joint targets, or the deployed policy is not the trained one. This module
is that boundary, used by both:

- ``check_policy_settings``: the settings a policy is trained with and deployed with
  (scenario, observation mode, action scale, Laplacian graph), checked alike;
- ``observation_shapes``: the observation's keys and array shapes (``SHAPES`` per scenario);
- ``PolicyIO.observe``: representation → observation, remembering the episode's Laplacian
  graph when ``laplacian_graph="episode"`` (``reset`` forgets it);
- ``PolicyIO.targets``: action → joint targets, ``clip(q + scale·clip(a, -1, 1), lower,
  upper)``.

Where the curves come from (the simulated scene, or forward kinematics and a perceived
skeleton) and what is done with the targets (the simulated controller, or the robot) stay with
the caller.
"""

from __future__ import annotations

import numpy as np

from wam.envs import representation

SHAPES = {
    "upright": {"writhe": (20, 14), "points": (38, 3)},
    "horizontal": {"writhe": (15, 14), "points": (49, 3)},
}
"""Per scenario, the Writhe matrix's shape and that of the landmark points (Laplacian
coordinates and positions)."""


def check_policy_settings(scenario: str, obs: str, action_scale: float,
                          laplacian_graph: str) -> None:
    """Check the settings a policy is trained with and must be deployed with.

    Args:
        scenario: a key of ``SHAPES``.
        obs: an observation mode of ``representation.OBS_MODES``.
        action_scale: radians of target change per unit action, in (0, 1].
        laplacian_graph: one of ``representation.GRAPHS``.

    Raises:
        ValueError: one line naming the bad value and what is allowed.
    """
    if obs not in representation.OBS_MODES:
        raise ValueError(f"obs={obs!r} is not known; allowed: "
                         f"{', '.join(representation.OBS_MODES)}")
    if scenario not in SHAPES:
        raise ValueError(f"scenario={scenario!r} is not known; allowed: {', '.join(SHAPES)}")
    if not 0.0 < action_scale <= 1.0:
        raise ValueError(f"action_scale={action_scale!r} out of range; allowed (0, 1] rad")
    if laplacian_graph not in representation.GRAPHS:
        raise ValueError(f"laplacian_graph={laplacian_graph!r} is not known; allowed: "
                         f"{', '.join(representation.GRAPHS)}")


def observation_shapes(scenario: str, obs: str) -> dict[str, tuple[int, ...]]:
    """The observation's keys and array shapes.

    Args:
        scenario: a key of ``SHAPES``.
        obs: an observation mode of ``representation.OBS_MODES``.

    Returns:
        ``{key: shape}`` in the order of ``OBS_MODES[obs]``.
    """
    shapes = SHAPES[scenario]
    return {key: shapes["writhe" if key == "writhe" else "points"]
            for key in representation.OBS_MODES[obs]}


class PolicyIO:
    """The observation a policy sees and the joint targets its action gives, one episode at a
    time.

    Args:
        scenario: ``upright`` or ``horizontal`` (chooses the representation builder).
        obs: observation mode ``wl``, ``w`` or ``pos``.
        action_scale: radians of target change per unit action.
        laplacian_graph: ``step`` (the Delaunay graph of the current points at every step) or
            ``episode`` (the graph of the episode's first observation, kept until ``reset``).

    Raises:
        ValueError: a bad setting (``check_policy_settings``).
    """

    def __init__(self, scenario: str, obs: str, action_scale: float,
                 laplacian_graph: str = "step") -> None:
        check_policy_settings(scenario, obs, action_scale, laplacian_graph)
        self.scenario, self.obs_mode = scenario, obs
        self.action_scale = float(action_scale)
        self.laplacian_graph = laplacian_graph
        self.build = representation.BUILDERS[scenario]
        self.shapes = observation_shapes(scenario, obs)
        self.graph: np.ndarray | None = None
        """The episode's Laplacian graph (``episode`` mode, after the first observation)."""

    def reset(self) -> None:
        """Start a new episode: the next observation fixes a new graph (``episode`` mode)."""
        self.graph = None

    def observation(self, rep: representation.Representation, graph: np.ndarray | None
                    ) -> tuple[dict[str, np.ndarray], np.ndarray | None]:
        """The observation of ``rep`` on the episode graph ``graph``, without keeping it.

        Args:
            rep: the (possibly noisy) representation of this step's curves.
            graph: the episode's graph so far (``None``: none yet, or ``step`` mode).

        Returns:
            The observation (float32 arrays by key) and the graph the episode goes on with:
            in ``episode`` mode without a graph yet, that of ``rep``; otherwise ``graph``.
        """
        if self.laplacian_graph == "episode" and graph is None:
            graph = rep.graph()
        return representation.observation(rep, self.obs_mode, graph), graph

    def observe(self, rep: representation.Representation) -> dict[str, np.ndarray]:
        """The observation of ``rep`` at the current step; keeps the episode's graph.

        Args:
            rep: the (possibly noisy) representation of this step's curves.

        Returns:
            The observation, float32 arrays by key.
        """
        obs, self.graph = self.observation(rep, self.graph)
        return obs

    def targets(self, q: np.ndarray, action: np.ndarray, lower: np.ndarray,
                upper: np.ndarray) -> np.ndarray:
        """The joint targets of an action: ``clip(q + scale·clip(a, -1, 1), lower, upper)``.

        Args:
            q: the 14 measured joint angles (rad).
            action: the policy's action, 14 values (any shape with 14 elements).
            lower: the joints' lower limits (rad).
            upper: the joints' upper limits (rad).

        Returns:
            The 14 joint targets (rad), within the limits.

        Raises:
            ValueError: the action has a NaN (an infinite component is clipped like any
                other value beyond ±1).
        """
        a = np.clip(np.asarray(action, dtype=float).reshape(len(q)), -1.0, 1.0)
        if not np.isfinite(a).all():
            raise ValueError(f"action must be finite, got {a.tolist()}")
        return np.clip(q + self.action_scale * a, lower, upper)
