"""Gather training/evaluation run directories into pandas frames.

A run is any folder with a ``config.yaml`` at any depth below the root (``runs``, one
experiment's folder, one config's folder or one run; ``wam.runs.folders.run_folders``). What a
run is comes from its ``config.yaml`` (and ``summary.json``), never from folder names: its
``group`` is its config without the seed (``<experiment>/<run_name>``, ``wam.runs.identity``),
its ``comparison`` the same without the observation mode. A run is complete only when
``summary.json`` exists and parses (it is written last by the trainer); incomplete runs appear
in ``Collection.runs`` but contribute no numbers to the other frames, so that partial runs never
leak into the reported statistics.
"""

from __future__ import annotations

import copy
import functools
import hashlib
import json
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import yaml

from wam.agents.logs import EVAL_FIELDS, OUTCOME_FIELDS
from wam.protocols.transport_protocol import CSV_COLUMNS as TRANSPORT_CSV_COLUMNS
from wam.protocols.transport_protocol import fill_water
from wam.provenance import eval_calls
from wam.runs.folders import run_folders
from wam.runs.identity import EXCLUDED, HASH_CHARS, group_name, identity, lookup, normalised

from .protocols import protocol_of

RUN_COLUMNS = ["path", "experiment", "scenario", "body", "obs", "sigma", "seed", "group",
               "comparison", "protocol"]
RUNS_COLUMNS = [
    *RUN_COLUMNS,
    "domain",
    "complete",
    "status",
    "motion",
    "episodes_total",
    "timesteps",
    "success_rate",
    "final_linking_mean",
    "wall_time_s",
    "git_commit",
    "machine",
    "has_eval",
    "eval_dir",
    "eval_command",
    "eval_git_commit",
    "eval_machine",
    "eval_wall_time_s",
    "eval_calls",
    "versions",
    "resumed_at",
]
SUCCESS_COLUMNS = ["condition", "batch", "episode", "final_linking", "success"]
NOISE_COLUMNS = ["sigma", "episode", "step", "linking"]
TRANSPORT_COLUMNS = list(TRANSPORT_CSV_COLUMNS)
"""Columns of ``eval/transport.csv`` (``wam.transport_protocol.CSV_COLUMNS``) as a list."""
TRANSPORT_OPTIONAL = ("self_support", "arm_share", "torque_share", "water")
"""Transport columns absent from older files; read as NaN (for a lift: load not recorded)."""

@dataclass
class Collection:
    """All runs under a root, as DataFrames.

    ``runs``: one row per run directory (complete or not). ``episodes``, ``online_eval``,
    ``success`` and ``noise`` hold the CSV rows of complete runs with the run columns
    (path, experiment, scenario, body, obs, sigma, seed) prepended; in ``noise`` the column
    ``sigma`` is the evaluation noise level and the run's training noise is ``train_sigma``.
    ``transport`` holds the rows of ``eval/transport.csv`` (``python -m wam.transport``); there
    the column ``body`` is the body held and transported, the run's training body is
    ``train_body``, and ``self_support`` is a lift's share of the weight on the person's own
    legs (NaN for drag and for lifts recorded before the column existed).
    """

    root: Path
    runs: pd.DataFrame
    episodes: pd.DataFrame
    online_eval: pd.DataFrame
    success: pd.DataFrame
    noise: pd.DataFrame
    transport: pd.DataFrame = field(default_factory=lambda: _empty_transport())
    warnings: list[str] = field(default_factory=list)
    shown_groups: dict[str, Any] = field(default_factory=dict)
    """Set by ``groups.shown``: the config group of every curve, condition and task shown."""

    @property
    def complete_runs(self) -> pd.DataFrame:
        """Rows of ``runs`` whose summary.json exists and parsed."""
        return self.runs[self.runs["complete"]]


def _read_json(path: Path) -> dict:
    with path.open(encoding="utf-8") as fh:
        data = json.load(fh)
    if not isinstance(data, dict):
        raise ValueError("top level is not an object")
    return data


def _read_csv(path: Path, columns: Sequence[str], optional: Sequence[str] = ()) -> pd.DataFrame:
    """Read a CSV that must hold ``columns``; absent ``optional`` ones are added as NaN."""
    frame = pd.read_csv(path)
    absent = [c for c in columns if c not in frame.columns and c not in optional]
    if absent:
        raise ValueError(f"{path.name} lacks columns {absent}")
    for c in optional:
        if c not in frame.columns:
            frame[c] = math.nan
    return frame


def _float(value: Any) -> float:
    try:
        out = float(value)
    except (TypeError, ValueError):
        return math.nan
    return out


def _short_hash(tree: Any) -> str:
    text = json.dumps(tree, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:HASH_CHARS]


def config_groups(config: dict[str, Any]) -> tuple[str, str]:
    """``(group, comparison)`` of a run's config: ``<experiment>/<run_name>`` (the config but the
    seed) and the same without ``obs.name`` (the configs an observation ablation compares). A
    config outside the schema (hand-made) is identified by the hash of its own text."""
    experiment = str(config.get("experiment", ""))
    try:
        full = normalised(config)
        tree, group = identity(full), group_name(full)
    except Exception:  # noqa: BLE001 - any config is grouped; a foreign one by its own text
        tree = {k: v for k, v in config.items() if k not in EXCLUDED}
        group = f"{experiment}/config-{_short_hash(tree)}"
    tree = copy.deepcopy(tree)
    if isinstance(tree.get("obs"), dict):
        tree["obs"].pop("name", None)
    else:
        tree.pop("obs", None)
    return group, f"{experiment}/{_short_hash(tree)}"


@functools.lru_cache(maxsize=4096)
def _groups_of_text(text: str) -> tuple[str, str]:
    """``config_groups`` of a config.yaml's text (the report collects a root several times)."""
    return config_groups(yaml.safe_load(text) or {})


def _identity(run_dir: Path, root: Path) -> dict[str, Any]:
    """The run's place (relative to the root) and its group; the rest comes from its files."""
    return {"path": str(run_dir.relative_to(root)), "experiment": "", "scenario": None,
            "body": None, "obs": None, "sigma": math.nan, "seed": -1, "group": "",
            "comparison": "", "protocol": None}


def _read_run(
    run_dir: Path, root: Path, warnings: list[str]
) -> tuple[dict, dict[str, pd.DataFrame]]:
    """Read one run directory into (runs row, {frame name: rows})."""
    row: dict[str, Any] = dict.fromkeys(RUNS_COLUMNS)
    row.update(_identity(run_dir, root))
    row.update(complete=False, has_eval=False)

    config_path = run_dir / "config.yaml"
    water = "anchor"  # runs made before env.water existed
    if config_path.exists():
        try:
            text = config_path.read_text(encoding="utf-8")
            config = yaml.safe_load(text) or {}
            row["group"], row["comparison"] = _groups_of_text(text)
            row["experiment"] = str(config.get("experiment", ""))
            row["protocol"] = protocol_of(config)
            for key, dotted in [
                ("scenario", "scenario.name"),
                ("body", "body.name"),
                ("obs", "obs"),
                ("motion", "motion.name"),
                ("domain", "domain.name"),
            ]:
                value = lookup(config, dotted)
                if isinstance(value, dict):
                    value = value.get("name")
                if value is not None:
                    row[key] = str(value)
            if lookup(config, "noise.sigma") is not None:
                row["sigma"] = _float(lookup(config, "noise.sigma"))
            if lookup(config, "seed") is not None:
                row["seed"] = int(lookup(config, "seed"))
            water = str(lookup(config, "env.water") or water)
        except (yaml.YAMLError, TypeError, ValueError) as exc:
            warnings.append(f"{row['path']}: unreadable config.yaml ({exc})")

    summary_path = run_dir / "summary.json"
    if not summary_path.exists():
        row["status"] = "incomplete: no summary.json"
        return row, {}
    try:
        summary = _read_json(summary_path)
    except (OSError, ValueError) as exc:
        row["status"] = f"failed: unreadable summary.json ({exc})"
        return row, {}

    for key in ("scenario", "body", "obs", "motion", "git_commit", "machine"):
        if summary.get(key) is not None:
            row[key] = str(summary[key])
    if summary.get("sigma") is not None:
        row["sigma"] = _float(summary["sigma"])
    if summary.get("seed") is not None:
        row["seed"] = int(summary["seed"])
    row["episodes_total"] = _float(summary.get("episodes"))
    for key in ("timesteps", "success_rate", "final_linking_mean", "wall_time_s"):
        row[key] = _float(summary.get(key))
    if isinstance(summary.get("versions"), dict):
        row["versions"] = summary["versions"]
    if isinstance(summary.get("resumed_at_episodes"), list):
        row["resumed_at"] = [int(e) for e in summary["resumed_at_episodes"]]

    frames: dict[str, pd.DataFrame] = {}
    try:  # episodes.csv may be left out of a compact run (no training curve then)
        if (run_dir / "episodes.csv").exists():
            frames["episodes"] = _read_csv(run_dir / "episodes.csv", OUTCOME_FIELDS)
        if (run_dir / "online_eval.csv").exists():
            frames["online_eval"] = _read_csv(run_dir / "online_eval.csv", EVAL_FIELDS)
    except (OSError, ValueError, pd.errors.ParserError) as exc:
        row["status"] = f"failed: {exc}"
        return row, {}
    row["complete"] = True
    row["status"] = "complete"

    eval_dir = run_dir / "eval"
    if eval_dir.is_dir():
        row["has_eval"] = True
        row["eval_dir"] = str(eval_dir)
        for name, fname, cols, optional in [
            ("success", "success.csv", SUCCESS_COLUMNS, ()),
            ("noise", "noise.csv", NOISE_COLUMNS, ()),
            ("transport", "transport.csv", TRANSPORT_COLUMNS, TRANSPORT_OPTIONAL),
        ]:
            if (eval_dir / fname).exists():
                try:
                    frames[name] = _read_csv(eval_dir / fname, cols, optional)
                    if name == "transport":
                        frames[name] = fill_water(frames[name], water)
                except (OSError, ValueError, pd.errors.ParserError) as exc:
                    warnings.append(f"{row['path']}: unreadable eval/{fname} ({exc})")
        if (eval_dir / "meta.json").exists():
            try:
                meta = _read_json(eval_dir / "meta.json")
                row["eval_command"] = meta.get("command")
                row["eval_git_commit"] = meta.get("git_commit")
                row["eval_machine"] = meta.get("machine")
                calls = eval_calls(eval_dir)
                row["eval_calls"] = calls
                row["eval_wall_time_s"] = float(sum(_float(c.get("wall_time_s"))
                                                    for c in calls))
            except (OSError, ValueError) as exc:
                warnings.append(f"{row['path']}: unreadable eval/meta.json ({exc})")
    return row, frames


def _with_run_columns(
    parts: list[tuple[dict, pd.DataFrame]], columns: Sequence[str]
) -> pd.DataFrame:
    """Concatenate per-run frames with the run identity columns in front."""
    frames = []
    for row, frame in parts:
        frame = frame.copy()
        if "sigma" in frame.columns:
            frame = frame.rename(columns={"sigma": "eval_sigma"})
        for key in reversed(RUN_COLUMNS):
            frame.insert(0, key, row[key])
        frames.append(frame)
    cols = [*RUN_COLUMNS, *columns]
    if not frames:
        return pd.DataFrame({c: pd.Series(dtype=float) for c in cols})
    return pd.concat(frames, ignore_index=True)


def _empty_transport() -> pd.DataFrame:
    return _transport_frame([])


def _transport_frame(parts: list[tuple[dict, pd.DataFrame]]) -> pd.DataFrame:
    """Run-annotated transport rows; the evaluated ``body`` is kept, the run's is ``train_body``."""
    parts = [(row, frame.rename(columns={"body": "eval_body"})) for row, frame in parts]
    cols = ["eval_body" if c == "body" else c for c in TRANSPORT_COLUMNS]
    frame = _with_run_columns(parts, cols)
    frame = frame.rename(columns={"body": "train_body", "eval_body": "body"})
    if parts:
        frame["task"] = frame["task"].astype(str)
        frame["body"] = frame["body"].astype(str)
        frame["self_support"] = frame["self_support"].astype(float)
        frame["water"] = frame["water"].astype(str)
    return frame


def collect(runs_root: str | Path, experiment: str | None = None,
            domain: str | None = "paper") -> Collection:
    """Read every run under ``runs_root`` (optionally only one experiment) trained on
    ``domain`` (``paper`` by default, so the paper's sections never pool randomised runs;
    ``None``: every domain) into a Collection. A run without the key was trained before
    randomisation existed: ``paper``."""
    root = Path(runs_root)
    warnings: list[str] = []
    rows: list[dict] = []
    parts: dict[str, list[tuple[dict, pd.DataFrame]]] = {
        "episodes": [],
        "online_eval": [],
        "success": [],
        "noise": [],
        "transport": [],
    }
    for run_dir in run_folders(root):  # config.yaml at any depth
        row, frames = _read_run(run_dir, root, warnings)
        if experiment is not None and row["experiment"] != experiment:
            continue
        row["domain"] = row.get("domain") or "paper"
        if domain is not None and row["domain"] != domain:
            continue
        rows.append(row)
        for name, frame in frames.items():
            parts[name].append((row, frame))

    runs = pd.DataFrame(rows, columns=RUNS_COLUMNS)
    runs["complete"] = runs["complete"].astype(bool)
    runs["has_eval"] = runs["has_eval"].astype(bool)
    noise = _with_run_columns(parts["noise"], ["eval_sigma", *NOISE_COLUMNS[1:]])
    noise = noise.rename(columns={"sigma": "train_sigma", "eval_sigma": "sigma"})
    return Collection(
        root=root,
        runs=runs,
        episodes=_with_run_columns(parts["episodes"], OUTCOME_FIELDS),
        online_eval=_with_run_columns(parts["online_eval"], EVAL_FIELDS),
        success=_with_run_columns(parts["success"], SUCCESS_COLUMNS),
        noise=noise,
        transport=_transport_frame(parts["transport"]),
        warnings=warnings,
    )


def run_label(scenario: str, body: str, obs: str, sigma: float, seed: int) -> str:
    """Directory-style name of a run, e.g. ``upright-standard-wl-sigma0.0/seed=0``."""
    return f"{scenario}-{body}-{obs}-sigma{sigma_key(sigma)}/seed={seed}"


def sigma_key(sigma: float) -> str:
    """Canonical text of a noise level as used in directory names and JSON keys (``0.0``)."""
    return str(round(float(sigma), 6))


def missing_runs(
    collection: Collection,
    expected_obs: Iterable[str],
    expected_seeds: Iterable[int],
    scenario: str = "upright",
    body: str = "standard",
    sigma: float = 0.0,
) -> list[str]:
    """Expected (obs, seed) runs without a complete run directory, one line each.

    Each entry starts with the run label (``upright-standard-w-sigma0.0/seed=2``) followed by
    why it is missing: no directory at all, or the status of the incomplete directory.
    """
    runs = collection.runs
    out = []
    for obs in expected_obs:
        for seed in expected_seeds:
            match = runs[
                (runs["scenario"] == scenario)
                & (runs["body"] == body)
                & (runs["obs"] == obs)
                & np.isclose(runs["sigma"].astype(float), sigma)
                & (runs["seed"] == seed)
            ]
            label = run_label(scenario, body, obs, sigma, seed)
            if match.empty:
                out.append(f"{label}: missing (no run directory)")
            elif not match["complete"].any():
                reasons = "; ".join(f"{r.path}: {r.status}" for r in match.itertuples())
                out.append(f"{label}: {reasons}")
    return out


def failed_runs(collection: Collection) -> list[str]:
    """Every run directory that is not complete, with its status."""
    bad = collection.runs[~collection.runs["complete"]]
    return [f"{r.path}: {r.status}" for r in bad.itertuples()]
