"""Gather the run folders below a root into pandas frames: the one place the report reads runs.

A run is any folder with a ``config.yaml`` at any depth (``wam.runs.folders.run_folders``); what
it is comes from its ``config.yaml`` (and ``summary.json``), never from folder names: its
``group`` is its config without the seed (``<experiment>/<run_name>``, ``wam.runs.identity``),
its ``comparison`` the same without the observation mode. A run is complete only when
``summary.json`` parses (the trainer writes it last); incomplete runs appear in
``Collection.runs`` but contribute no rows to the other frames, so partial runs never leak into
the statistics.
"""

from __future__ import annotations

import copy
import dataclasses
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
from wam.runs.folders import load_yaml, run_folders
from wam.runs.identity import EXCLUDED, HASH_CHARS, group_name, identity, lookup, normalised

from .protocols import protocol_of

RUN_COLUMNS = ["path", "experiment", "scenario", "body", "obs", "sigma", "seed", "group",
               "comparison", "protocol", "domain"]
RUNS_COLUMNS = [*RUN_COLUMNS, "complete", "status", "motion", "algo", "trained_water",
                "episodes_total", "timesteps", "success_rate", "final_linking_mean",
                "final_eval_episodes", "wall_time_s", "git_commit", "machine", "has_eval",
                "eval_dir", "eval_command", "eval_git_commit", "eval_machine",
                "eval_wall_time_s", "eval_calls", "versions", "resumed_at"]
SUCCESS_COLUMNS = ["condition", "batch", "episode", "final_linking", "success"]
NOISE_COLUMNS = ["sigma", "episode", "step", "linking"]
TRANSPORT_COLUMNS = list(TRANSPORT_CSV_COLUMNS)
TRANSPORT_OPTIONAL = ("self_support", "arm_share", "torque_share", "water")
"""Transport columns absent from older files; read as NaN (for a lift: load not recorded)."""
GENERALIZATION_COLUMNS = ["condition", "kind", "feed", "episode", "final_linking", "success"]
EVAL_FILES = {"success": ("success.csv", SUCCESS_COLUMNS, ()),
              "noise": ("noise.csv", NOISE_COLUMNS, ()),
              "transport": ("transport.csv", TRANSPORT_COLUMNS, TRANSPORT_OPTIONAL),
              "generalization": ("generalization.csv", GENERALIZATION_COLUMNS, ()),
              "water": ("water.csv", [*SUCCESS_COLUMNS, "water"], ()),
              "controls": ("controls.csv", ["condition"], ())}
"""The frames read from a run's ``eval/``: file, columns it must hold, optional columns."""
FRAMES = ("episodes", "online_eval", *EVAL_FILES)


def _frame(columns: Sequence[str]) -> pd.DataFrame:
    return pd.DataFrame({c: pd.Series(dtype=float) for c in [*RUN_COLUMNS, *columns]})


@dataclass
class Collection:
    """All runs under a root as frames. ``runs``: one row per run folder (complete or not).
    The other frames hold the CSV rows of complete runs with ``RUN_COLUMNS`` in front: in
    ``noise`` ``sigma`` is the evaluation's noise and ``train_sigma`` the run's; in
    ``transport`` ``body`` is the body transported and ``train_body`` the run's, and
    ``self_support`` a lift's share of the weight on the person's legs (NaN: drag, or not
    recorded). ``reachable``: the first ``eval/reachable.csv`` of any run (the same for all)."""

    root: Path
    runs: pd.DataFrame
    episodes: pd.DataFrame
    online_eval: pd.DataFrame
    success: pd.DataFrame
    noise: pd.DataFrame
    transport: pd.DataFrame = field(default_factory=lambda: _transport_frame([]))
    warnings: list[str] = field(default_factory=list)
    shown_groups: dict[str, Any] = field(default_factory=dict)
    """Set by ``groups.shown``: the config group of every curve, condition and task shown."""
    generalization: pd.DataFrame = field(
        default_factory=lambda: _frame(GENERALIZATION_COLUMNS))
    water: pd.DataFrame = field(default_factory=lambda: _frame([*SUCCESS_COLUMNS, "water"]))
    controls: pd.DataFrame = field(default_factory=lambda: _frame(["condition"]))
    reachable: pd.DataFrame = field(default_factory=lambda: pd.DataFrame(
        columns=["condition", "kind", "scripted_linking"]))

    @property
    def complete_runs(self) -> pd.DataFrame:
        return self.runs[self.runs["complete"]]

    def domain(self, domain: str) -> Collection:
        """The runs of one training domain (frames filtered alike)."""
        return dataclasses.replace(self, runs=self.runs[self.runs["domain"] == domain], **{
            f: getattr(self, f)[getattr(self, f)["domain"] == domain] for f in FRAMES})


def _read_json(path: Path) -> dict:
    data = json.loads(path.read_text(encoding="utf-8"))
    if not isinstance(data, dict):
        raise ValueError("top level is not an object")
    return data


def _read_csv(path: Path, columns: Sequence[str], optional: Sequence[str] = ()) -> pd.DataFrame:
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
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def _short_hash(tree: Any) -> str:
    text = json.dumps(tree, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:HASH_CHARS]


def config_groups(config: dict[str, Any]) -> tuple[str, str]:
    """``(group, comparison)`` of a config: ``<experiment>/<run_name>`` (the config but the
    seed) and the same without ``obs.name``; a config outside the schema by its own text."""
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
    return config_groups(load_yaml(text) or {})


def _read_config(row: dict[str, Any], config_path: Path, warnings: list[str]) -> None:
    try:
        text = config_path.read_text(encoding="utf-8")
        config = load_yaml(text) or {}
        row["group"], row["comparison"] = _groups_of_text(text)
        row["experiment"] = str(config.get("experiment", ""))
        row["protocol"] = protocol_of(config)
        for key in ("scenario", "body", "obs", "motion", "domain", "algo"):
            value = lookup(config, f"{key}.name") if key != "obs" else lookup(config, "obs")
            value = value.get("name") if isinstance(value, dict) else value
            if value is not None:
                row[key] = str(value)
        if lookup(config, "noise.sigma") is not None:
            row["sigma"] = _float(lookup(config, "noise.sigma"))
        if lookup(config, "seed") is not None:
            row["seed"] = int(lookup(config, "seed"))
        row["trained_water"] = str(lookup(config, "env.water") or "anchor")
    except (yaml.YAMLError, TypeError, ValueError) as exc:
        warnings.append(f"{row['path']}: unreadable config.yaml ({exc})")


def _read_run(run_dir: Path, root: Path, warnings: list[str]
              ) -> tuple[dict, dict[str, pd.DataFrame]]:
    """One run folder as (runs row, {frame name: rows})."""
    row: dict[str, Any] = dict.fromkeys(RUNS_COLUMNS)
    row.update(path=str(run_dir.relative_to(root)), experiment="", sigma=math.nan, seed=-1,
               group="", comparison="", complete=False, has_eval=False,
               trained_water="anchor")  # runs made before env.water: the anchor weld
    if (run_dir / "config.yaml").exists():
        _read_config(row, run_dir / "config.yaml", warnings)
    if not (run_dir / "summary.json").exists():
        row["status"] = "incomplete: no summary.json"
        return row, {}
    try:
        summary = _read_json(run_dir / "summary.json")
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
    for key in ("timesteps", "success_rate", "final_linking_mean", "wall_time_s",
                "final_eval_episodes"):
        row[key] = _float(summary.get(key))
    if isinstance(summary.get("versions"), dict):
        row["versions"] = summary["versions"]
    if isinstance(summary.get("resumed_at_episodes"), list):
        row["resumed_at"] = [int(e) for e in summary["resumed_at_episodes"]]
    frames: dict[str, pd.DataFrame] = {}
    try:  # episodes.csv may be left out of a compact run (no training curve then)
        for name, fields in (("episodes", OUTCOME_FIELDS), ("online_eval", EVAL_FIELDS)):
            if (run_dir / f"{name}.csv").exists():
                frames[name] = _read_csv(run_dir / f"{name}.csv", fields)
    except (OSError, ValueError, pd.errors.ParserError) as exc:
        row["status"] = f"failed: {exc}"
        return row, {}
    row.update(complete=True, status="complete")
    eval_dir = run_dir / "eval"
    if not eval_dir.is_dir():
        return row, frames
    row.update(has_eval=True, eval_dir=str(eval_dir))
    for name, (fname, cols, optional) in EVAL_FILES.items():
        if (eval_dir / fname).exists():
            try:
                frames[name] = _read_csv(eval_dir / fname, cols, optional)
            except (OSError, ValueError, pd.errors.ParserError) as exc:
                warnings.append(f"{row['path']}: unreadable eval/{fname} ({exc})")
    if "transport" in frames:
        frames["transport"] = fill_water(frames["transport"], row["trained_water"])
    if (eval_dir / "reachable.csv").exists():
        frames["reachable"] = pd.read_csv(eval_dir / "reachable.csv")
    if (eval_dir / "meta.json").exists():
        try:
            meta = _read_json(eval_dir / "meta.json")
            calls = eval_calls(eval_dir)
            row.update(eval_command=meta.get("command"), eval_git_commit=meta.get("git_commit"),
                       eval_machine=meta.get("machine"), eval_calls=calls,
                       eval_wall_time_s=float(sum(_float(c.get("wall_time_s")) for c in calls)))
        except (OSError, ValueError) as exc:
            warnings.append(f"{row['path']}: unreadable eval/meta.json ({exc})")
    return row, frames


def _with_run_columns(parts: list[tuple[dict, pd.DataFrame]], columns: Sequence[str]
                      ) -> pd.DataFrame:
    """Per-run frames concatenated with the run identity columns in front."""
    frames = []
    for row, frame in parts:
        frame = frame.rename(columns={"sigma": "eval_sigma"}) if "sigma" in frame else frame.copy()
        for key in reversed(RUN_COLUMNS):
            frame.insert(0, key, row[key])
        frames.append(frame)
    return pd.concat(frames, ignore_index=True) if frames else _frame(columns)


def _transport_frame(parts: list[tuple[dict, pd.DataFrame]]) -> pd.DataFrame:
    """Transport rows; the transported ``body`` is kept, the run's is ``train_body``."""
    parts = [(row, frame.rename(columns={"body": "eval_body"})) for row, frame in parts]
    frame = _with_run_columns(parts, ["eval_body" if c == "body" else c
                                      for c in TRANSPORT_COLUMNS])
    frame = frame.rename(columns={"body": "train_body", "eval_body": "body"})
    if parts:
        frame = frame.astype({"task": str, "body": str, "self_support": float, "water": str})
    return frame


def collect(runs_root: str | Path, experiment: str | None = None,
            domain: str | None = "paper") -> Collection:
    """Every run below ``runs_root`` (of one experiment, if given) trained on ``domain``
    (``paper`` by default, so the paper's sections never pool randomised runs; ``None``: every
    domain; a run without the key was trained before randomisation existed: ``paper``)."""
    root = Path(runs_root)
    warnings: list[str] = []
    rows: list[dict] = []
    parts: dict[str, list[tuple[dict, pd.DataFrame]]] = {name: [] for name in FRAMES}
    reachable = None
    for run_dir in run_folders(root):
        row, frames = _read_run(run_dir, root, warnings)
        reachable = frames.pop("reachable", None) if reachable is None else reachable
        frames.pop("reachable", None)
        row["domain"] = row.get("domain") or "paper"
        if (experiment is not None and row["experiment"] != experiment) or (
                domain is not None and row["domain"] != domain):
            continue
        rows.append(row)
        for name, frame in frames.items():
            parts[name].append((row, frame))
    runs = pd.DataFrame(rows, columns=RUNS_COLUMNS).astype({"complete": bool, "has_eval": bool})
    noise = _with_run_columns(parts["noise"], ["eval_sigma", *NOISE_COLUMNS[1:]])
    frames = {name: _with_run_columns(parts[name], EVAL_FILES[name][1])
              for name in ("success", "generalization", "water", "controls")}
    out = Collection(root=root, runs=runs,
                     episodes=_with_run_columns(parts["episodes"], OUTCOME_FIELDS),
                     online_eval=_with_run_columns(parts["online_eval"], EVAL_FIELDS),
                     noise=noise.rename(columns={"sigma": "train_sigma", "eval_sigma": "sigma"}),
                     transport=_transport_frame(parts["transport"]), warnings=warnings, **frames)
    if reachable is not None:
        out.reachable = reachable
    return out


def run_label(scenario: str, body: str, obs: str, sigma: float, seed: int) -> str:
    """Directory-style name of a run, e.g. ``upright-standard-wl-sigma0.0/seed=0``."""
    return f"{scenario}-{body}-{obs}-sigma{sigma_key(sigma)}/seed={seed}"


def sigma_key(sigma: float) -> str:
    """Canonical text of a noise level in folder names and JSON keys (``0.0``)."""
    return str(round(float(sigma), 6))


def missing_runs(collection: Collection, expected_obs: Iterable[str],
                 expected_seeds: Iterable[int], scenario: str = "upright",
                 body: str = "standard", sigma: float = 0.0) -> list[str]:
    """Expected (obs, seed) runs without a complete run folder, one line each: the run label,
    then why (no folder, or the statuses of the incomplete ones)."""
    runs, out = collection.runs, []
    for obs in expected_obs:
        for seed in expected_seeds:
            match = runs[(runs["scenario"] == scenario) & (runs["body"] == body)
                         & (runs["obs"] == obs) & (runs["seed"] == seed)
                         & np.isclose(runs["sigma"].astype(float), sigma)]
            label = run_label(scenario, body, obs, sigma, seed)
            if match.empty:
                out.append(f"{label}: missing (no run directory)")
            elif not match["complete"].any():
                out.append(f"{label}: " + "; ".join(f"{r.path}: {r.status}"
                                                    for r in match.itertuples()))
    return out


def failed_runs(collection: Collection) -> list[str]:
    """Every run folder that is not complete, with its status."""
    bad = collection.runs[~collection.runs["complete"]]
    return [f"{r.path}: {r.status}" for r in bad.itertuples()]
