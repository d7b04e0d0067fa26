"""Run a trained holding policy on a real (or replayed) Baxter: joint angles + skeleton in,
joint targets out.

Frames. The caller gives the humanoid keypoints in Baxter's *base* (torso) frame: x forward,
y to the robot's left, z up, origin at the torso origin. The policy was trained in the
simulator's world frame, whose origin is the floor under the robot: world = base + (0, 0,
``TORSO_HEIGHT``) with no rotation (the MJCF places the ``base`` body there). So the keypoints are
shifted up by ``TORSO_HEIGHT`` before the curves are built, and the robot curves come straight
out of forward kinematics of ``BAXTER_XML``, which already puts them in that world frame. The
returned joint targets are joint angles, which need no frame.

The observation and the joint targets are made by the piece ``HoldingEnv`` makes them with,
``wam.envs.policy_io.PolicyIO`` (same representation builder, same keys per observation mode,
float32, the same episode-graph memory and action → target rule, ``delta`` or ``absolute``);
perception noise of the training config is not added — a real sensor brings its own.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import mujoco
import numpy as np

from wam.agents.manifest import resolve_policy
from wam.config import load_run_config
from wam.deploy.plausibility import check_skeleton
from wam.envs.policy_io import PolicyIO
from wam.sim.baxter import (
    ARM_JOINTS,
    BAXTER_XML,
    CURVE_SITES,
    TORSO_BODY,
    TORSO_HEIGHT,
    joint_limits,
    qpos_indices,
)
from wam.sim.humanoid import ABOVE_SHOULDERS, KEYPOINTS, curves_from_keypoints

if TYPE_CHECKING:  # torch is imported only when a torch policy is loaded (not for .onnx)
    from sb3_contrib import RecurrentPPO

    from wam.deploy.onnx_policy import OnnxPolicy

JOINT_TOLERANCE = 0.05
"""Radians a measured joint angle may lie outside its joint range (encoder noise, soft limits)."""

BASE_OFFSET = np.array([0.0, 0.0, TORSO_HEIGHT])
"""Simulator world frame minus Baxter base frame (metres)."""
BASE_OFFSET.setflags(write=False)


class BaxterKinematics:
    """Forward kinematics of the stand-alone Baxter model: joint angles → robot curves.

    The model is compiled once; ``curves`` sets the arm joints' qpos, runs ``mj_kinematics`` and
    reads the curve sites: the points ``Scene.robot_curves`` gives (world frame) when the
    scene's kinematics are current.
    """

    def __init__(self) -> None:
        self.model = mujoco.MjModel.from_xml_path(str(BAXTER_XML))
        self.data = mujoco.MjData(self.model)
        self.qpos_idx = qpos_indices(self.model)
        self.lower, self.upper = joint_limits(self.model)
        self.site_ids = {side: np.array([self.model.site(s).id for s in names])
                         for side, names in CURVE_SITES.items()}
        mujoco.mj_kinematics(self.model, self.data)
        base = self.model.body(TORSO_BODY).id
        if not (np.allclose(self.data.xpos[base], BASE_OFFSET, atol=1e-12)
                and np.allclose(self.data.xmat[base], np.eye(3).ravel(), atol=1e-12)):
            raise RuntimeError(f"{BAXTER_XML} no longer places {TORSO_BODY!r} at "
                               f"(0, 0, {TORSO_HEIGHT}) unrotated; update wam.deploy's frames")

    def curves(self, q: np.ndarray) -> dict[str, np.ndarray]:
        """Robot curves ``r_r``, ``r_l`` ``(8, 3)`` in the simulator's world frame."""
        self.data.qpos[:] = self.model.qpos0
        self.data.qpos[self.qpos_idx] = q
        mujoco.mj_kinematics(self.model, self.data)
        return {"r_r": self.data.site_xpos[self.site_ids["right"]].copy(),
                "r_l": self.data.site_xpos[self.site_ids["left"]].copy()}


def _finite_float(value: Any, what: str) -> float:
    """``value`` as a finite float, or ``ValueError`` naming ``what``."""
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise ValueError(f"{what}={value!r} is not a number; allowed: a finite float")
    out = float(value)
    if not math.isfinite(out):
        raise ValueError(f"{what}={out!r} is not finite; allowed: a finite float")
    return out


def _shape(value: Any) -> tuple[int, ...] | None:
    """``np.shape`` of ``value``, ``None`` for ragged nestings."""
    try:
        return np.shape(value)
    except ValueError:
        return None


def check_names(given: Mapping[str, Any], allowed: Sequence[str], required: Sequence[str],
                prefix: str, kind: str) -> None:
    """One-line ``ValueError`` for the first name of ``given`` not in ``allowed`` or the first
    name of ``required`` missing from ``given`` (the one check of every named input)."""
    unknown = [k for k in given if k not in allowed]
    if unknown:
        raise ValueError(f"{prefix}unknown {kind} {unknown[0]!r}; allowed: {', '.join(allowed)}")
    missing = [k for k in required if k not in given]
    if missing:
        raise ValueError(f"{prefix}missing {kind} {missing[0]!r}; "
                         f"required: {', '.join(required)}")


def parse_joint_angles(joint_angles: Mapping[str, Any] | Sequence[float] | np.ndarray,
                       lower: np.ndarray, upper: np.ndarray,
                       tolerance: float = JOINT_TOLERANCE) -> np.ndarray:
    """The 14 joint angles in ``ARM_JOINTS`` order, checked: exactly the 14 joints, finite,
    within ``[lower - tolerance, upper + tolerance]``; ``ValueError`` otherwise."""
    names = ", ".join(ARM_JOINTS)
    if isinstance(joint_angles, Mapping):
        check_names(joint_angles, ARM_JOINTS, ARM_JOINTS, "joint_angles: ", "joint")
        q = np.array([_finite_float(joint_angles[k], f"joint_angles[{k!r}]") for k in ARM_JOINTS])
    elif isinstance(joint_angles, str | bytes) or not isinstance(joint_angles,
                                                                 Sequence | np.ndarray):
        raise ValueError(f"joint_angles must be a dict by joint name or a sequence of 14 floats "
                         f"({names}), got {type(joint_angles).__name__}")
    else:
        shape = np.shape(joint_angles) if isinstance(joint_angles, np.ndarray) \
            else (len(joint_angles),)
        if shape != (len(ARM_JOINTS),):
            raise ValueError(f"joint_angles has shape {shape}; allowed: ({len(ARM_JOINTS)},) "
                             f"in the order {names}")
        q = np.array([_finite_float(v, f"joint_angles[{i}] ({ARM_JOINTS[i]})")
                      for i, v in enumerate(joint_angles)])
    outside = np.flatnonzero((q < lower - tolerance) | (q > upper + tolerance))
    if outside.size:
        i = int(outside[0])
        raise ValueError(f"joint_angles[{ARM_JOINTS[i]!r}]={q[i]:.4f} rad is outside its range; "
                         f"allowed [{lower[i]:.4f}, {upper[i]:.4f}] ± {tolerance} rad")
    return q


def parse_skeleton(skeleton: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """The keypoints ``KEYPOINTS`` as ``(3,)`` float arrays (base frame), checked: exactly
    that set of names, each three finite numbers; ``ValueError`` otherwise."""
    names = ", ".join(KEYPOINTS)
    if not isinstance(skeleton, Mapping):
        raise ValueError(f"skeleton must be a dict of keypoints ({names}), "
                         f"got {type(skeleton).__name__}")
    check_names(skeleton, KEYPOINTS, KEYPOINTS, "skeleton: ", "keypoint")
    out = {}
    for name in KEYPOINTS:
        value = skeleton[name]
        if isinstance(value, str | bytes) or _shape(value) != (3,):
            raise ValueError(f"skeleton[{name!r}]={value!r} is not a 3-D point; "
                             f"allowed: [x, y, z] in metres")
        out[name] = np.array([_finite_float(v, f"skeleton[{name!r}][{i}]")
                              for i, v in enumerate(value)])
    return out


def estimate_neck(left_shoulder: np.ndarray, right_shoulder: np.ndarray,
                  left_hip: np.ndarray, right_hip: np.ndarray,
                  above_shoulders: float = ABOVE_SHOULDERS) -> np.ndarray:
    """A ``neck`` keypoint for trackers without one (MediaPipe Pose): the shoulders' midpoint
    moved ``above_shoulders`` metres along the spine, away from the hips' midpoint — where the
    simulated humanoid's neck keypoint sits."""
    mid_shoulder = (np.asarray(left_shoulder, float) + np.asarray(right_shoulder, float)) / 2
    spine = mid_shoulder - (np.asarray(left_hip, float) + np.asarray(right_hip, float)) / 2
    length = float(np.linalg.norm(spine))
    if not length > 1e-6:
        raise ValueError("cannot estimate the neck: the shoulders' and hips' midpoints coincide")
    return mid_shoulder + above_shoulders * spine / length


def _resolve_paths(policy_path: str | Path, config_path: str | Path | None) -> tuple[Path, Path]:
    """``(model zip, config.yaml)`` of a run directory or of a zip (+ config)."""
    policy_path = Path(policy_path)
    if policy_path.is_dir():
        zip_path = policy_path / "final_model.zip"
        if not zip_path.is_file():
            raise FileNotFoundError(f"{zip_path} not found; a run directory must hold "
                                    f"final_model.zip (is the run finished?)")
        default_config = policy_path / "config.yaml"
    elif policy_path.suffix == ".zip":
        if not policy_path.is_file():
            raise FileNotFoundError(f"policy {policy_path} not found")
        zip_path, default_config = policy_path, policy_path.parent / "config.yaml"
    else:
        raise ValueError(f"policy {policy_path} is neither a run directory nor an existing "
                         f".zip file")
    config = Path(config_path) if config_path is not None else default_config
    if not config.is_file():
        hint = "" if config_path is not None else "; pass config_path (--config) explicitly"
        raise FileNotFoundError(f"config {config} not found{hint}")
    return zip_path, config


class HoldingController:
    """A trained holding policy as a step-by-step controller for Baxter.

    Each ``step`` turns the measured joint angles and the person's skeleton (base frame) into
    the policy's observation, runs the LSTM policy deterministically (its state carries over
    between steps until ``reset``) and returns the next joint targets, clipped to the ranges.

    Args:
        model: the trained ``RecurrentPPO``, or an ``OnnxPolicy`` (its export, run with
            onnxruntime).
        scenario: ``upright`` or ``horizontal`` (chooses the representation).
        obs: ``wl``, ``w`` or ``pos``; must match the model's observation space.
        action_scale: radians of target change per unit action (the training env's).
        laplacian_graph: ``step`` or ``episode`` (the training env's; see ``HoldingEnv``): with
            ``episode`` the first step after ``reset`` fixes the Laplacian graph.
        action: ``delta`` or ``absolute`` (the training env's; see
            ``wam.envs.policy_io.ACTIONS``): with ``absolute`` the joint angles of the first
            step after ``reset`` are the posture the actions are relative to.
    """

    def __init__(self, model: RecurrentPPO | OnnxPolicy, scenario: str, obs: str,
                 action_scale: float, laplacian_graph: str = "step",
                 action: str = "delta") -> None:
        self.policy_io = PolicyIO(scenario, obs, action_scale, laplacian_graph, action)
        expected = self.policy_io.shapes
        space = getattr(model.observation_space, "spaces", {})
        actual = {k: tuple(s.shape) for k, s in space.items()}
        if actual != expected:
            raise ValueError(f"the policy observes {actual}, but scenario={scenario} "
                             f"obs={obs} gives {expected}; is the config the run's own?")
        self.model = model
        self.scenario, self.obs, self.action_scale = scenario, obs, float(action_scale)
        self.laplacian_graph = laplacian_graph
        self.action = action
        self.kinematics = BaxterKinematics()
        self.lower, self.upper = self.kinematics.lower, self.kinematics.upper
        self._state: Any = None
        self._episode_start = True

    @classmethod
    def load(cls, policy_path: str | Path,
             config_path: str | Path | None = None) -> HoldingController:
        """Load a run directory (``final_model.zip`` + ``config.yaml``) or a ``.zip`` whose
        config is ``config_path`` or the ``config.yaml`` beside it; or an ``.onnx`` export
        (``python -m wam.deploy export``), run with onnxruntime without importing torch, whose
        settings come from the file itself (``config_path`` must then be None). A shipped
        policy's name (``reports/policies.json``, e.g. ``upright-wide-wl``) stands for its run
        directory. A ``final_model.zip`` is checked against its SHA-256 before it is loaded
        (``wam.agents.storage.load_verified``: the manifest's for a shipped run, else the one
        its ``summary.json`` recorded at training)."""
        policy_path = resolve_policy(policy_path)
        if Path(policy_path).suffix == ".onnx":
            from wam.deploy.onnx_policy import OnnxPolicy

            if config_path is not None:
                raise ValueError("an .onnx policy carries its own settings; allowed: no config")
            onnx_policy = OnnxPolicy(policy_path)
            s = onnx_policy.settings
            return cls(onnx_policy, s["scenario"], s["obs"], s["action_scale"],
                       s["laplacian_graph"], s["action"])

        from wam.agents.storage import load_verified  # torch: not on the ONNX path

        zip_path, config = _resolve_paths(policy_path, config_path)
        cfg = load_run_config(config)
        model = load_verified(cfg, zip_path)  # its SHA-256 first (PolicyHashError)
        return cls(model, str(cfg.scenario.name), str(cfg.obs.name), float(cfg.env.action_scale),
                   str(cfg.env.laplacian_graph), str(cfg.env.action))

    def reset(self) -> None:
        """Start a new episode: the next step sees a cleared LSTM state and fixes the
        episode's Laplacian graph (``episode`` graph) and reference posture (``absolute``
        actions)."""
        self._state = None
        self._episode_start = True
        self.policy_io.reset()

    def robot_curves(self, joint_angles: Mapping[str, Any] | Sequence[float] | np.ndarray
                     ) -> dict[str, np.ndarray]:
        """Robot curves ``r_r``, ``r_l`` ``(8, 3)``, simulator world frame, from joint angles."""
        return self.kinematics.curves(parse_joint_angles(joint_angles, self.lower, self.upper))

    def observe(self, joint_angles: Mapping[str, Any] | Sequence[float] | np.ndarray,
                skeleton: Mapping[str, Any]) -> dict[str, np.ndarray]:
        """The policy's observation for these inputs (validated), as ``HoldingEnv`` makes it at
        the current step of the episode (the state is left untouched)."""
        return self._observe(parse_joint_angles(joint_angles, self.lower, self.upper),
                             parse_skeleton(skeleton), self.policy_io.graph)[0]

    def _observe(self, q: np.ndarray, keypoints: dict[str, np.ndarray],
                 graph: np.ndarray | None) -> tuple[dict[str, np.ndarray], np.ndarray | None]:
        """The observation and the Laplacian graph the episode goes on with (after the
        plausibility gate: ``ImplausibleSkeleton`` for a skeleton that cannot be a person)."""
        check_skeleton(keypoints, self.scenario)
        robot = self.kinematics.curves(q)
        human = curves_from_keypoints({k: v + BASE_OFFSET for k, v in keypoints.items()})
        obs, graph = self.policy_io.observation(self.policy_io.build(robot, human), graph)
        bad = [k for k, v in obs.items() if not np.isfinite(v).all()]
        if bad:
            raise ValueError(f"the observation ({bad[0]}) is not finite: the skeleton is "
                             f"degenerate (coincident keypoints?); allowed: a body-like skeleton")
        return obs, graph

    def step_array(self, joint_angles: Mapping[str, Any] | Sequence[float] | np.ndarray,
                   skeleton: Mapping[str, Any], *, reset: bool = False) -> np.ndarray:
        """Joint targets ``(14,)`` in ``ARM_JOINTS`` order; ``reset=True`` starts a new episode
        with this step. Invalid inputs raise ``ValueError`` and leave the state untouched."""
        q = parse_joint_angles(joint_angles, self.lower, self.upper)
        obs, graph = self._observe(q, parse_skeleton(skeleton),
                                   None if reset else self.policy_io.graph)
        if reset:
            self.reset()
        action, state = self.model.predict(
            obs, state=self._state, episode_start=np.array([self._episode_start]),
            deterministic=True)
        action = np.asarray(action, dtype=float).reshape(len(ARM_JOINTS))
        if not np.isfinite(action).all():
            raise RuntimeError(f"the policy returned a non-finite action {action.tolist()}")
        self._state, self._episode_start, self.policy_io.graph = state, False, graph
        return self.policy_io.targets(q, action, self.lower, self.upper)

    def step(self, joint_angles: Mapping[str, Any] | Sequence[float] | np.ndarray,
             skeleton: Mapping[str, Any], *, reset: bool = False) -> dict[str, float]:
        """Joint targets by joint name (see ``step_array``)."""
        targets = self.step_array(joint_angles, skeleton, reset=reset)
        return {name: float(v) for name, v in zip(ARM_JOINTS, targets, strict=True)}
