"""The person in water: the paper's anchor weld against buoyancy (``wam.sim.water``).

Read from the runs below a root (their ``config.yaml``, never their folder names) and from the
scene calibration (``calibration.json``):

- the scripted holds in both water models, and the scripted cradle's Γ_H against the lying
  body's height (why a fixed cradle cannot pass in ±12.5 cm waves);
- trained policies evaluated in the other water model (``eval/water.csv``, written by
  ``python -m wam.evaluate ... protocols=[water]``) beside their own (``eval/success.csv``);
- the horizontal policies trained with each water model (``summary.json``);
- the cradle lift out of buoyant water (``eval/transport.csv`` rows of ``task=cradle``);
- the drag in both water models (``eval/transport.csv`` rows of ``task=drag`` by ``water``;
  rows of files from before the column: the run's own water).
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import yaml
from matplotlib.figure import Figure

from . import fmt
from .page import Context, Page
from .tables import SUCCESS_THRESHOLD

SATURATED = 0.99
"""An arm actuator at this share of its effort limit or more counts as saturated."""


def _runs(root: Path) -> Iterator[tuple[Path, dict[str, Any]]]:
    """Complete runs at any depth below ``root`` and their saved configs."""
    for summary in sorted(Path(root).rglob("summary.json")):
        run = summary.parent
        if ".sweeps" in run.parts or not (run / "config.yaml").exists():
            continue
        yield run, yaml.safe_load((run / "config.yaml").read_text())


def _water(cfg: Mapping[str, Any]) -> str:
    """The water model a run trained with (runs made before ``env.water`` used the anchor)."""
    return str((cfg.get("env") or {}).get("water", "anchor"))


def _label(cfg: Mapping[str, Any]) -> dict[str, Any]:
    return {"experiment": cfg.get("experiment", ""), "scenario": cfg["scenario"]["name"],
            "obs": cfg["obs"]["name"], "domain": (cfg.get("domain") or {}).get("name", "paper"),
            "trained_water": _water(cfg), "seed": int(cfg["seed"])}


def policy_table(root: Path) -> pd.DataFrame:
    """Success (%) per run with a water evaluation × condition × water model: its own water's
    from ``success.csv``, the others' from ``water.csv`` (same seeds)."""
    rows = []
    for run, cfg in _runs(root):
        water_csv, success_csv = run / "eval" / "water.csv", run / "eval" / "success.csv"
        if not water_csv.exists():
            continue
        frames = [pd.read_csv(water_csv)]
        if success_csv.exists():
            frames.append(pd.read_csv(success_csv).assign(water=_water(cfg)))
        for (condition, water), g in pd.concat(frames).groupby(["condition", "water"],
                                                               sort=False):
            rows.append({**_label(cfg), "condition": condition, "water": water,
                         "success": 100.0 * g["success"].mean(),
                         "final_linking": float(g["final_linking"].mean()), "n": len(g)})
    return pd.DataFrame(rows)


def training_table(root: Path) -> pd.DataFrame:
    """The horizontal runs: water model, algorithm, budget and final success (%)."""
    rows = []
    for run, cfg in _runs(root):
        if cfg["scenario"]["name"] != "horizontal":
            continue
        summary = yaml.safe_load((run / "summary.json").read_text())
        rows.append({**_label(cfg), "algo": (cfg.get("algo") or {}).get("name", ""),
                     "episodes": int(summary["episodes"]),
                     "success": 100.0 * float(summary["success_rate"]),
                     "final_linking": float(summary["final_linking_mean"]),
                     "n": int(summary["final_eval_episodes"])})
    return pd.DataFrame(rows)


def _transports(root: Path) -> Iterator[tuple[dict[str, Any], pd.DataFrame]]:
    """The saved config and ``eval/transport.csv`` rows of every run below ``root`` that has
    one (with its ``task`` column)."""
    for run, cfg in _runs(root):
        csv = run / "eval" / "transport.csv"
        if csv.exists():
            frame = pd.read_csv(csv)
            if "task" in frame:
                yield cfg, frame


def cradle_table(root: Path) -> pd.DataFrame:
    """Per run × body of the cradle lift: holds, lifts held, rise, the arms' share of the
    weight and of their effort limits at the end of the lift."""
    rows = []
    for cfg, frame in _transports(root):
        if "arm_share" not in frame:
            continue
        for body, g in frame[frame["task"] == "cradle"].groupby("body", sort=False):
            rows.append({**_label(cfg), "body": body, "n": len(g),
                         "gamma_success": 100.0 * g["gamma_success"].mean(),
                         "held": 100.0 * g["held"].mean(),
                         "rise": float(g["humanoid_displacement"].mean()),
                         "robot_rise": float(g["robot_displacement"].mean()),
                         "arm_share": 100.0 * float(g["arm_share"].mean()),
                         "saturated": 100.0 * float((g["torque_share"] >= SATURATED).mean())})
    return pd.DataFrame(rows)


def drag_table(root: Path) -> pd.DataFrame:
    """Per run × body × water of the drag (``python -m wam.transport task=drag [water=...]``):
    episodes, Γ-success and held (%), only for runs dragged in more than one water model."""
    from wam.protocols.transport_protocol import fill_water

    rows = []
    for cfg, frame in _transports(root):
        drag = fill_water(frame[frame["task"] == "drag"], _water(cfg))
        if drag["water"].nunique() < 2:
            continue
        for (body, water), g in drag.groupby(["body", "water"], sort=False):
            rows.append({**_label(cfg), "body": body, "water": water, "n": len(g),
                         "gamma_success": 100.0 * g["gamma_success"].mean(),
                         "held": 100.0 * g["held"].mean()})
    return pd.DataFrame(rows)


SMOOTH = 10
"""Online evaluations (one episode each) averaged per point of the horizontal curves."""


def online_table(root: Path) -> pd.DataFrame:
    """The horizontal runs' online evaluations (``online_eval.csv``: the deterministic policy,
    one episode every ``train.eval_every`` episodes), smoothed over ``SMOOTH`` evaluations."""
    frames = []
    for run, cfg in _runs(root):
        csv = run / "online_eval.csv"
        if cfg["scenario"]["name"] != "horizontal" or not csv.exists():
            continue
        frame = pd.read_csv(csv)
        label = (f"{cfg.get('experiment', '')} ({_water(cfg)}, "
                 f"{(cfg.get('algo') or {}).get('name', '')}, seed {cfg['seed']})")
        frames.append(pd.DataFrame({
            "run": label, "episode": frame["episode"],
            "linking": frame["linking"].rolling(SMOOTH, min_periods=1).mean()}))
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(
        columns=["run", "episode", "linking"])


def online_figure(table: pd.DataFrame) -> Figure:
    """Fig. 6b for the horizontal runs: smoothed online Γ_H against the episode, one line per
    run (water model, algorithm), the success threshold dotted."""
    fig = Figure(figsize=(5.0, 3.0), layout="constrained")
    ax = fig.add_subplot()
    for run, g in table.groupby("run", sort=False):
        ax.plot(g["episode"].clip(lower=1), g["linking"], lw=1.0, label=str(run))
    ax.axhline(SUCCESS_THRESHOLD, color="0.4", ls=":", lw=0.8, label="Γ_ref")
    ax.set_xscale("log")
    ax.set_xlabel("Episode (log scale)")
    ax.set_ylabel(f"Γ_H after 10 steps (mean of {SMOOTH})")
    ax.set_title("Horizontal: online evaluation by water model")
    ax.legend(fontsize=6, loc="upper left")
    return fig


def horizontal_holds(root: Path) -> tuple[dict[str, Any], Path] | None:
    """``holds.json`` and the eval folder of the horizontal run with rendered holds (the chain
    renders only the shipped horizontal policy's), if any."""
    for run, cfg in _runs(root):
        holds = run / "eval" / "holds.json"
        if cfg["scenario"]["name"] == "horizontal" and holds.exists():
            return yaml.safe_load(holds.read_text()), run / "eval"
    return None


def _records(frame: pd.DataFrame) -> list[dict[str, Any]]:
    return [{k: (None if isinstance(v, float) and np.isnan(v) else
                 float(v) if isinstance(v, np.floating) else
                 int(v) if isinstance(v, np.integer) else v)
             for k, v in row.items()} for row in frame.to_dict("records")]


def results(root: Path, calibration: Mapping[str, Any] | None) -> dict[str, Any]:
    """Everything the water section shows, JSON-ready; ``{}`` when nothing below ``root`` nor
    the calibration has a water result."""
    calibration = calibration or {}
    out: dict[str, Any] = {
        "policies": _records(policy_table(root)),
        "training": _records(training_table(root)),
        "cradle": _records(cradle_table(root)),
        "drag": _records(drag_table(root)),
        "scripted": {},
        "height": dict(calibration.get("horizontal_height") or {}),
        "cradle_lift": dict(calibration.get("cradle_lift") or {}),
    }
    by_mode = {"anchor": {"upright": calibration.get("results"),
                          "horizontal": calibration.get("horizontal")},
               **dict(calibration.get("water") or {})}
    for mode, scenarios in by_mode.items():
        for scenario, table in (scenarios or {}).items():
            for key, value in (table or {}).items():
                body, motion, policy = key.split("/")
                if policy == "scripted":
                    out["scripted"][f"{scenario}/{body}/{motion}/{mode}"] = {
                        "mean": value["linking_mean"], "min": value["linking_min"]}
    has_water = bool(calibration.get("water")) or any(
        r["trained_water"] != "anchor" or r["water"] != "anchor" for r in out["policies"])
    return out if has_water or out["cradle"] or out["drag"] else {}


def _table(caption: str, header: list[str], rows: list[list[str]]) -> list[str]:
    """Markdown lines of a captioned table: the caption, a blank line, the header, the rows and
    a closing blank line."""
    return [caption, "", "| " + " | ".join(header) + " |", "|" + "---|" * len(header),
            *("| " + " | ".join(row) + " |" for row in rows), ""]


def page(ctx: Context) -> Page:
    """The water page (``markdown_lines`` of ``results.json["water"]``)."""
    return Page("water", "The person in water: the anchor weld against buoyancy (beyond the "
                "paper)", markdown_lines(ctx.results.get("water") or {}))


def markdown_lines(res: Mapping[str, Any]) -> list[str]:
    """The scripted holds, the lying body's height, the scripted cradle lift, trained policies
    in both water models, their cradle lift and drag (no data: how to make it)."""
    if not res:
        return ["No water-model results (`python -m wam.calibrate`, `python -m "
                "wam.evaluate ... protocols=[water]`).", ""]
    lines: list[str] = []
    scripted = res.get("scripted") or {}
    if scripted:
        modes = sorted({k.rsplit("/", 1)[1] for k in scripted})
        lines += ["Scripted reference holds (`python -m wam.calibrate`): final Γ, still body; "
                  "in waves mean [min] over 8 phases.", "",
                  "| scenario | body | " + " | ".join(f"{m} still | {m} waves" for m in modes)
                  + " |", "|---|---|" + "---|---|" * len(modes)]
        keys = dict.fromkeys(k.rsplit("/", 2)[0] for k in scripted)
        for key in keys:
            scenario, body = key.split("/")
            cells = []
            for m in modes:
                still, waves = scripted.get(f"{key}/still/{m}"), scripted.get(f"{key}/waves/{m}")
                cells.append(fmt.num(still["mean"]) if still else "—")
                cells.append(f"{fmt.num(waves['mean'])} [{fmt.num(waves['min'])}]"
                             if waves else "—")
            lines.append(f"| {scenario} | {body} | " + " | ".join(cells) + " |")
        lines.append("")
    height = res.get("height") or {}
    if height:
        offsets = list(next(iter(next(iter(height.values())).values())))
        lines += ["The scripted cradle's Γ_H on a still lying body placed higher (+) or lower "
                  "(−) than the height it was made for (m); the waves move the body ±0.125 m:",
                  "", "| water | body | " + " | ".join(offsets) + " |",
                  "|---|---|" + "---|" * len(offsets)]
        for mode, bodies in height.items():
            for body, row in bodies.items():
                lines.append(f"| {mode} | {body} | "
                             + " | ".join(fmt.num(row[o]) for o in offsets) + " |")
        lines.append("")
    lifts = res.get("cradle_lift") or {}
    if lifts:
        heights = [k for k in next(iter(lifts.values())) if k != "arm_share_before"]
        lines += ["The scripted cradle lifting a person out of still buoyant water "
                  "(`python -m wam.calibrate`; the robot's torso rises by the height given): "
                  "the person's rise (m), the share of the weight the arms carry at the end "
                  "(floating in the cradle before the lift: the share in brackets) and the most "
                  "loaded arm actuator's share of its effort limit; * = held (rose ≥ 0.10 m "
                  "between the arms).", "",
                  "| body | " + " | ".join(f"torso +{h} m" for h in heights) + " |",
                  "|---|" + "---|" * len(heights)]
        for body, row in lifts.items():
            cells = [f"{fmt.num(row[h]['rise'])}{'*' if row[h]['held'] else ''} m, arms "
                     f"{fmt.num(100 * row[h]['arm_share'], 0)} % of the weight "
                     f"({fmt.num(100 * row['arm_share_before'], 0)} %), effort "
                     f"{fmt.num(100 * row[h]['torque_share'], 0)} %" for h in heights]
            lines.append(f"| {body} | " + " | ".join(cells) + " |")
        lines.append("")
    policies = pd.DataFrame(res.get("policies") or [])
    if not policies.empty:
        columns = ["experiment", "scenario", "obs", "domain", "seed", "trained_water",
                   "condition"]
        rows = []
        for key, g in policies.groupby(columns, sort=False):
            label = dict(zip(columns, key, strict=True))
            by_water = {r.water: f"{fmt.num(r.success, 1)} % (Γ {fmt.num(r.final_linking)})"
                        for r in g.itertuples()}
            rows.append([f"{label['experiment']} {label['scenario']} {label['obs']} "
                         f"{label['domain']} seed {label['seed']}", str(label["trained_water"]),
                         str(label["condition"]), by_water.get("anchor", "—"),
                         by_water.get("buoyant", "—")])
        lines += _table("Trained policies in both water models (Table II conditions, 5 × 100 "
                        "episodes, the same seeds; success %, mean final Γ):",
                        ["policy", "trained with", "condition", "anchor", "buoyant"], rows)
    cradle = pd.DataFrame(res.get("cradle") or [])
    if not cradle.empty:
        lines += ["Cradle lift out of buoyant water (`python -m wam.transport ... task=cradle "
                  "water=buoyant`): the policy holds, the tether is released, the robot's "
                  "torso rises; held = the person rose ≥ 0.10 m and stayed between the arms. "
                  "Arm share = share of the weight the water no longer carries at the end; "
                  f"saturated = episodes with an arm actuator at ≥ {SATURATED:.0%} of its "
                  "effort limit.", "",
                  "| policy | body | holds | Γ-success | lifted | rise (m) of robot's | "
                  "arm share | saturated |", "|---|---|---|---|---|---|---|---|"]
        for r in cradle.itertuples():
            lines.append(f"| {r.experiment} {r.scenario} {r.obs} seed {r.seed} | {r.body} | "
                         f"{r.n} | {fmt.num(r.gamma_success, 1)} % | {fmt.num(r.held, 1)} % | "
                         f"{fmt.num(r.rise)} of {fmt.num(r.robot_rise)} | "
                         f"{fmt.num(r.arm_share, 1)} % | {fmt.num(r.saturated, 1)} % |")
        lines.append("")
    drag = pd.DataFrame(res.get("drag") or [])
    if not drag.empty:
        drag_rows: list[list[str]] = []
        drag_keys = ["experiment", "scenario", "obs", "seed", "body"]
        for key, g in drag.groupby(drag_keys, sort=False):
            label = dict(zip(drag_keys, key, strict=True))
            held_in = {str(r.water): f"{fmt.num(r.held, 1)} % held "
                       f"({fmt.num(r.gamma_success, 1)} % Γ-success) of {r.n}"
                       for r in g.itertuples()}
            drag_rows.append([f"{label['experiment']} {label['scenario']} {label['obs']} seed "
                         f"{label['seed']}", str(label["body"]), held_in.get("anchor", "—"),
                         held_in.get("buoyant", "—")])
        lines += _table("The drag (`python -m wam.transport ... task=drag [water=buoyant]`: hold, "
                        "release, slide the robot 1 m back) in both water models; held = the "
                        "person followed between the arms:",
                        ["policy", "body", "anchor", "buoyant"], drag_rows)
    return lines
