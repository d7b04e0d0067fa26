"""Which runs each figure and table of the report is over: one config per curve, never two pooled.

A run's ``group`` is its config without the seed (``collect.config_groups``); its seeds are the
only thing a curve or a table row averages over. The rules (``shown``):

* Fig. 6a/6b and the training numbers: one curve per group of the compared condition (scenario,
  body, σ). A curve is named by its observation mode when that mode has one group, else by
  ``<obs> (<group>)``, so two configs of one mode are two curves. The paper's ordering is
  compared only when the curves' configs differ in nothing but the observation mode (one
  ``comparison``).
* Table II, Fig. 8 and the transport table: each condition (Table II), the noise curves and each
  transport task come from one group: the preferred one that has them (W+L, upright, standard,
  σ = 0, then most runs, then name: ``preference``); the others are named as not shown.
* Table II and Fig. 8 are one policy's, as in the paper (5 × 100 episodes of one policy; the
  noise curves of one policy): the group's lowest seed that has the condition, i.e. the
  shipped seed 0 (``one_policy``). The Table II conditions of every seed are the
  generalisation section's (``generalization.table2_by_seed``).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from .collect import Collection
from .tables import select_runs


def preference(runs: pd.DataFrame) -> list[str]:
    """The groups of complete runs, the preferred first (the paper's protocol, W+L, upright,
    standard, σ = 0, more runs, then by name)."""
    complete = runs[runs["complete"]]
    if complete.empty:
        return []
    per = complete.groupby("group", dropna=False).agg(
        obs=("obs", "first"), scenario=("scenario", "first"), body=("body", "first"),
        sigma=("sigma", "first"), protocol=("protocol", "first"), n=("path", "count"),
    ).reset_index()
    per["_score"] = ((per["protocol"] != "paper").astype(int) * 16
                     + (per["obs"] != "wl").astype(int) * 8
                     + (per["scenario"] != "upright").astype(int) * 4
                     + (per["body"] != "standard").astype(int) * 2
                     + (~np.isclose(per["sigma"].astype(float), 0.0)).astype(int))
    per = per.sort_values(["_score", "n", "group"], ascending=[True, False, True])
    return [str(g) for g in per["group"]]


def _first_group(frame: pd.DataFrame, order: Sequence[str]) -> str | None:
    present = set(frame["group"])
    return next((g for g in order if g in present), None)


def one_policy(frame: pd.DataFrame, by: str | None = None) -> pd.DataFrame:
    """The rows of one run: the lowest seed (then the first path) — per value of ``by`` when
    given (each Table II condition from the lowest seed that has it).

    Args:
        frame: run-annotated rows (``path`` and ``seed`` columns) of one group.
        by: a column whose values each get their own run (``None``: one run for all).

    Returns:
        The rows of the chosen run(s), in their order.
    """
    if frame.empty:
        return frame
    parts = [frame] if by is None else [g for _, g in frame.groupby(by, sort=False)]
    keep: set[tuple[Any, str]] = set()
    for part in parts:
        runs = part.drop_duplicates("path").sort_values(["seed", "path"], kind="stable")
        key = None if by is None else part[by].iloc[0]
        keep.add((key, str(runs["path"].iloc[0])))
    keys = [None] * len(frame) if by is None else list(frame[by])
    return frame[[(k, str(p)) in keep for k, p in zip(keys, frame["path"], strict=True)]]


def curve_keys(runs: pd.DataFrame) -> dict[str, str]:
    """``{group: curve key}`` of the given runs: the obs, or ``<obs> (<group>)`` when another
    group has the same obs."""
    groups = runs.drop_duplicates("group")[["group", "obs"]]
    counts = groups["obs"].value_counts()
    return {str(g): str(o) if counts[o] == 1 else f"{o} ({g})"
            for g, o in zip(groups["group"], groups["obs"], strict=True)}


def _in(frame: pd.DataFrame, keys: dict[str, str]) -> pd.DataFrame:
    """The rows of the groups in ``keys``."""
    return frame if frame.empty else frame[frame["group"].isin(list(keys))]


def _keyed(frame: pd.DataFrame, keys: dict[str, str]) -> pd.DataFrame:
    if frame.empty:
        return frame
    return frame.assign(obs=frame["group"].map(keys).fillna(frame["obs"]))


def shown(collection: Collection, scenario: str = "upright", body: str = "standard",
          sigma: float = 0.0) -> Collection:
    """The collection as the report shows it (the rules of the module docstring); idempotent.

    Args:
        collection: every run collected.
        scenario, body, sigma: the training condition of Fig. 6 and the training numbers.

    Returns:
        A collection whose ``episodes`` and ``online_eval`` hold the compared condition with
        ``obs`` replaced by the curve key, and whose ``success``, ``noise`` and ``transport``
        hold one group per condition, for the noise curves and per task; ``shown_groups``
        names them.
    """
    if collection.shown_groups:
        return collection
    selected = select_runs(collection.complete_runs, scenario, body, sigma)
    protocol = next((p for p in ("paper", "recipe") if (selected["protocol"] == p).any()), None)
    if protocol is not None:  # the paper's figures: one protocol's curves (the paper's first)
        selected = selected[selected["protocol"] == protocol]
    keys = curve_keys(selected)
    order = preference(collection.runs)
    success = collection.success
    by_condition: dict[str, str] = {}
    if not success.empty:
        for condition in dict.fromkeys(success["condition"]):
            group = _first_group(success[success["condition"] == condition], order)
            if group is not None:
                by_condition[str(condition)] = group
        keep = [by_condition.get(c) == g for c, g in zip(success["condition"], success["group"],
                                                         strict=True)]
        success = one_policy(success[keep], by="condition")
    noise_group = _first_group(collection.noise, order) if not collection.noise.empty else None
    noise = one_policy(collection.noise[collection.noise["group"] == noise_group])
    transport = collection.transport
    by_task: dict[str, str] = {}
    if not transport.empty:
        for task in dict.fromkeys(transport["task"]):
            group = _first_group(transport[transport["task"] == task], order)
            if group is not None:
                by_task[str(task)] = group
        transport = transport[[by_task.get(t) == g for t, g in zip(
            transport["task"], transport["group"], strict=True)]]
    groups: dict[str, Any] = {
        "training": {key: group for group, key in keys.items()}, "protocol": protocol,
        "comparable": bool(selected["comparison"].nunique() <= 1),
        "success": by_condition, "noise": noise_group, "transport": by_task,
        "not_shown": sorted(set(order) - set(keys) - set(by_condition.values())
                            - {noise_group} - set(by_task.values())),
    }
    return dataclasses.replace(
        collection,
        episodes=_keyed(_in(select_runs(collection.episodes, scenario, body, sigma), keys), keys),
        online_eval=_keyed(_in(select_runs(collection.online_eval, scenario, body, sigma), keys),
                           keys),
        success=success, noise=noise, transport=transport, shown_groups=groups)


def names(groups: Sequence[str]) -> str:
    """Groups for a heading: ``exp/a, exp/b`` as ``exp: a, b`` when they share the experiment."""
    groups = list(dict.fromkeys(g for g in groups if g))
    if not groups:
        return "no runs"
    experiments = {g.split("/", 1)[0] for g in groups}
    if len(experiments) == 1:
        return f"{experiments.pop()}: " + ", ".join(g.split("/", 1)[1] for g in groups)
    return ", ".join(groups)


def of_runs(collection: Collection, run_dirs: Sequence[Path]) -> list[str]:
    """The groups of the given run folders (those collected)."""
    runs = collection.runs
    by_dir = {(collection.root / p).resolve(): g
              for p, g in zip(runs["path"], runs["group"], strict=True)}
    return [by_dir[d.resolve()] for d in run_dirs if d.resolve() in by_dir]
