"""Pictures of a transport: rendered frames of an episode and the displacement plot.

``FrameGrabber`` renders the scene from a fixed side camera at ``FRAME_TIMES`` after the
release (a callback of ``wam.sim.transport_moves``' moves); ``stitch_frames`` puts them side by
side in one PNG; ``plot_traces`` plots robot and humanoid displacement over time, first
episode per body. Used by ``wam.protocols.transport_protocol``.
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

import numpy as np

from wam.files import atomic_write_bytes
from wam.sim.transport_moves import TransportTrace
from wam.sim.transport_scene import TransportScene

FRAME_TIMES = {"drag": (0.0, 1.0, 1.5, 2.0, 3.0, 4.0), "lift": (0.0, 0.5, 1.5, 2.0, 2.5, 3.5),
               "cradle": (0.0, 0.5, 1.5, 2.0, 2.5, 3.5)}
"""Seconds after the release at which frames are rendered (the lifts start 0.5 s after it)."""
FRAME_SIZE = (360, 480)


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
