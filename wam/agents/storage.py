"""Load saved policies without executing anything from the file: weights only.

A saved model is SB3's zip (``model.save``): a ``data`` entry (JSON whose values are
cloudpickled objects: unpickling it runs whatever code the file's author chose),
``policy.pth`` and ``policy.optimizer.pth`` (``torch.save`` state dicts), and version files.
Nothing here reads ``data``: the model is rebuilt from the run's own ``config.yaml`` (plain
YAML, validated by the schema) with ``wam.agents.factory.build_model`` and the weights are read
from ``policy.pth`` with ``torch.load(weights_only=True)`` (tensors and plain containers only)
into it with ``load_state_dict(strict=True)``; a resume also restores the optimizer state that
way and takes its step count from the checkpoint's ``state.json``. A file that cannot be loaded
like this raises ``PolicyFileError`` (a ``ValueError``) with a one-line reason.

Before a run's final policy is loaded (``load_run_policy``, ``wam.deploy.HoldingController``)
its bytes are checked against a SHA-256 (``verify_policy``): the one the shipped-policy manifest
(``reports/policies.json``) pins when the run is listed there (by name or by folder), else the
one training recorded in the run's ``summary.json`` (``MODEL_SHA_KEY``, written beside the
model). A mismatch raises ``PolicyHashError`` naming the file, so a swapped or damaged policy
never drives the arms. A run trained before the hash was recorded, and not shipped, has no hash
to check: it loads as before, then one ``note:`` line on stderr says nothing was verified
(``UNVERIFIED``, ``load_verified``). Checkpoints (a resume) and ``.onnx`` exports are not checked.
"""

from __future__ import annotations

import io
import json
import sys
import warnings
import zipfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import gymnasium as gym
import torch
from omegaconf import DictConfig
from sb3_contrib import RecurrentPPO
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv

from wam.agents.manifest import MODEL_FILE, SHIPPED_MANIFEST, read_manifest, sha256_file

POLICY_MEMBER = "policy.pth"
OPTIMIZER_MEMBER = "policy.optimizer.pth"
MAX_MEMBER_BYTES = 64 * 2**20
"""Largest uncompressed ``.pth`` entry read (the paper's policy is ~1 MB, its Adam state ~2 MB);
a bigger entry is refused before it is decompressed (zip bombs)."""
MODEL_SHA_KEY = "model_sha256"
"""The ``summary.json`` key of the SHA-256 of ``final_model.zip``, recorded at training."""
MANIFEST, SUMMARY, UNVERIFIED = "manifest", "summary", "unverified"
"""What ``verify_policy`` checked a policy against."""


class PolicyFileError(ValueError):
    """A policy file that cannot be loaded weights-only (one-line reason)."""


class PolicyHashError(PolicyFileError):
    """A policy file whose SHA-256 is not the one pinned for it (one line naming the file)."""


def read_member(zip_path: str | Path, member: str) -> Any:
    """The object ``torch.save`` wrote to entry ``member`` of the zip, loaded weights-only.

    Args:
        zip_path: an SB3 model zip.
        member: the entry name, e.g. ``policy.pth``.

    Returns:
        The loaded object (a state dict: tensors in plain containers).

    Raises:
        PolicyFileError: not a zip, no such entry, too large, or not loadable weights-only.
    """
    try:
        with zipfile.ZipFile(zip_path) as archive:
            try:
                info = archive.getinfo(member)
            except KeyError:
                raise PolicyFileError(f"{zip_path}: no {member} entry; allowed: a model saved "
                                      f"by wam (SB3 zip with {POLICY_MEMBER})") from None
            if info.file_size > MAX_MEMBER_BYTES:
                raise PolicyFileError(f"{zip_path}: {member} is {info.file_size} bytes; "
                                      f"allowed: at most {MAX_MEMBER_BYTES}")
            raw = archive.read(info)
    except (zipfile.BadZipFile, OSError) as err:
        raise PolicyFileError(f"{zip_path}: not a readable zip ({err})") from None
    try:
        with warnings.catch_warnings():  # torch's pickle-protocol notes: the error says it all
            warnings.simplefilter("ignore")
            return torch.load(io.BytesIO(raw), map_location="cpu", weights_only=True)
    except Exception as err:  # UnpicklingError, RuntimeError, EOFError...: never trusted
        reason = " ".join(str(err).split())[:200]
        raise PolicyFileError(f"{zip_path}: {member} is not a weights-only torch file "
                              f"({type(err).__name__}: {reason})") from None


def _state_dict(obj: Any, zip_path: str | Path, member: str) -> dict[str, torch.Tensor]:
    """``obj`` checked to be a flat mapping of names to tensors."""
    if not isinstance(obj, Mapping) or not all(
            isinstance(k, str) and isinstance(v, torch.Tensor) for k, v in obj.items()):
        raise PolicyFileError(f"{zip_path}: {member} is not a state dict of tensors")
    return dict(obj)


class _SpacesEnv(gym.Env):
    """An env that only carries spaces: what ``build_model`` needs to size the network."""

    def __init__(self, observation_space: gym.Space, action_space: gym.Space) -> None:
        self.observation_space, self.action_space = observation_space, action_space

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> Any:
        raise RuntimeError("a loaded policy's placeholder env cannot be stepped")

    def step(self, action: Any) -> Any:
        raise RuntimeError("a loaded policy's placeholder env cannot be stepped")


def spaces_venv(cfg: DictConfig) -> VecEnv:
    """``cfg.algo.n_envs`` placeholder envs with the spaces of ``HoldingEnv`` for ``cfg``.

    Args:
        cfg: a validated run config.

    Returns:
        A ``DummyVecEnv`` that can size a model but not be stepped.
    """
    from wam.agents.factory import env_kwargs
    from wam.envs.holding import HoldingEnv

    env = HoldingEnv(**env_kwargs(cfg))
    obs_space, act_space = env.observation_space, env.action_space
    env.close()
    return DummyVecEnv([lambda: _SpacesEnv(obs_space, act_space)] * int(cfg.algo.n_envs))


def load_model(cfg: DictConfig, zip_path: str | Path, venv: VecEnv | None = None,
               tensorboard_log: str | None = None, *, optimizer: bool = False,
               num_timesteps: int = 0) -> RecurrentPPO:
    """The model of ``cfg`` with the weights of ``zip_path``, never unpickling its ``data``.

    Args:
        cfg: the run's validated config (the architecture comes from it, via ``build_model``).
        zip_path: an SB3 zip written by ``model.save``.
        venv: the env to train on (resume); ``None`` gives placeholder envs (predict only).
        tensorboard_log: as for ``build_model``.
        optimizer: also restore the optimizer state (``policy.optimizer.pth``), for a resume.
        num_timesteps: the step count the weights belong to (a resume continues from it, so the
            learning-rate schedule goes on where it was).

    Returns:
        The ``RecurrentPPO`` model.

    Raises:
        PolicyFileError: the file is not loadable weights-only or does not fit ``cfg``.
    """
    from wam.agents.factory import build_model

    params = _state_dict(read_member(zip_path, POLICY_MEMBER), zip_path, POLICY_MEMBER)
    opt_state = read_member(zip_path, OPTIMIZER_MEMBER) if optimizer else None
    model = build_model(cfg, venv if venv is not None else spaces_venv(cfg), tensorboard_log,
                        fit_normalisation=False)
    try:
        model.policy.load_state_dict(params, strict=True)
    except RuntimeError as err:
        reason = " ".join(str(err).split())[:300]
        raise PolicyFileError(f"{zip_path}: its weights do not fit the network of its "
                              f"config.yaml ({reason})") from None
    if opt_state is not None:
        try:
            model.policy.optimizer.load_state_dict(opt_state)
        except (ValueError, KeyError, TypeError, RuntimeError) as err:
            raise PolicyFileError(f"{zip_path}: {OPTIMIZER_MEMBER} does not fit the optimizer "
                                  f"({' '.join(str(err).split())[:200]})") from None
    model.num_timesteps = int(num_timesteps)
    return model


def checkpoint_timesteps(state: Mapping[str, Any]) -> int:
    """The step count a checkpoint's weights belong to, from its ``state.json`` content.

    Args:
        state: the parsed ``checkpoints/state.json`` (written by ``save_checkpoint``).

    Returns:
        ``state["timesteps"]``.

    Raises:
        PolicyFileError: missing or not a non-negative integer.
    """
    value = state.get("timesteps")
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise PolicyFileError(f"checkpoints/state.json: timesteps={value!r}; allowed: an "
                              f"integer >= 0")
    return value


def load_run_policy(run_dir: str | Path) -> tuple[DictConfig, RecurrentPPO]:
    """The validated config and the final policy of a complete run, weights-only.

    Args:
        run_dir: a run folder with ``config.yaml`` and ``final_model.zip``.

    Returns:
        ``(cfg, model)``.

    Raises:
        PolicyFileError: the policy cannot be loaded weights-only.
    """
    from wam.config import load_run_config

    run_dir = Path(run_dir)
    cfg = load_run_config(run_dir / "config.yaml")
    return cfg, load_verified(cfg, run_dir / MODEL_FILE)


def load_verified(cfg: DictConfig, zip_path: str | Path) -> RecurrentPPO:
    """A run's final policy: its SHA-256 checked (``verify_policy``), then loaded weights-only.

    A policy nothing pins (``UNVERIFIED``) is loaded and then one ``note:`` line on stderr says
    so; a policy that fails to load is only its error line.

    Args:
        cfg: the run's validated config.
        zip_path: its ``final_model.zip`` (or another zip, which nothing pins).

    Returns:
        The model (placeholder envs: predict only).

    Raises:
        PolicyHashError: the file is not the one pinned for it.
        PolicyFileError: the file cannot be loaded weights-only.
    """
    checked = verify_policy(zip_path)
    model = load_model(cfg, zip_path)
    if checked == UNVERIFIED:
        print(f"note: {zip_path}: no SHA-256 pins this policy (not shipped, and its run "
              f"predates {MODEL_SHA_KEY} in summary.json); loaded unverified", file=sys.stderr)
    return model


def pinned_sha256(zip_path: str | Path,
                  manifest: str | Path | None = None) -> tuple[str, str, str] | None:
    """The SHA-256 a policy file must have and where it is pinned, if anywhere.

    Args:
        zip_path: a policy zip; only a run's ``final_model.zip`` can be pinned.
        manifest: the shipped-policy manifest (default ``SHIPPED_MANIFEST``; its records'
            folders are relative to the folder above the manifest's, the repository).

    Returns:
        ``(hex digest, kind, where)``: ``MANIFEST`` and the manifest's record of the zip's run
        folder, else ``SUMMARY`` and the ``summary.json`` beside it, with the hash recorded at
        training (``MODEL_SHA_KEY``); ``None`` when neither pins it.

    Raises:
        PolicyFileError: ``summary.json`` or the manifest cannot be read.
    """
    zip_path = Path(zip_path)
    if zip_path.name != MODEL_FILE:
        return None
    run_dir = zip_path.resolve().parent
    manifest = Path(SHIPPED_MANIFEST if manifest is None else manifest)
    if manifest.is_file():
        try:
            records = read_manifest(manifest)
        except ValueError as err:
            raise PolicyFileError(str(err)) from None
        root = manifest.resolve().parent.parent
        for record in records:
            if (root / record["run_dir"]).resolve() == run_dir:
                return str(record["sha256"]), MANIFEST, f"{manifest} ({record['name']})"
    summary = zip_path.parent / "summary.json"
    if summary.is_file():
        try:
            recorded = json.loads(summary.read_text()).get(MODEL_SHA_KEY)
        except (OSError, json.JSONDecodeError, AttributeError) as err:
            raise PolicyFileError(f"{summary}: not readable ({err})") from None
        if recorded is not None:
            return str(recorded), SUMMARY, str(summary)
    return None


def verify_policy(zip_path: str | Path, manifest: str | Path | None = None) -> str:
    """Check a policy file's bytes against its pinned SHA-256 before it is loaded.

    Args:
        zip_path: the policy zip about to be loaded.
        manifest: the shipped-policy manifest (default ``SHIPPED_MANIFEST``; ``pinned_sha256``).

    Returns:
        What it was checked against: ``MANIFEST``, ``SUMMARY``, or ``UNVERIFIED`` (nothing
        pins it, e.g. a run trained before the hash was recorded: ``load_verified`` says so).

    Raises:
        PolicyHashError: the file's SHA-256 differs from the pinned one (one line, the file).
        PolicyFileError: the file or its pins cannot be read.
    """
    pin = pinned_sha256(zip_path, manifest)
    if pin is None:
        return UNVERIFIED
    expected, kind, where = pin
    try:
        digest = sha256_file(zip_path)
    except OSError as err:
        raise PolicyFileError(f"{zip_path}: not readable ({err})") from None
    if digest != expected:
        raise PolicyHashError(f"{zip_path}: sha256 {digest} differs from {expected} pinned by "
                              f"{where}; refusing to load it (allowed: the file as trained)")
    return kind
