"""What a holding policy sees and what its action does, for the env and for ``wam.deploy``.

A policy is trained in ``HoldingEnv`` and run on a robot by ``wam.deploy.HoldingController``;
both must turn the measured curves into exactly the same observation and the policy's action
into exactly the same joint targets, or the deployed policy is not the trained one. This module
is that boundary, used by both:

- ``check_policy_settings``: the settings a policy is trained with and deployed with
  (scenario, observation mode, action scale, Laplacian graph, action parameterisation),
  checked alike;
- ``observation_shapes``: the observation's keys and array shapes (``SHAPES`` per scenario);
- ``PolicyIO.observe``: representation → observation, remembering the episode's Laplacian
  graph when ``laplacian_graph="episode"`` (``reset`` forgets it);
- ``PolicyIO.targets``: action → joint targets by the parameterisation ``action`` (``ACTIONS``):
  ``delta`` (the paper's) ``clip(q + scale·clip(a, -1, 1), lower, upper)`` relative to the
  measured joint angles ``q``; ``absolute`` ``clip(q0 + clip(a, -1, 1)·(upper − lower)/2,
  lower, upper)`` relative to the episode's first measured joint angles ``q0``, remembered at
  the episode's first ``targets`` call (``reset`` forgets it, as it forgets the graph).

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

ACTIONS = ("delta", "absolute")
"""How an action ``a`` (clipped to ``[-1, 1]^14``) becomes the 14 joint targets.

``delta`` (the paper's): ``clip(q + action_scale·a, lower, upper)``, a change of the measured
joint angles ``q``. ``absolute``: ``clip(q0 + a·(upper − lower)/2, lower, upper)``, a posture:
``q0`` is the episode's first measured joint angles, so a zero action holds the start posture
and ±1 spans each joint's whole range (``action_scale`` is not used).

Why both: with delta targets the same action sequence gives the same motion whatever is seen;
absolute targets make each action a posture. The diagnosis (``docs/diagnosis.md``) asks
whether that changes the policy's use of perception.
"""


def check_policy_settings(scenario: str, obs: str, action_scale: float,
                          laplacian_graph: str, action: str = "delta") -> None:
    """Check the settings a policy is trained with and must be deployed with.

    Args:
        scenario: a key of ``SHAPES``.
        obs: an observation mode of ``representation.OBS_MODES``.
        action_scale: radians of target change per unit action, in (0, 1].
        laplacian_graph: one of ``representation.GRAPHS``.
        action: the action parameterisation, one of ``ACTIONS``.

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
    if action not in ACTIONS:
        raise ValueError(f"action={action!r} is not known; allowed: {', '.join(ACTIONS)}")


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
        action_scale: radians of target change per unit action (``delta`` actions).
        laplacian_graph: ``kernel`` (every pair, Gaussian weights: smooth in the scene),
            ``step`` (the Delaunay graph of the current points at every step) or ``episode``
            (the graph of the episode's first observation, kept until ``reset``).
        action: ``delta`` (targets relative to the measured joint angles) or ``absolute``
            (targets relative to the episode's first measured joint angles, kept until
            ``reset``); see ``ACTIONS``.

    Raises:
        ValueError: a bad setting (``check_policy_settings``).
    """

    def __init__(self, scenario: str, obs: str, action_scale: float,
                 laplacian_graph: str = "step", action: str = "delta") -> None:
        check_policy_settings(scenario, obs, action_scale, laplacian_graph, action)
        self.scenario, self.obs = scenario, obs
        self.action_scale = float(action_scale)
        self.laplacian_graph = laplacian_graph
        self.action = action
        self.build = representation.BUILDERS[scenario]
        self.shapes = observation_shapes(scenario, obs)
        self.graph: np.ndarray | None = None
        """The episode's Laplacian graph (``episode`` mode, after the first observation)."""
        self.q0: np.ndarray | None = None
        """The episode's first measured joint angles (``absolute`` actions, after the first
        ``targets`` call)."""

    def reset(self) -> None:
        """Start a new episode: the next observation fixes a new graph (``episode`` mode) and
        the next ``targets`` call a new reference posture (``absolute`` actions)."""
        self.graph = None
        self.q0 = None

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
        return representation.observation(rep, self.obs, graph,
                                          self.laplacian_graph), graph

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
        """The joint targets of an action (``ACTIONS``).

        ``delta``: ``clip(q + scale·clip(a, -1, 1), lower, upper)``. ``absolute``:
        ``clip(q0 + clip(a, -1, 1)·(upper − lower)/2, lower, upper)``, where ``q0`` is the
        ``q`` of the episode's first call (kept in ``self.q0`` until ``reset``).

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
        if self.action == "delta":
            return np.clip(q + self.action_scale * a, lower, upper)
        if self.q0 is None:
            self.q0 = np.array(q, dtype=float)
        return np.clip(self.q0 + a * (upper - lower) / 2, lower, upper)
