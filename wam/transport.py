"""``python -m wam.transport run_dir=... task=drag|lift``: does a trained hold carry the person?

For each body, the trained policy holds a bobbing (waves) humanoid deterministically for its
``max_steps`` steps, exactly as in ``wam.evaluate``; the final Γ_U and Γ-success (Γ > Γ_ref)
are recorded. Then the anchor weld is released and the robot transports the person
(``wam.sim.transport``): ``drag`` slides the robot 1 m backwards through the water, ``lift``
raises its torso 0.15 m with the person seated under normal gravity, carrying the share
``lift_self_support`` of its weight on its own legs (0 = a limp person of full weight). The
environment is an ordinary ``HoldingEnv`` whose scene is swapped for a ``TransportScene`` with
the same body, motion, controller and placement, so the hold is the one the policy was trained
on.

Writes ``<run_dir>/eval/transport.csv`` (rows of other tasks and of lifts at other
self-supports are kept), a plot of the displacements ``eval/<stem>.png`` and rendered frames of
the first episode ``eval/<stem>_frames.png``, where ``<stem>`` is ``transport_<task>`` for a
drag and a lift at the default self-support, ``transport_lift-full`` at full weight and
``transport_lift-ss<percent>`` otherwise (see ``output_stem``), and prints, per body, the
fraction of Γ-successful holds that also hold physically and the point-biserial correlation of
final Γ_U with holding. ``video=true`` also records the first body's first episode (hold,
release, transport) as ``eval/videos/<stem>.mp4`` and a looping ``.gif`` (``wam.video``).
"""

from __future__ import annotations

import io
import math
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import hydra
import numpy as np
import pandas as pd
from omegaconf import DictConfig

from wam.agents.rollout import deterministic_episode
from wam.cli import TransportConf, register_schemas, run_checked
from wam.envs.holding import HoldingEnv
from wam.files import atomic_write_bytes, atomic_write_text
from wam.sim.humanoid import PRESETS
from wam.sim.motion import MotionParams
from wam.sim.transport import (
    CSV_COLUMNS,
    LIFT_SELF_SUPPORT,
    LIFT_SQUEEZE,
    TASKS,
    TransportResult,
    TransportScene,
    TransportTrace,
    check_lift_shares,
    drag_result,
    lift,
    lift_result,
    release,
    retreat,
)

if TYPE_CHECKING:
    from sb3_contrib import RecurrentPPO

COLUMNS = CSV_COLUMNS  # the CSV written here; defined beside the transport tasks
LEGACY_COLUMNS = COLUMNS[:-1]
TRANSPORT_SEED = 5_000_000
FRAME_TIMES = {"drag": (0.0, 1.0, 1.5, 2.0, 3.0, 4.0), "lift": (0.0, 0.5, 1.5, 2.0, 2.5, 3.5)}
"""Seconds after the release at which frames are rendered (the lift starts 0.5 s after it)."""
FRAME_SIZE = (360, 480)

register_schemas()


class _FrameGrabber:
    """Renders the scene from a fixed side camera at the trace samples nearest ``times``."""

    def __init__(self, scene: TransportScene, times: tuple[float, ...], task: str) -> None:
        import mujoco

        self.renderer = mujoco.Renderer(scene.model, *FRAME_SIZE)
        self.camera = mujoco.MjvCamera()
        lookat = (scene.base_position() + scene.torso_position()) / 2
        if task == "drag":
            lookat[0] -= 0.5
        lookat[2] = 1.1
        self.camera.lookat[:] = lookat
        self.camera.distance = 3.4 if task == "drag" else 2.5
        self.camera.azimuth, self.camera.elevation = 90.0, -10.0
        self.times, self.t0 = list(times), scene.data.time
        self.frames: list[tuple[float, np.ndarray]] = []

    def __call__(self, scene: TransportScene) -> None:
        from wam.sim.render import render_frame

        t = scene.data.time - self.t0
        if self.times and t >= self.times[0] - 1e-9:
            self.times.pop(0)
            self.frames.append((t, render_frame(self.renderer, scene, False, self.camera)))

    def close(self) -> None:
        self.renderer.close()


def _hold(env: HoldingEnv, model: RecurrentPPO, seed: int) -> dict[str, Any]:
    """One deterministic holding episode; returns its final info."""
    return deterministic_episode(model, env, seed)[3]


def _transport(scene: TransportScene, task: str,
               callback: Callable[[TransportScene], None] | None = None,
               hold_keeping: bool = True, lift_squeeze: float = LIFT_SQUEEZE
               ) -> tuple[TransportTrace, TransportResult]:
    """Release the humanoid and run the task's transport; returns trace and score.
    ``hold_keeping`` holds the arms where they are at release (targets = measured angles)
    instead of keeping the policy's last targets, which usually lie inside the body; in a lift
    it keeps the share ``lift_squeeze`` of the hold's pressing."""
    if task == "drag":
        release(scene, freeze_arms=hold_keeping)
        trace = retreat(scene, callback=callback)
        return trace, drag_result(trace)
    release(scene, freeze_arms=hold_keeping, squeeze=lift_squeeze)
    trace = lift(scene, callback=callback)
    return trace, lift_result(trace)


def run_body(cfg: DictConfig, model: RecurrentPPO, body: str, task: str, episodes: int,
             lift_gravcomp: float, grab_frames: bool, hold_keeping: bool = True,
             lift_self_support: float = LIFT_SELF_SUPPORT, lift_squeeze: float = LIFT_SQUEEZE,
             video: Path | None = None
             ) -> tuple[list[dict[str, Any]], TransportTrace | None, list]:
    """Hold and transport ``episodes`` times with one body; returns the CSV rows, the first
    episode's trace and (when ``grab_frames``) its rendered frames. Episode ``k`` of a body
    has a fixed seed (by preset, not by position in the list), as in ``wam.evaluate``.
    ``video``: record the first episode (hold and transport) as ``<video>.mp4`` and ``.gif``."""
    from wam.agents.factory import env_kwargs
    from wam.envs.domain import Domain

    # the paper's test domain, whatever the policy was trained on (as wam.evaluate)
    kwargs = env_kwargs(cfg, body=body, motion=MotionParams(name="waves"), domain=Domain())
    env = HoldingEnv(**kwargs)
    env.scene = TransportScene.like(env.scene, task, lift_gravcomp, lift_self_support)
    scene = env.scene
    support = lift_self_support if task == "lift" else np.nan
    rows, first_trace, frames = [], None, []
    for k in range(episodes):
        seed = TRANSPORT_SEED + 1000 * list(PRESETS).index(body) + k
        recorder = None
        if video is not None and k == 0:
            from wam.video import EpisodeVideo

            recorder = EpisodeVideo(env, f"{task}, {body}", follow=True)
            info = recorder.run_episode(model, seed)[3]
        else:
            info = _hold(env, model, seed)
        row: dict[str, Any] = {"task": task, "body": body, "episode": k,
                               "final_linking": float(info["linking"]),
                               "gamma_success": int(bool(info["success"])),
                               "self_support": support}
        if info.get("unstable", False):
            row.update(robot_displacement=np.nan, humanoid_displacement=np.nan, ratio=np.nan,
                       held=0)
            rows.append(row)
            if recorder is not None and video is not None:
                recorder.finish(video)
            continue
        grabber = None
        if grab_frames and k == 0:
            try:
                grabber = _FrameGrabber(scene, FRAME_TIMES[task], task)
            except Exception as err:  # no OpenGL on this machine: keep the numbers
                print(f"warning: cannot render frames: {err}", file=sys.stderr)
        if recorder is not None:
            recorder.start_phase(task)
            with recorder.recording():
                trace, result = _transport(scene, task, grabber, hold_keeping, lift_squeeze)
            if video is not None:
                recorder.finish(video)
        else:
            trace, result = _transport(scene, task, grabber, hold_keeping, lift_squeeze)
        if grabber is not None:
            frames = grabber.frames
            grabber.close()
        if first_trace is None:
            first_trace = trace
        row.update(robot_displacement=result.robot_displacement,
                   humanoid_displacement=result.humanoid_displacement, ratio=result.ratio,
                   held=int(result.held))
        rows.append(row)
    env.close()
    return rows, first_trace, frames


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


def _png_bytes(fig: Any) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    return buf.getvalue()


def plot_traces(traces: dict[str, TransportTrace], task: str, path: Path) -> None:
    """Robot and humanoid displacement over time, first episode of each body."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    axis, sign = (0, -1.0) if task == "drag" else (2, 1.0)
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for i, (body, tr) in enumerate(traces.items()):
        color = f"C{i}"
        ax.plot(tr.t, sign * (tr.base[:, axis] - tr.base[0, axis]), color=color, ls="--",
                label=f"robot ({body})")
        ax.plot(tr.t, sign * (tr.torso[:, axis] - tr.torso[0, axis]), color=color,
                label=f"humanoid torso ({body})")
    ax.set_xlabel("time after release (s)")
    ax.set_ylabel("backward displacement (m)" if task == "drag" else "rise (m)")
    ax.set_title(f"transport: {task}, first episode per body")
    ax.legend(fontsize=7)
    fig.tight_layout()
    atomic_write_bytes(path, _png_bytes(fig))
    plt.close(fig)


def stitch_frames(frames: list[tuple[float, np.ndarray]], title: str, path: Path) -> None:
    """The rendered frames side by side, each labelled with its time, in one PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(frames), figsize=(3.2 * len(frames), 2.8))
    for ax, (t, image) in zip(np.atleast_1d(axes), frames, strict=True):
        ax.imshow(image)
        ax.set_title(f"t = {t:.1f} s", fontsize=9)
        ax.axis("off")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    atomic_write_bytes(path, _png_bytes(fig))
    plt.close(fig)


def output_stem(task: str, self_support: float = LIFT_SELF_SUPPORT) -> str:
    """Name stem of a run's plot and frames: ``transport_<task>`` for a drag and a lift at the
    default ``LIFT_SELF_SUPPORT``; a lift at another self-support gets ``-full`` (0, full weight)
    or ``-ss<percent>``, so that it does not replace the default lift's files."""
    if task != "lift" or math.isclose(self_support, LIFT_SELF_SUPPORT):
        return f"transport_{task}"
    if self_support == 0.0:
        return "transport_lift-full"
    return f"transport_lift-ss{100 * self_support:g}"


def _load_keys(frame: pd.DataFrame) -> list[tuple[str, float | None]]:
    """Per row, what a rerun replaces: the task and, for a lift, the self-support (rounded;
    None when not recorded, like NaN for drag, whose rows are keyed by the task alone)."""
    return [(str(task), None if task != "lift" or pd.isna(support)
             else round(float(support), 6))
            for task, support in zip(frame["task"], frame["self_support"], strict=True)]


def write_csv(path: Path, frame: pd.DataFrame) -> None:
    """Atomically write ``frame``, keeping the rows already in the file of other tasks and of
    lifts at other self-supports. Rows of a file without the ``self_support`` column are read
    with it empty; such lift rows, whose load is unknown, are replaced by any new lift rows."""
    if path.exists():
        old = pd.read_csv(path)
        if list(old.columns) in (list(COLUMNS), list(LEGACY_COLUMNS)):
            old = old.reindex(columns=list(COLUMNS))
            new = set(_load_keys(frame))
            lift = any(task == "lift" for task, _ in new)
            keep = [key not in new and not (lift and key == ("lift", None))
                    for key in _load_keys(old)]
            frame = pd.concat([old[np.array(keep, dtype=bool)], frame], ignore_index=True)
    atomic_write_text(path, frame.to_csv(index=False))


def transport_run(run_dir: Path, tcfg: DictConfig) -> pd.DataFrame:
    """Hold and transport with every body of ``tcfg.bodies``; write the outputs."""
    # Imported here (torch, stable-baselines3) so that bad arguments fail without the wait.
    from wam.evaluate import load_run

    cfg, model = load_run(run_dir)
    out = run_dir / "eval"
    out.mkdir(exist_ok=True)
    task = str(tcfg.task)
    rows: list[dict[str, Any]] = []
    traces: dict[str, TransportTrace] = {}
    stem = output_stem(task, float(tcfg.lift_self_support))
    for i, body in enumerate(body_list(tcfg)):
        body_rows, trace, frames = run_body(cfg, model, body, task, int(tcfg.episodes),
                                            float(tcfg.lift_gravcomp),
                                            bool(tcfg.frames) and i == 0,
                                            bool(tcfg.hold_keeping),
                                            float(tcfg.lift_self_support),
                                            float(tcfg.lift_squeeze),
                                            out / "videos" / stem
                                            if bool(tcfg.get("video", False)) and i == 0
                                            else None)
        rows += body_rows
        if trace is not None:
            traces[body] = trace
        if frames:
            held = "held" if body_rows[0]["held"] else "not held"
            load = (f", self-support {float(tcfg.lift_self_support):.0%}" if task == "lift"
                    else "")
            stitch_frames(frames, f"{task}, {body}, episode 0 (Γ_U = "
                          f"{body_rows[0]['final_linking']:.2f}, {held}{load})",
                          out / f"{stem}_frames.png")
    frame = pd.DataFrame(rows, columns=list(COLUMNS))
    write_csv(out / "transport.csv", frame)
    if traces:
        plot_traces(traces, task, out / f"{stem}.png")
    return frame


def body_list(tcfg: DictConfig) -> list[str]:
    """``tcfg.bodies`` as a list of names (``bodies=slim`` is accepted for ``[slim]``)."""
    bodies = tcfg.bodies
    return [str(bodies)] if isinstance(bodies, str) else [str(b) for b in bodies]


def _fail(message: str) -> None:
    print(f"error: {message}", file=sys.stderr)
    sys.exit(2)


@hydra.main(config_path="../conf", config_name="transport", version_base="1.3")
def main(tcfg: DictConfig) -> None:
    """Hydra entry point: check the options, then hold and transport for one run."""
    if tcfg.task not in TASKS:
        _fail(f"task={tcfg.task!r} is not known; allowed: {', '.join(TASKS)}")
    bad = [b for b in body_list(tcfg) if b not in PRESETS]
    if bad:
        _fail(f"bodies={bad[0]!r} is not a preset; allowed: {', '.join(PRESETS)}")
    if not (isinstance(tcfg.episodes, int) and tcfg.episodes >= 1):
        _fail(f"episodes={tcfg.episodes!r} must be an integer >= 1")
    try:
        check_lift_shares(float(tcfg.lift_gravcomp), float(tcfg.lift_self_support))
    except ValueError as err:
        _fail(str(err))
    if not isinstance(tcfg.get("video", False), bool):
        _fail(f"video={tcfg.video!r} is not allowed; allowed: true, false")
    if not 0.0 <= float(tcfg.lift_squeeze) <= 1.0:
        _fail(f"lift_squeeze={tcfg.lift_squeeze!r} out of range; allowed [0, 1]")
    run_dir = Path(str(tcfg.run_dir)) if tcfg.run_dir is not None else None
    if run_dir is None or not (run_dir / "final_model.zip").exists() \
            or not (run_dir / "config.yaml").exists():
        _fail(f"run_dir={tcfg.run_dir!r} is not a trained run (needs config.yaml and "
              f"final_model.zip); train first: python -m wam.run")
    assert run_dir is not None
    t0 = time.perf_counter()
    from wam.agents.storage import PolicyFileError

    try:
        frame = transport_run(run_dir, tcfg)
    except PolicyFileError as err:
        _fail(f"cannot load the policy: {err}")
    for line in summarize(frame):
        print(line)
    load = (f" (self-support {float(tcfg.lift_self_support):g}, gravcomp "
            f"{float(tcfg.lift_gravcomp):g}, squeeze {float(tcfg.lift_squeeze):g})"
            if tcfg.task == "lift" else "")
    print(f"transport {tcfg.task}{load}: {len(frame)} episodes in {time.perf_counter() - t0:.0f} s "
          f"-> {run_dir / 'eval' / 'transport.csv'}")


if __name__ == "__main__":
    run_checked(main, "transport", TransportConf)
