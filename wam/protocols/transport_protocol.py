"""The transport protocol: hold with a trained policy, release, transport, score, write.

For each body, the trained policy holds a bobbing (waves) humanoid deterministically for its
``max_steps`` steps in the paper's test domain, exactly as in ``wam.evaluate``; the final Γ_U
and Γ-success (Γ > Γ_ref) are recorded. Then the anchor weld is released and the robot
transports the person (``wam.sim.transport_moves``). The environment is an ordinary
``HoldingEnv`` built with a ``TransportScene`` (``TransportScene.factory``) of the same body,
motion, controller and placement, so the hold is the one the policy was trained on.

``transport_run`` writes ``<run_dir>/eval/transport.csv`` (columns ``CSV_COLUMNS``; rows of
other tasks and of lifts at other self-supports are kept), the displacement plot
``eval/<stem>.png`` and the frames of the first held and the first not-held episode
``eval/<stem>_frames.png`` with their record ``<stem>_frames.json`` (``wam.config.output_stem``;
the rule and the drawing are ``wam.protocols.transport_pictures``'). ``render_strips`` draws
them again for a run already transported, simulating only the chosen episodes.
The command line is ``python -m wam.transport`` (``wam/transport.py``); the scene and its
physics are ``wam.sim.transport_scene``.
"""

from __future__ import annotations

import dataclasses
import sys
from collections.abc import Callable, Collection
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from wam.config.evaluation import TransportSettings
from wam.files import atomic_write_text
from wam.protocols.transport_pictures import (
    FRAME_TIMES,
    FrameGrabber,
    StripPicker,
    choose_strips,
    plot_traces,
    write_strips,
)
from wam.sim.humanoid import PRESETS
from wam.sim.motion import MotionParams
from wam.sim.transport_moves import (
    TransportResult,
    TransportTrace,
    arm_load,
    cradle_result,
    drag_result,
    lift,
    lift_result,
    release,
    retreat,
)
from wam.sim.transport_scene import TransportScene

if TYPE_CHECKING:  # torch and the env: imported when a transport runs, not for the columns
    from omegaconf import DictConfig
    from sb3_contrib import RecurrentPPO

    from wam.envs.holding import HoldingEnv

CSV_COLUMNS = ("task", "body", "episode", "final_linking", "gamma_success", "robot_displacement",
               "humanoid_displacement", "ratio", "held", "self_support", "arm_share",
               "torque_share", "water")
"""Columns of a run's ``eval/transport.csv`` (written here, read by the report);
``self_support`` is the lift's ``lift_self_support`` (empty for drag), so rows of a lift say
what load the arms carried; ``arm_share`` and ``torque_share`` (cradle only, at the end of the
lift; ``wam.sim.transport_moves.arm_load``) are the share of the weight the water no longer
carries and the most loaded arm actuator's share of its effort limit; ``water`` is the water
model of the hold and the transport (``wam.sim.water``), so one run can be carried in both."""
LEGACY_COLUMNS = (CSV_COLUMNS[:-4], CSV_COLUMNS[:-3], CSV_COLUMNS[:-1])
"""The columns of ``transport.csv`` files written before ``self_support``, before the cradle's
columns, and before ``water`` were recorded."""
TRANSPORT_SEED = 5_000_000


def _hold(env: HoldingEnv, model: RecurrentPPO, seed: int) -> dict[str, Any]:
    """One deterministic holding episode; returns its final info."""
    from wam.agents.rollout import deterministic_episode

    return deterministic_episode(model, env, seed)[3]


def carry(scene: TransportScene, settings: TransportSettings,
          callback: Callable[[TransportScene], None] | None = None
          ) -> tuple[TransportTrace, TransportResult]:
    """Release the held humanoid and run the task's transport.

    Args:
        scene: the transport scene at the end of a hold.
        settings: the task; ``hold_keeping`` holds the arms where they are at release
            (targets = measured angles) instead of keeping the policy's last targets, which
            usually lie inside the body; in a lift the arms keep the share ``lift_squeeze`` of
            the hold's pressing.
        callback: called with the scene at every sample of the trace (e.g. to render frames).

    Returns:
        The transport's trace and its score.
    """
    if settings.task == "drag":
        release(scene, freeze_arms=settings.hold_keeping)
        trace = retreat(scene, callback=callback)
        return trace, drag_result(trace)
    release(scene, freeze_arms=settings.hold_keeping, squeeze=settings.lift_squeeze)
    trace = lift(scene, callback=callback)
    return trace, (cradle_result(trace) if settings.task == "cradle" else lift_result(trace))


def run_body(cfg: DictConfig, model: RecurrentPPO, body: str, settings: TransportSettings, *,
             picker: StripPicker | None = None, video: Path | None = None,
             only: Collection[int] | None = None
             ) -> tuple[list[dict[str, Any]], TransportTrace | None]:
    """Hold and transport ``settings.episodes`` times with one body.

    Episode ``k`` of a body has a fixed seed (by preset, not by position in the list), as in
    ``wam.evaluate``, and the paper's test domain whatever the policy was trained on.

    Args:
        cfg: the run's config (``config.yaml``).
        model: the run's policy.
        body: a preset name of ``PRESETS``.
        settings: task, episodes and release settings.
        picker: renders each episode's transport while it ``wants`` one and is ``offer``ed it.
        video: record the first episode (hold and transport) as ``<video>.mp4`` and ``.gif``.
        only: the episodes to run (default: all ``settings.episodes``); each is the same
            whichever others run, its seed being fixed.

    Returns:
        The CSV rows (``CSV_COLUMNS``) and the first transported episode's trace (None if every
        hold was unstable).
    """
    from wam.agents.factory import env_kwargs
    from wam.envs.domain import Domain
    from wam.envs.holding import HoldingEnv

    task = settings.task
    # the paper's test domain, whatever the policy was trained on (as wam.evaluate)
    kwargs = env_kwargs(cfg, body=body, motion=MotionParams(name="waves"), domain=Domain(),
                        water=settings.water or str(cfg.env.water))
    env = HoldingEnv(**kwargs, scene_factory=TransportScene.factory(
        task, settings.lift_gravcomp, settings.lift_self_support))
    scene = env.scene
    assert isinstance(scene, TransportScene)
    rows: list[dict[str, Any]] = []
    first_trace = None
    for k in range(settings.episodes):
        if only is not None and k not in only:
            continue
        seed = TRANSPORT_SEED + 1000 * list(PRESETS).index(body) + k
        recorder = None
        if video is not None and k == 0:
            from wam.protocols.video import EpisodeVideo

            recorder = EpisodeVideo(env, f"{task}, {body}", follow=True)
            info = recorder.run_episode(model, seed)[3]
        else:
            info = _hold(env, model, seed)
        row: dict[str, Any] = {"task": task, "body": body, "episode": k,
                               "final_linking": float(info["linking"]),
                               "gamma_success": int(bool(info["success"])),
                               "self_support": settings.self_support, "water": env.water}
        if info.get("unstable", False):
            row.update(robot_displacement=np.nan, humanoid_displacement=np.nan, ratio=np.nan,
                       held=0)
            rows.append(row)
            if recorder is not None and video is not None:
                recorder.finish(video)
            continue
        grabber = None
        if picker is not None and picker.wants():
            try:
                grabber = FrameGrabber(scene, FRAME_TIMES[task], task)
            except Exception as err:  # no OpenGL on this machine: keep the numbers
                print(f"warning: cannot render frames: {err}", file=sys.stderr)
                picker = None
        if recorder is not None:
            recorder.start_phase(task)
            with recorder.recording():
                trace, result = carry(scene, settings, grabber)
            if video is not None:
                recorder.finish(video)
        else:
            trace, result = carry(scene, settings, grabber)
        if first_trace is None:
            first_trace = trace
        arm_share, torque_share = arm_load(scene) if task == "cradle" else (np.nan, np.nan)
        row.update(robot_displacement=result.robot_displacement,
                   humanoid_displacement=result.humanoid_displacement, ratio=result.ratio,
                   held=int(result.held), arm_share=arm_share, torque_share=torque_share)
        rows.append(row)
        if grabber is not None and picker is not None:
            picker.offer(row, grabber.frames)
            grabber.close()
    env.close()
    return rows, first_trace


def summarize(frame: pd.DataFrame) -> list[str]:
    """One line per body: Γ-successful holds that also hold physically, and the
    point-biserial correlation of final Γ_U with physical holding ("n/a" if undefined)."""
    lines = []
    for body, group in frame.groupby("body", sort=False):
        good = group[group["gamma_success"] == 1]
        frac = (f"{int(good['held'].sum())}/{len(good)} = {good['held'].mean():.0%}"
                if len(good) else "n/a (no Γ-successful hold)")
        held = group["held"].to_numpy(dtype=float)
        linking = group["final_linking"].to_numpy(dtype=float)
        corr = float("nan")
        if 0 < held.sum() < len(held) and np.ptp(linking) > 0:
            corr = float(np.corrcoef(linking, held)[0, 1])
        corr_s = "n/a" if np.isnan(corr) else f"{corr:+.2f}"
        lines.append(f"{body}: Γ-success {int(group['gamma_success'].sum())}/{len(group)}, "
                     f"held {int(group['held'].sum())}/{len(group)}; Γ-successful holds that "
                     f"hold physically: {frac}; corr(Γ_U, held) = {corr_s}")
    return lines


def _load_keys(frame: pd.DataFrame) -> list[tuple[str, float | None, str]]:
    """Per row, what a rerun replaces: the task, the water and, for a lift, the self-support
    (rounded; None when not recorded, like NaN for drag, whose rows are keyed by the task and
    water alone)."""
    return [(str(task), None if task != "lift" or pd.isna(support)
             else round(float(support), 6), str(water))
            for task, support, water in zip(frame["task"], frame["self_support"],
                                            frame["water"], strict=True)]


def fill_water(frame: pd.DataFrame, run_water: str) -> pd.DataFrame:
    """``frame`` with the rows of a file from before the ``water`` column given their water:
    ``buoyant`` for ``cradle`` (which needs it), the run's own ``env.water`` otherwise (the
    only other water such files were written in).

    Args:
        frame: transport rows, with or without a ``water`` column.
        run_water: the run's ``env.water``.

    Returns:
        A copy with ``water`` filled in.
    """
    frame = frame.copy()
    water = (frame["water"] if "water" in frame else pd.Series(np.nan, index=frame.index)
             ).astype(object)
    missing = water.isna()
    cradle = frame["task"].astype(str) == "cradle"
    water[missing & cradle] = "buoyant"
    water[missing & ~cradle] = run_water
    frame["water"] = water.astype(str)
    return frame


def write_csv(path: Path, frame: pd.DataFrame, run_water: str = "anchor") -> None:
    """Atomically write ``frame``, keeping the rows already in the file of other tasks, other
    waters and of lifts at other self-supports. Rows of a file without the ``self_support``
    column are read with it empty; such lift rows, whose load is unknown, are replaced by any
    new lift rows. Rows of a file without ``water`` get it from ``fill_water(run_water)``."""
    if path.exists():
        old = pd.read_csv(path)
        if list(old.columns) in (list(CSV_COLUMNS), *(list(c) for c in LEGACY_COLUMNS)):
            old = fill_water(old.reindex(columns=list(CSV_COLUMNS)), run_water)
            new = set(_load_keys(frame))
            lift = any(key[0] == "lift" for key in new)
            keep = [key not in new and not (lift and key[:2] == ("lift", None))
                    for key in _load_keys(old)]
            frame = pd.concat([old[np.array(keep, dtype=bool)], frame], ignore_index=True)
    atomic_write_text(path, frame.to_csv(index=False))


def strip_title(settings: TransportSettings) -> str:
    """The frames' title: the task (and a lift's self-support)."""
    load = (f", self-support {settings.lift_self_support:.0%}" if settings.task == "lift"
            else "")
    return f"{settings.task}{load}"


def render_strips(run_dir: Path) -> list[str]:
    """Draw the frames of a run already transported again by the rule, for every task, water
    and self-support of its ``eval/transport.csv``, simulating only the chosen episodes
    (``choose_strips``); ``transport.csv`` is not written. The episodes are deterministic by
    seed; how far a re-simulated one's Γ is from its row is reported, and whether it ended
    held otherwise (the captions are the re-simulated episode's).

    Returns:
        One line per strip: the file and what it shows (or the mismatch).
    """
    from wam.agents.storage import load_run_policy

    cfg, model = load_run_policy(run_dir)
    out = run_dir / "eval"
    frame = fill_water(pd.read_csv(out / "transport.csv"), str(cfg.env.water))
    lines = []
    for (task, water, support), group in frame.groupby(
            [frame["task"], frame["water"], frame["self_support"].fillna(-1.0)], sort=False):
        settings = TransportSettings(
            task=str(task), episodes=int(group["episode"].max()) + 1,
            water=None if water == str(cfg.env.water) else str(water))
        if task == "lift":
            settings = dataclasses.replace(settings, lift_self_support=float(support))
        rows = group.to_dict("records")
        picker = StripPicker()
        for kind, row in choose_strips(rows).items():
            again = run_body(cfg, model, str(row["body"]), settings, picker=picker,
                             only={int(row["episode"])})[0][0]
            drift = float(again["final_linking"]) - float(row["final_linking"])
            lines.append(f"{settings.stem} {kind}: {row['body']} episode {row['episode']}, Γ "
                         f"{drift:+.1e} from its row" + ("" if int(again["held"]) == int(
                             row["held"]) else f", MISMATCH: held {again['held']} now"))
        write_strips(picker.strips, rows, strip_title(settings),
                     out / f"{settings.stem}_frames.png")
    return lines


def transport_run(run_dir: Path, settings: TransportSettings, bodies: list[str],
                  frames: bool = True, video: bool = False) -> pd.DataFrame:
    """Hold and transport with every body; write the outputs into ``<run_dir>/eval``.

    Args:
        run_dir: a trained run (``config.yaml``, ``final_model.zip``).
        settings: the task and its settings.
        bodies: preset names, in order.
        frames: render the first held and the first not-held episode into
            ``eval/<stem>_frames.png`` (``transport_pictures.STRIP_RULE``).
        video: record the first body's first episode into ``eval/videos/<stem>.mp4``.

    Returns:
        The new rows (``CSV_COLUMNS``); ``eval/transport.csv`` also keeps the old rows of
        other tasks and loads (``write_csv``).
    """
    # Imported here (torch, stable-baselines3) so that bad arguments fail without the wait.
    from wam.agents.storage import load_run_policy

    cfg, model = load_run_policy(run_dir)
    water = settings.water or str(cfg.env.water)
    if settings.task == "cradle" and water != "buoyant":
        given = (f"water={water} was given" if settings.water else
                 f"this run's is env.water={water}")
        raise ValueError(f"task=cradle lifts the person out of the water and needs buoyant "
                         f"water; {given} (use water=buoyant)")
    out = run_dir / "eval"
    out.mkdir(exist_ok=True)
    task = settings.task
    rows: list[dict[str, Any]] = []
    traces: dict[str, TransportTrace] = {}
    stem = settings.stem
    picker = StripPicker() if frames else None
    for i, body in enumerate(bodies):
        body_rows, trace = run_body(cfg, model, body, settings, picker=picker,
                                    video=out / "videos" / stem if video and i == 0 else None)
        rows += body_rows
        if trace is not None:
            traces[body] = trace
    if picker is not None:
        write_strips(picker.strips, rows, strip_title(settings), out / f"{stem}_frames.png")
    frame = pd.DataFrame(rows, columns=list(CSV_COLUMNS))
    write_csv(out / "transport.csv", frame, str(cfg.env.water))
    if traces:
        plot_traces(traces, task, out / f"{stem}.png")
    return frame
