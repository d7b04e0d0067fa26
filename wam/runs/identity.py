"""A run's identity is its whole resolved configuration (issue #12 §2).

A run lives in ``<runs_root>/<experiment>/<prefix>-<hash>/seed=<n>/``: ``<prefix>`` is
``<scenario>-<body>-<obs>-sigma<σ>`` for people, ``<hash>`` the first ``HASH_CHARS`` hex digits
of the SHA-256 of the canonical config (``identity``), so a different config is a different
folder, the same config the same folder (skipped when complete, resumed when not), and a run
can never be resumed under a changed config. The seeds of one config are sibling ``seed=<n>``
folders under one config folder. The hash is computed by this module alone, the same way at
train time (``wam.run``), at migration time (``wam.runs.migrate``) and when the report groups
runs (``wam.report.collect``).

The canonical config: the saved or composed config with the keys added since older runs were
made filled in with the value those runs used (``wam.config.ADDED_KEYS``), merged onto the
schema (``wam.config.Config``, so every key is present with its type: ``2`` and ``2.0`` are the
same height), without the keys of ``EXCLUDED``, with the ``LAYOUT`` keys at their one value,
and without the ``ADDED_KEYS`` keys that hold their legacy value (adding a key with an
``ADDED_KEYS`` entry never renames earlier runs), serialised as sorted JSON.
"""

from __future__ import annotations

import copy
import hashlib
import json
import textwrap
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from wam.config import ADDED_KEYS, Config

EXCLUDED = {
    "seed": "the seeds of one config are sibling seed=<n> folders of one config folder",
    "experiment": "where the run is filed (the folder above the config folder), not what it is",
    "runs_root": "where the runs are (moved or copied runs keep their identity)",
    "train.progress": "the progress bar only; nothing of the run depends on it",
}
"""The keys the identity leaves out, each with the reason. Everything else is in it, also the
keys that only change how fast a run goes but may change float rounding
(``train.torch_threads``: the thread count of torch's reductions) and
``train.checkpoint_every`` (a resumed run restarts its environments at a checkpoint, so it
decides the result after an interruption)."""
LAYOUT = {"algo.vec_env": "subproc"}
"""Keys the identity holds at one value (the one every earlier run has, so no run is renamed):
they choose how the work is laid out and provably not the numbers. ``algo.vec_env``: the envs in
subprocesses or in the training process give the same episodes, rewards and policy
(``tests/test_run.py``), so a run trained either way is the same run (the chain trains
in-process when it runs two trainings at once, ``wam.reproduce``)."""
HASH_CHARS = 8
"""Hex digits of the SHA-256 in the folder name (32 bits: a collision needs ~65 000 configs in
one experiment, and is refused, never merged: see ``wam.run``)."""
CONFIG_FILE = "config.yaml"


def _plain(cfg: DictConfig | Mapping[str, Any]) -> dict[str, Any]:
    node = cfg if isinstance(cfg, DictConfig) else OmegaConf.create(dict(cfg))
    out = OmegaConf.to_container(node, resolve=True)
    assert isinstance(out, dict)
    return {str(k): v for k, v in out.items()}


def _drop(tree: dict[str, Any], dotted: str) -> None:
    *parents, leaf = dotted.split(".")
    node: Any = tree
    for part in parents:
        node = node.get(part) if isinstance(node, dict) else None
    if isinstance(node, dict):
        node.pop(leaf, None)


def _set(tree: dict[str, Any], dotted: str, value: Any) -> None:
    *parents, leaf = dotted.split(".")
    node: Any = tree
    for part in parents:
        node = node[part]
    node[leaf] = value


def lookup(tree: Mapping[str, Any], dotted: str) -> Any:
    """The value at ``a.b`` of a nested config mapping (a flat key ``"a.b"`` wins), ``None``
    when a level is missing.

    Args:
        tree: a config as nested mappings.
        dotted: the key, levels joined by dots.

    Returns:
        The value, or ``None``.
    """
    if dotted in tree:
        return tree[dotted]
    node: Any = tree
    for part in dotted.split("."):
        if not isinstance(node, Mapping) or part not in node:
            return None
        node = node[part]
    return node


class Normalised(dict[str, Any]):
    """A config tree ``normalised`` has filled in (passed on as is: no second merge)."""


def normalised(cfg: DictConfig | Mapping[str, Any]) -> dict[str, Any]:
    """The config with every schema key (legacy values for keys older runs lack), as plain data.

    Args:
        cfg: a composed config or a run's saved ``config.yaml`` (any age).

    Returns:
        The full tree, ``EXCLUDED`` keys included.

    Raises:
        omegaconf.errors.OmegaConfBaseException: a key outside the schema or a value of the
            wrong type.
    """
    if isinstance(cfg, Normalised):
        return cfg
    saved = OmegaConf.create(_plain(cfg))
    for key, value in ADDED_KEYS.items():
        if OmegaConf.select(saved, key) is None:
            OmegaConf.update(saved, key, value)
    saved.seed = 0 if OmegaConf.select(saved, "seed") is None else saved.seed
    merged = OmegaConf.merge(OmegaConf.structured(Config), saved)
    assert isinstance(merged, DictConfig)
    return Normalised(_plain(merged))


def identity(cfg: DictConfig | Mapping[str, Any]) -> dict[str, Any]:
    """The canonical config a run is identified by (see the module docstring)."""
    tree = copy.deepcopy(dict(normalised(cfg)))
    for key in EXCLUDED:
        _drop(tree, key)
    for key, value in LAYOUT.items():
        _set(tree, key, value)
    for key, legacy in ADDED_KEYS.items():
        if lookup(tree, key) == legacy:
            _drop(tree, key)
    return tree


def config_hash(cfg: DictConfig | Mapping[str, Any]) -> str:
    """The first ``HASH_CHARS`` hex digits of the SHA-256 of ``identity(cfg)`` as sorted JSON."""
    text = json.dumps(identity(cfg), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:HASH_CHARS]


def prefix(cfg: DictConfig | Mapping[str, Any]) -> str:
    """The readable part of the folder name: ``<scenario>-<body>-<obs>-sigma<σ>``."""
    tree = normalised(cfg)
    return (f"{tree['scenario']['name']}-{tree['body']['name']}-{tree['obs']['name']}"
            f"-sigma{float(tree['noise']['sigma'])}")


def run_name(cfg: DictConfig | Mapping[str, Any]) -> str:
    """The config folder's name ``<prefix>-<hash>``: ``upright-standard-wl-sigma0.0-1a2b3c4d``."""
    tree = normalised(cfg)
    return f"{prefix(tree)}-{config_hash(tree)}"


def group_name(cfg: DictConfig | Mapping[str, Any]) -> str:
    """The config of a run as the report names it: ``<experiment>/<run_name>``."""
    tree = normalised(cfg)
    return f"{tree.get('experiment', '')}/{run_name(tree)}"


def run_dir_of(cfg: DictConfig) -> Path:
    """The folder of a validated config: ``<runs_root>/<experiment>/<run_name>/seed=<n>``."""
    return Path(cfg.runs_root) / str(cfg.experiment) / run_name(cfg) / f"seed={int(cfg.seed)}"


def portable_command(command: str) -> str:
    """``command`` (a ``wam.run`` command line as ``summary.json`` keeps it) without the
    overrides that only say where on this machine or how the run was laid out, the
    ``EXCLUDED`` keys but ``seed`` and ``experiment`` (which name the run's folder) and the
    ``LAYOUT`` keys (e.g. ``runs_root=/some/machine/path``): the command that makes the same
    run on another machine, as the policy manifest gives it."""
    local = (set(EXCLUDED) - {"seed", "experiment"}) | set(LAYOUT)
    kept = [word for word in command.split(" ")
            if word.split("=", 1)[0].lstrip("+~") not in local or "=" not in word]
    return " ".join(kept)


def flat(tree: Mapping[str, Any], prefix_: str = "") -> dict[str, Any]:
    """``{"a.b": value}`` of a nested mapping (lists are values)."""
    out: dict[str, Any] = {}
    for key, value in tree.items():
        if isinstance(value, Mapping):
            out.update(flat(value, f"{prefix_}{key}."))
        else:
            out[f"{prefix_}{key}"] = value
    return out


def _text(value: Any) -> str:
    return json.dumps(value, separators=(",", ":")) if isinstance(value, list) else str(value)


def differences(cfg: DictConfig | Mapping[str, Any]) -> list[str]:
    """``key=value`` of every identity key whose value is not the schema's default."""
    default = flat(identity(OmegaConf.structured(Config)))
    return [f"{k}={_text(v)}" for k, v in flat(identity(cfg)).items()
            if k not in default or default[k] != v]


def header(cfg: DictConfig | Mapping[str, Any], overrides: list[str] | None = None) -> str:
    """The comment lines at the top of a run's ``config.yaml``: its identity, the overrides it
    was started with (when known) and every key that differs from the schema's defaults."""
    lines = [f"# run {run_name(cfg)}: identity = the SHA-256 of this config without "
             f"{', '.join(EXCLUDED)} (wam/runs/identity.py)"]
    if overrides is not None:
        lines.append(f"# overrides: {' '.join(overrides) or '(none)'}")
    changed = " ".join(differences(cfg)) or "(nothing)"
    lines += textwrap.wrap(f"differs from the defaults: {changed}", width=98,
                           initial_indent="# ", subsequent_indent="#   ",
                           break_long_words=False, break_on_hyphens=False)
    return "\n".join(lines) + "\n"


def config_text(cfg: DictConfig, overrides: list[str] | None = None) -> str:
    """A new run's ``config.yaml``: ``header`` then the resolved config."""
    return header(cfg, overrides) + OmegaConf.to_yaml(cfg, resolve=True)
