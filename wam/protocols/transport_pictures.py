"""Pictures of a transport: rendered frames of chosen episodes and the displacement plot.

``FrameGrabber`` renders the scene from a fixed side camera at ``FRAME_TIMES`` after the
release (a callback of ``wam.sim.transport_moves``' moves). Which episodes are drawn is a
stated rule (``STRIP_RULE``, ``choose_strips``): the first held and the first not-held
transported episode of the protocol's episode list; ``write_strips`` puts each one's frames in
a row of one PNG (``<stem>_frames.png``) and records the rule and the choice beside it
(``<stem>_frames.json``, which the report's caption is made from). ``plot_traces`` plots robot
and humanoid displacement over time, first episode per body. Used by
``wam.protocols.transport_protocol``.
"""

from __future__ import annotations

import io
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from wam.files import atomic_write_bytes, atomic_write_json
from wam.sim.transport_moves import TransportTrace
from wam.sim.transport_scene import TransportScene

FRAME_TIMES = {"drag": (0.0, 1.0, 1.5, 2.0, 3.0, 4.0), "lift": (0.0, 0.5, 1.5, 2.0, 2.5, 3.5),
               "cradle": (0.0, 0.5, 1.5, 2.0, 2.5, 3.5)}
"""Seconds after the release at which frames are rendered (the lifts start 0.5 s after it)."""
FRAME_SIZE = (360, 480)
STRIP_RULE = ("the first held and the first not-held episode of the transport protocol's episode "
              "list (bodies in order, then episodes; holds that were transported)")
KINDS = ("held", "not held")
Frames = list[tuple[float, np.ndarray]]
"""Rendered frames of one transport: (seconds after the release, image)."""


def transported(row: Mapping[str, Any]) -> bool:
    """Whether a ``transport.csv`` row's hold was transported (an unstable one was not)."""
    value = row.get("robot_displacement")
    return value is not None and not (isinstance(value, float) and math.isnan(value))


def choose_strips(rows: Sequence[Mapping[str, Any]]) -> dict[str, Mapping[str, Any]]:
    """``STRIP_RULE``: ``{"held": row, "not held": row}`` of the transported ``rows`` (in
    the protocol's order), a kind missing when no episode is of it."""
    out: dict[str, Mapping[str, Any]] = {}
    for row in rows:
        if transported(row):
            out.setdefault(KINDS[0] if int(row["held"]) else KINDS[1], row)
    return {kind: out[kind] for kind in KINDS if kind in out}


def strip_why(kind: str, row: Mapping[str, Any], rows: Sequence[Mapping[str, Any]]) -> str:
    """The caption of a strip: which of the list it is and what it did."""
    n = sum(transported(r) for r in rows)
    count = sum(transported(r) and bool(int(r["held"])) == (kind == KINDS[0]) for r in rows)
    return (f"first {kind} ({count} of {n} {kind}): {row['body']} body, episode "
            f"{int(row['episode'])}, Γ {float(row['final_linking']):.2f}")


class StripPicker:
    """Keeps the frames of the first held and the first not-held episode offered."""

    def __init__(self) -> None:
        self.strips: dict[str, tuple[dict[str, Any], Frames]] = {}

    def wants(self) -> bool:
        """Whether a kind is still missing (so the next episode is worth rendering)."""
        return len(self.strips) < len(KINDS)

    def offer(self, row: dict[str, Any], frames: Frames) -> None:
        if frames and transported(row):
            self.strips.setdefault(KINDS[0] if row["held"] else KINDS[1], (row, frames))


class FrameGrabber:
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


def stitch_frames(strips: Sequence[tuple[str, Frames]], title: str, path: Path) -> None:
    """Each strip's frames side by side in a row headed by its label, in one PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cols = max(len(frames) for _, frames in strips)
    fig = plt.figure(figsize=(3.2 * cols, 2.6 * len(strips)), layout="constrained")
    for r, (sub, (label, frames)) in enumerate(zip(fig.subfigures(len(strips), 1, squeeze=False)
                                                   [:, 0], strips, strict=True)):
        axes = np.atleast_1d(sub.subplots(1, cols))
        for c, ax in enumerate(axes):
            ax.axis("off")
            if c < len(frames):
                t, image = frames[c]
                ax.imshow(image)
                ax.set_title(f"t = {t:.1f} s", fontsize=9)
        sub.suptitle(f"{title}: {label}" if r == 0 else label, fontsize=9)
    atomic_write_bytes(path, _png_bytes(fig))
    plt.close(fig)


def write_strips(strips: Mapping[str, tuple[Mapping[str, Any], Frames]],
                 rows: Sequence[Mapping[str, Any]], title: str, path: Path) -> None:
    """``path`` (``<stem>_frames.png``): the chosen episodes' frames, held first; beside it
    ``<stem>_frames.json``: the rule and, per strip, its kind, caption and episode."""
    chosen = [(kind, *strips[kind]) for kind in KINDS if kind in strips]
    if not chosen:
        return
    whys = [strip_why(kind, row, rows) for kind, row, _ in chosen]
    stitch_frames([(why, frames) for why, (_, _, frames) in zip(whys, chosen, strict=True)],
                  title, path)
    record = {"rule": STRIP_RULE, "title": title, "strips": [
        {"kind": kind, "why": why, "body": str(row["body"]), "episode": int(row["episode"]),
         "final_linking": float(row["final_linking"]), "held": int(row["held"])}
        for why, (kind, row, _) in zip(whys, chosen, strict=True)]}
    atomic_write_json(path.with_suffix(".json"), record)
