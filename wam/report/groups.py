"""Which runs each figure and table is over: one config per curve, never two pooled.

A run's ``group`` is its config without the seed (``collect.config_groups``); its seeds are
the only thing a curve or a row averages over (``shown``):

* Fig. 6a/6b and the training numbers: one curve per group of the compared condition
  (scenario, body, σ), named by its observation mode, or ``<obs> (<group>)`` when the mode has
  two groups. The paper's ordering is compared only when the curves' configs differ in nothing
  but the observation mode (one ``comparison``).
* Table II, Fig. 8 and the transport table: each condition, the noise curves and each
  transport task come from one group, the preferred one that has them (``preference``); the
  others are named as not shown. Table II and Fig. 8 are one policy's, as in the paper: the
  group's lowest seed that has the condition (``one_policy``).
* The seeds of ``SEEDS_EXPERIMENT`` (the horizontal recipe trained on every seed, issue #28)
  are a distribution beside the shipped policy, never its stand-in: no preferred group.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

import numpy as np
import pandas as pd

from .collect import Collection
from .stats import select_runs

SEEDS_EXPERIMENT = "horizontal_seeds"


def preference(runs: pd.DataFrame) -> list[str]:
    """The groups of complete runs, the preferred first (the paper's protocol, W+L, upright,
    standard, σ = 0, more runs, then by name); ``SEEDS_EXPERIMENT``'s left out."""
    complete = runs[runs["complete"] & (runs["experiment"] != SEEDS_EXPERIMENT)]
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
    """The rows of one run, the lowest seed (then the first path); per value of ``by`` when
    given (each Table II condition from the lowest seed that has it)."""
    if frame.empty:
        return frame
    parts = [frame] if by is None else [g for _, g in frame.groupby(by, sort=False)]
    keep: set[tuple[Any, str]] = set()
    for part in parts:
        runs = part.drop_duplicates("path").sort_values(["seed", "path"], kind="stable")
        keep.add((None if by is None else part[by].iloc[0], str(runs["path"].iloc[0])))
    keys = [None] * len(frame) if by is None else list(frame[by])
    return frame[[(k, str(p)) in keep for k, p in zip(keys, frame["path"], strict=True)]]


def curve_keys(runs: pd.DataFrame) -> dict[str, str]:
    """``{group: curve key}``: the obs, or ``<obs> (<group>)`` when another group has it."""
    groups = runs.drop_duplicates("group")[["group", "obs"]]
    counts = groups["obs"].value_counts()
    return {str(g): str(o) if counts[o] == 1 else f"{o} ({g})"
            for g, o in zip(groups["group"], groups["obs"], strict=True)}


def _keyed(frame: pd.DataFrame, keys: dict[str, str]) -> pd.DataFrame:
    """The rows of the groups in ``keys``, ``obs`` replaced by the curve key."""
    if frame.empty:
        return frame
    frame = frame[frame["group"].isin(list(keys))]
    return frame.assign(obs=frame["group"].map(keys).fillna(frame["obs"]))


def _by_value(frame: pd.DataFrame, column: str, order: Sequence[str]) -> dict[str, str]:
    """``{value of column: its preferred group}``."""
    out = {}
    for value in dict.fromkeys(frame[column]) if len(frame) else ():
        group = _first_group(frame[frame[column] == value], order)
        if group is not None:
            out[str(value)] = group
    return out


def shown(collection: Collection, scenario: str = "upright", body: str = "standard",
          sigma: float = 0.0) -> Collection:
    """The collection as the report shows it (the module docstring's rules); idempotent:
    ``episodes``/``online_eval`` of the compared condition keyed by curve, ``success``,
    ``noise`` and ``transport`` one group per condition, noise curve and task;
    ``shown_groups`` names them."""
    if collection.shown_groups:
        return collection
    selected = select_runs(collection.complete_runs, scenario, body, sigma)
    protocol = next((p for p in ("paper", "recipe") if (selected["protocol"] == p).any()), None)
    if protocol is not None:  # the paper's figures: one protocol's curves (the paper's first)
        selected = selected[selected["protocol"] == protocol]
    keys = curve_keys(selected)
    order = preference(collection.runs)
    success, transport = collection.success, collection.transport
    by_condition = _by_value(success, "condition", order)
    if len(success):
        success = one_policy(success[[by_condition.get(c) == g for c, g in zip(
            success["condition"], success["group"], strict=True)]], by="condition")
    noise_group = _first_group(collection.noise, order) if len(collection.noise) else None
    noise = one_policy(collection.noise[collection.noise["group"] == noise_group])
    by_task = _by_value(transport, "task", order)
    if len(transport):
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
        collection, success=success, noise=noise, transport=transport, shown_groups=groups,
        episodes=_keyed(select_runs(collection.episodes, scenario, body, sigma), keys),
        online_eval=_keyed(select_runs(collection.online_eval, scenario, body, sigma), keys))


def names(groups: Sequence[str]) -> str:
    """Groups for a heading: ``exp/a, exp/b`` as ``exp: a, b`` when they share the experiment."""
    groups = list(dict.fromkeys(g for g in groups if g))
    if not groups:
        return "no runs"
    experiments = {g.split("/", 1)[0] for g in groups}
    if len(experiments) == 1:
        return f"{experiments.pop()}: " + ", ".join(g.split("/", 1)[1] for g in groups)
    return ", ".join(groups)

