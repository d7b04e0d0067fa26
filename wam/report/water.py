"""The person in water: the paper's anchor weld against buoyancy (``wam.sim.water``).

From the runs (their configs, never their folder names) and the calibration (``calibration.json``):
the scripted holds in both water models and the scripted cradle's Γ_H against the lying body's
height (why a fixed cradle cannot pass in ±12.5 cm waves); trained policies in the other water
model (``eval/water.csv``, ``protocols=[water]``) beside their own (``eval/success.csv``); the
horizontal runs by water model (``summary.json``); the cradle lift out of buoyant water and the
drag in both water models (``eval/transport.csv``; rows from before the ``water`` column: the
run's own water).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import pandas as pd

from .collect import Collection
from .page import Context, Page, budget, num, table
from .stats import records

SATURATED = 0.99
"""An arm actuator at this share of its effort limit or more counts as saturated."""
SMOOTH = 10
"""Online evaluations (one episode each) averaged per point of the horizontal curves."""
LABEL = ["experiment", "scenario", "obs", "domain", "trained_water", "seed"]


def _runs(collection: Collection, frame: pd.DataFrame) -> list[tuple[dict[str, Any],
                                                                       pd.DataFrame]]:
    """``(run label, its rows of frame)`` per complete run that has rows, in the runs' order."""
    runs = collection.complete_runs
    by = dict(tuple(frame.groupby("path", sort=False))) if len(frame) else {}
    return [({**{k: getattr(r, k) for k in LABEL}, "seed": int(r.seed)}, by[r.path])
            for r in runs.itertuples() if r.path in by]


def policy_table(collection: Collection) -> pd.DataFrame:
    """Success (%) per run with a water evaluation × condition × water model: its own water's
    from ``success.csv``, the other's from ``water.csv`` (same seeds)."""
    rows, success = [], collection.success
    for label, water in _runs(collection, collection.water):
        own = success[success["path"] == water["path"].iloc[0]]
        both = pd.concat([water, own.assign(water=label["trained_water"])])
        for (condition, mode), g in both.groupby(["condition", "water"], sort=False):
            rows.append({**label, "condition": condition, "water": mode,
                         "success": 100.0 * g["success"].mean(),
                         "final_linking": float(g["final_linking"].mean()), "n": len(g)})
    return pd.DataFrame(rows)


def training_table(collection: Collection) -> pd.DataFrame:
    """The horizontal runs: water model, algorithm, budget and final success (%)."""
    runs = collection.complete_runs
    return pd.DataFrame([{**{k: getattr(r, k) for k in LABEL}, "seed": int(r.seed),
                          "algo": r.algo or "", "episodes": int(r.episodes_total),
                          "success": 100.0 * float(r.success_rate),
                          "final_linking": float(r.final_linking_mean),
                          "n": int(r.final_eval_episodes)}
                         for r in runs[runs["scenario"] == "horizontal"].itertuples()])


def cradle_table(collection: Collection) -> pd.DataFrame:
    """Per run × body of the cradle lift: holds, lifts held, rise, the arms' share of the
    weight and of their effort limits at the end of the lift."""
    rows = []
    for label, frame in _runs(collection, collection.transport):
        cradle = frame[frame["task"] == "cradle"]
        if cradle["arm_share"].isna().all():
            continue
        for body, g in cradle.groupby("body", sort=False):
            rows.append({**label, "body": body, "n": len(g),
                         "gamma_success": 100.0 * g["gamma_success"].mean(),
                         "held": 100.0 * g["held"].mean(),
                         "rise": float(g["humanoid_displacement"].mean()),
                         "robot_rise": float(g["robot_displacement"].mean()),
                         "arm_share": 100.0 * float(g["arm_share"].mean()),
                         "saturated": 100.0 * float((g["torque_share"] >= SATURATED).mean())})
    return pd.DataFrame(rows)


def drag_table(collection: Collection) -> pd.DataFrame:
    """Per run × body × water of the drag, for runs dragged in more than one water model."""
    rows = []
    for label, frame in _runs(collection, collection.transport):
        drag = frame[frame["task"] == "drag"]
        if drag["water"].nunique() < 2:
            continue
        for (body, mode), g in drag.groupby(["body", "water"], sort=False):
            rows.append({**label, "body": body, "water": mode, "n": len(g),
                         "gamma_success": 100.0 * g["gamma_success"].mean(),
                         "held": 100.0 * g["held"].mean()})
    return pd.DataFrame(rows)


def online_table(collection: Collection) -> pd.DataFrame:
    """The horizontal runs' online evaluations, smoothed over ``SMOOTH`` evaluations."""
    runs, online = collection.complete_runs, collection.online_eval
    by = dict(tuple(online.groupby("path", sort=False))) if len(online) else {}
    frames = [pd.DataFrame({"run": f"{r.experiment} ({r.trained_water}, {r.algo or ''}, seed "
                                   f"{int(r.seed)})", "episode": by[r.path]["episode"],
                            "linking": by[r.path]["linking"].rolling(SMOOTH, min_periods=1)
                            .mean()})
              for r in runs[runs["scenario"] == "horizontal"].itertuples() if r.path in by]
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(
        columns=["run", "episode", "linking"])


def horizontal_holds(collection: Collection) -> tuple[dict[str, Any], Path] | None:
    """``holds.json`` and the eval folder of the first horizontal run with rendered holds (the
    chain renders only the shipped horizontal policy's), if any."""
    from .page import load_holds

    runs = collection.complete_runs
    for path in runs.loc[runs["scenario"] == "horizontal", "path"]:
        holds = load_holds(collection.root / path / "eval")
        if holds is not None:
            return holds, collection.root / path / "eval"
    return None


def results(collection: Collection, calibration: Mapping[str, Any] | None) -> dict[str, Any]:
    """``results.json["water"]``; ``{}`` when neither the runs nor the calibration have one."""
    calibration = calibration or {}
    out: dict[str, Any] = {
        "policies": records(policy_table(collection)),
        "policies_budget": budget(collection, collection.water["path"], ["water"]),
        "training": records(training_table(collection)),
        "cradle": records(cradle_table(collection)), "drag": records(drag_table(collection)),
        "scripted": {}, "height": dict(calibration.get("horizontal_height") or {}),
        "cradle_lift": dict(calibration.get("cradle_lift") or {})}
    by_mode = {"anchor": {"upright": calibration.get("results"),
                          "horizontal": calibration.get("horizontal")},
               **dict(calibration.get("water") or {})}
    for mode, scenarios in by_mode.items():
        for scenario, res in (scenarios or {}).items():
            for key, value in (res or {}).items():
                body, motion, policy = key.split("/")
                if policy == "scripted":
                    out["scripted"][f"{scenario}/{body}/{motion}/{mode}"] = {
                        "mean": value["linking_mean"], "min": value["linking_min"]}
    has_water = bool(calibration.get("water")) or any(
        r["trained_water"] != "anchor" or r["water"] != "anchor" for r in out["policies"])
    return out if has_water or out["cradle"] or out["drag"] else {}


def _policy(r: Mapping[str, Any], domain: bool = True) -> str:
    return (f"{r['experiment']} {r['scenario']} {r['obs']}" + (f" {r['domain']}" if domain
                                                                else "") + f" seed {r['seed']}")


def markdown_lines(res: Mapping[str, Any]) -> list[str]:
    """The water page's text (no data: how to make it)."""
    if not res:
        return ["No water-model results (`python -m wam.calibrate`, `python -m "
                "wam.evaluate ... protocols=[water]`).", ""]
    lines: list[str] = []
    scripted = res.get("scripted") or {}
    if scripted:
        modes = sorted({k.rsplit("/", 1)[1] for k in scripted})
        rows = []
        for key in dict.fromkeys(k.rsplit("/", 2)[0] for k in scripted):
            cells = []
            for m in modes:
                still, waves = scripted.get(f"{key}/still/{m}"), scripted.get(f"{key}/waves/{m}")
                cells += [num(still["mean"]) if still else "—",
                          f"{num(waves['mean'])} [{num(waves['min'])}]" if waves else "—"]
            rows.append([*key.split("/"), *cells])
        lines += ["Scripted reference holds (`python -m wam.calibrate`): final Γ, still body; "
                  "in waves mean [min] over 8 phases.", "",
                  *table(["scenario", "body", *(f"{m} {w}" for m in modes
                                                for w in ("still", "waves"))], rows)]
    height = res.get("height") or {}
    if height:
        offsets = list(next(iter(next(iter(height.values())).values())))
        lines += ["The scripted cradle's Γ_H on a still lying body placed higher (+) or lower "
                  "(−) than the height it was made for (m); the waves move the body ±0.125 m:",
                  "", *table(["water", "body", *offsets],
                             [[mode, body, *(num(row[o]) for o in offsets)]
                              for mode, bodies in height.items() for body, row in bodies.items()])]
    lifts = res.get("cradle_lift") or {}
    if lifts:
        heights = [k for k in next(iter(lifts.values())) if k != "arm_share_before"]
        lines += ["The scripted cradle lifting a person out of still buoyant water "
                  "(`python -m wam.calibrate`; the robot's torso rises by the height given): "
                  "the person's rise (m), the share of the weight the arms carry at the end "
                  "(floating in the cradle before the lift: the share in brackets) and the most "
                  "loaded arm actuator's share of its effort limit; * = held (rose ≥ 0.10 m "
                  "between the arms).", "",
                  *table(["body", *(f"torso +{h} m" for h in heights)],
                         [[body, *(f"{num(row[h]['rise'])}{'*' if row[h]['held'] else ''} m, "
                                   f"arms {num(100 * row[h]['arm_share'], 0)} % of the weight "
                                   f"({num(100 * row['arm_share_before'], 0)} %), effort "
                                   f"{num(100 * row[h]['torque_share'], 0)} %" for h in heights)]
                          for body, row in lifts.items()])]
    policies = pd.DataFrame(res.get("policies") or [])
    if not policies.empty:
        keys = ["experiment", "scenario", "obs", "domain", "seed", "trained_water", "condition"]
        rows = []
        for key, g in policies.groupby(keys, sort=False):
            label = dict(zip(keys, key, strict=True))
            by = {r.water: f"{num(r.success, 1)} % (Γ {num(r.final_linking)})"
                  for r in g.itertuples()}
            rows.append([_policy(label), label["trained_water"], label["condition"],
                         by.get("anchor", "—"), by.get("buoyant", "—")])
        lines += ["Trained policies in both water models (Table II conditions, "
                  f"{res.get('policies_budget', '?')} episodes, the same seeds; success %, mean "
                  "final Γ):", "",
                  *table(["policy", "trained with", "condition", "anchor", "buoyant"], rows)]
    cradle = [r for r in res.get("cradle") or [] if r]
    if cradle:
        lines += ["Cradle lift out of buoyant water (`python -m wam.transport ... task=cradle "
                  "water=buoyant`): the policy holds, the tether is released, the robot's "
                  "torso rises; held = the person rose ≥ 0.10 m and stayed between the arms. "
                  "Arm share = share of the weight the water no longer carries at the end; "
                  f"saturated = episodes with an arm actuator at ≥ {SATURATED:.0%} of its "
                  "effort limit.", "",
                  *table(["policy", "body", "holds", "Γ-success", "lifted", "rise (m) of robot's",
                          "arm share", "saturated"],
                         [[_policy(r, False), r["body"], r["n"], f"{num(r['gamma_success'], 1)} %",
                           f"{num(r['held'], 1)} %", f"{num(r['rise'])} of {num(r['robot_rise'])}",
                           f"{num(r['arm_share'], 1)} %", f"{num(r['saturated'], 1)} %"]
                          for r in cradle])]
    drag = pd.DataFrame(res.get("drag") or [])
    if not drag.empty:
        keys = ["experiment", "scenario", "obs", "seed", "body"]
        rows = []
        for key, g in drag.groupby(keys, sort=False):
            label = dict(zip(keys, key, strict=True))
            by = {str(r.water): f"{num(r.held, 1)} % held ({num(r.gamma_success, 1)} % "
                  f"Γ-success) of {r.n}" for r in g.itertuples()}
            rows.append([_policy(label, False), label["body"], by.get("anchor", "—"),
                         by.get("buoyant", "—")])
        lines += ["The drag (`python -m wam.transport ... task=drag [water=buoyant]`: hold, "
                  "release, slide the robot 1 m back) in both water models; held = the "
                  "person followed between the arms:", "",
                  *table(["policy", "body", "anchor", "buoyant"], rows)]
    return lines


def page(ctx: Context) -> Page:
    return Page("water", "The person in water: the anchor weld against buoyancy (beyond the "
                "paper)", markdown_lines(ctx.results.get("water") or {}))
