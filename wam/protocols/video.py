"""Videos of deterministic episodes: MP4 (H.264) and a small looping GIF.

Frames are sampled from the simulation itself, not once per policy step: ``EpisodeVideo``
wraps the scene's joint-controller substep callback (``JointController.on_substep``, which also
the transport phases call) and renders a frame whenever simulated time passes the next tick of
a fixed frame rate. Each frame carries the live Γ (the linking of the scenario's curves, as the
environment computes it, here at the sampled instant) and the policy step, drawn with
matplotlib's FreeType binding (no new dependency). Recording reads the simulation and never
writes to it, so an episode's numbers are the same with and without a video.

``python -m wam.evaluate "run_dir=..." "protocols=[video]"`` writes ``eval/videos/<name>``
``.mp4`` and ``.gif`` (episodes chosen by the pictures' rule) and ``eval/videos.json``;
``python -m wam.transport ... video=true`` records the first episode's hold and transport.
MP4 needs the ``video`` extra (imageio + imageio-ffmpeg, which ships its own ffmpeg); rendering
needs OpenGL offscreen (``MUJOCO_GL=egl``).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from wam.files import atomic_path

FPS = 15.0
"""Frames per simulated second of the MP4."""
SIZE = (240, 320)
"""Frame height and width (pixels)."""
HOLD_END = 1.0
"""Seconds the final frame is shown, so that a loop ends on the hold."""
GIF_EVERY = 2
"""The GIF keeps every ``GIF_EVERY``-th frame (half the frame rate: smaller files)."""
GIF_COLORS = 32
RECORDED = "; recorded: every condition's first random placement and the first condition's others"
"""What of the pictures' examples the video protocol records (``videos.json``'s rule)."""


@dataclass(frozen=True)
class FrameRecord:
    """What one frame shows: simulated time, the policy step and Γ at that instant."""

    time: float
    step: int
    linking: float


class TextDrawer:
    """Draws short lines of text on RGB frames (white on a dark band), DejaVu Sans via FreeType.

    Args:
        size: font size in pixels.
    """

    def __init__(self, size: float = 11.0) -> None:
        from matplotlib import font_manager, ft2font

        self.font = ft2font.FT2Font(font_manager.findfont("DejaVu Sans"))
        self.size = size
        self.line_height = int(round(size * 1.45))

    def bitmap(self, text: str) -> np.ndarray:
        """The text's coverage ``(h, w)`` in ``[0, 1]``."""
        self.font.clear()
        self.font.set_size(self.size, 72)
        self.font.set_text(text, 0.0)
        self.font.draw_glyphs_to_bitmap(antialiased=True)
        return np.asarray(self.font.get_image(), dtype=np.float32) / 255.0

    def draw(self, frame: np.ndarray, lines: list[str], x: int = 4, y: int = 3) -> np.ndarray:
        """``frame`` (``(H, W, 3) uint8``, modified in place) with ``lines`` at its top left."""
        height, width = frame.shape[:2]
        band = min(height, y + self.line_height * len(lines) + 2)
        frame[:band] = (frame[:band].astype(np.float32) * 0.45).astype(np.uint8)
        for i, line in enumerate(lines):
            alpha = self.bitmap(line)
            top = y + i * self.line_height
            h = max(0, min(alpha.shape[0], height - top))
            w = max(0, min(alpha.shape[1], width - x))
            a = alpha[:h, :w, None]
            region = frame[top:top + h, x:x + w].astype(np.float32)
            frame[top:top + h, x:x + w] = (region * (1 - a) + 255.0 * a).astype(np.uint8)
        return frame


class EpisodeVideo:
    """Records the scene of an env at ``fps`` frames per simulated second while it runs.

    While attached (``with video.recording():``), each controller substep checks the simulated
    time and renders a frame when the next tick is due, labelled with ``title``, Γ and the
    step (``step``, set by ``run_episode``; after ``start_phase`` the seconds since then).

    Args:
        env: a ``HoldingEnv`` (its current ``scene`` is recorded).
        title: first text line of every frame (e.g. the condition).
        fps: frames per simulated second.
        size: ``(height, width)`` of the frames.
        follow: keep the camera's look-at point over the humanoid (for transports, where the
            body moves away); otherwise the camera of ``wam.sim.render.make_camera`` at the
            episode's start, the view of the evaluation's pictures.
    """

    def __init__(self, env: Any, title: str, fps: float = FPS,
                 size: tuple[int, int] = SIZE, follow: bool = False) -> None:
        if not fps > 0:
            raise ValueError(f"fps={fps!r} must be > 0")
        self.env = env.unwrapped
        self.scene = self.env.scene
        self.title, self.fps, self.follow = title, float(fps), follow
        self.renderer = mujoco.Renderer(self.scene.model, *size)
        # No shadows: a third of the render time with software OpenGL, and flatter frames
        # compress better.
        self.renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = False
        self.text = TextDrawer()
        self.frames: list[np.ndarray] = []
        self.records: list[FrameRecord] = []
        self.step = 0
        self.phase: str | None = None
        self._phase_start = 0.0
        self._next = 0.0
        self._camera: mujoco.MjvCamera | None = None

    def _linking(self) -> float:
        return float(self.env.build(self.scene.robot_curves(), self.scene.humanoid_curves())
                     .linking)

    def _camera_now(self) -> mujoco.MjvCamera:
        from wam.sim.render import make_camera

        if self._camera is None:
            self._camera = make_camera(self.scene, distance=2.6 if self.follow else 2.1)
            self._offset = self._camera.lookat - self.scene.humanoid_pose()[0]
        if self.follow:
            self._camera.lookat[:2] = self.scene.humanoid_pose()[0][:2] + self._offset[:2]
        return self._camera

    def capture(self) -> None:
        """Render one frame of the current state with its labels."""
        from wam.sim.render import render_frame

        t = float(self.scene.data.time)
        linking = self._linking()
        frame = render_frame(self.renderer, self.scene, True, self._camera_now())
        when = (f"{self.phase} t+{t - self._phase_start:.1f} s" if self.phase is not None
                else f"step {self.step}/{self.env.max_steps}")
        self.text.draw(frame, [self.title, f"\u0393 {linking:+.2f}   {when}"])
        self.frames.append(frame)
        self.records.append(FrameRecord(t, self.step, linking))

    def _on_substep(self) -> None:
        if self.scene.data.time >= self._next - 1e-9:
            self.capture()
            self._next += 1.0 / self.fps

    @contextmanager
    def recording(self) -> Iterator[EpisodeVideo]:
        """Sample frames during the block (the substep callback is restored afterwards)."""
        controller = self.scene.controller
        original: Callable[[], None] = controller.on_substep

        def hooked() -> None:
            self._on_substep()
            original()

        self._next = float(self.scene.data.time)
        controller.on_substep = hooked
        try:
            yield self
        finally:
            controller.on_substep = original

    def run_episode(self, model: Any, seed: int, options: dict | None = None
                    ) -> tuple[dict, dict, dict, dict]:
        """One deterministic episode, recorded; what ``deterministic_episode`` returns."""
        obs, info = self.env.reset(seed=seed, options=options)
        first_obs, first_info = obs, info
        self._camera, self.step, self.phase = None, 0, None
        self._next = float(self.scene.data.time)
        state, start, done = None, np.ones(1, dtype=bool), False
        with self.recording():
            while not done:
                action, state = model.predict(obs, state=state, episode_start=start,
                                              deterministic=True)
                self.step += 1
                obs, _, terminated, truncated, info = self.env.step(action)
                start, done = np.zeros(1, dtype=bool), terminated or truncated
        return first_obs, first_info, obs, info

    def start_phase(self, name: str) -> None:
        """Label the following frames ``name t+<seconds since now>`` (e.g. the transport)."""
        self.phase, self._phase_start = name, float(self.scene.data.time)

    def finish(self, stem: Path, hold_end: float = HOLD_END) -> dict[str, Any]:
        """Add the final state for ``hold_end`` seconds, write ``<stem>.mp4`` and
        ``<stem>.gif`` and release the renderer; returns what was written."""
        self.capture()
        self.frames += [self.frames[-1]] * max(0, int(round(hold_end * self.fps)) - 1)
        mp4, gif = stem.with_suffix(".mp4"), stem.with_suffix(".gif")
        write_mp4(self.frames, mp4, self.fps)
        write_gif(self.frames[::GIF_EVERY], gif, self.fps / GIF_EVERY)
        self.renderer.close()
        return {"mp4": mp4.name, "gif": gif.name, "frames": len(self.frames), "fps": self.fps,
                "seconds": round(self.records[-1].time - self.records[0].time, 3),
                "final_linking": self.records[-1].linking}


def write_mp4(frames: list[np.ndarray], path: Path, fps: float = FPS) -> None:
    """Write ``frames`` (``(H, W, 3) uint8``, H and W even) as H.264 MP4, atomically."""
    try:
        import imageio_ffmpeg
    except ImportError:
        raise ImportError("MP4 videos need imageio-ffmpeg: pip install -e '.[video]'") from None
    height, width = frames[0].shape[:2]
    with atomic_path(path) as tmp:
        writer = imageio_ffmpeg.write_frames(
            str(tmp), (width, height), fps=fps, codec="libx264", pix_fmt_out="yuv420p",
            quality=None, macro_block_size=2,
            output_params=["-crf", "28", "-preset", "veryfast"])
        writer.send(None)
        for frame in frames:
            writer.send(np.ascontiguousarray(frame))
        writer.close()


def write_gif(frames: list[np.ndarray], path: Path, fps: float) -> None:
    """Write ``frames`` as a looping GIF with a ``GIF_COLORS``-colour palette, atomically."""
    from PIL import Image

    images = [Image.fromarray(f).quantize(GIF_COLORS, method=Image.Quantize.MEDIANCUT)
              for f in frames]
    with atomic_path(path) as tmp:
        images[0].save(tmp, format="GIF", save_all=True, append_images=images[1:],
                       duration=int(round(1000 / fps)), loop=0, optimize=True)


def count_frames(path: Path) -> int:
    """The number of frames of a video file (decoded by ffmpeg)."""
    import imageio_ffmpeg

    return int(imageio_ffmpeg.count_frames_and_secs(str(path))[0])


def video_protocol(cfg: Any, model: Any, conditions: Mapping[str, dict], out: Path,
                   seed: int | None = None, episodes: int | None = None) -> dict[str, Any]:
    """Recorded deterministic episodes chosen by the pictures' rule (``wam.protocols.pictures``
    ``examples``): every condition's first random placement (``out/videos/<condition>.mp4``
    and ``.gif``) and the first condition's other examples, its worst held and a failed one
    (``<condition>-<kind>``); returns the ``videos.json`` content: ``rule`` and ``videos``,
    per video its files (relative to ``out``), frames, Γ and ``why``.

    Args:
        cfg: the run's validated config.
        model: the policy (anything with ``RecurrentPPO.predict``'s call).
        conditions: condition name → ``HoldingEnv`` overrides (as ``wam.evaluate``'s).
        out: the run's ``eval/`` folder.
        seed: the first drawn episode's reset seed (``PICTURE_SEED``).
        episodes: episodes drawn per condition (``pictures.EPISODES``).
    """
    from wam.envs.holding import HoldingEnv
    from wam.protocols.common import PICTURE_SEED, env_kwargs
    from wam.protocols.pictures import EPISODES, examples, image_name, rule

    seed = PICTURE_SEED if seed is None else seed
    n = EPISODES if episodes is None else episodes
    videos: dict[str, Any] = {}
    for i, (condition, (_, picks)) in enumerate(examples(cfg, model, conditions, n,
                                                         seed).items()):
        env = HoldingEnv(**env_kwargs(cfg, **conditions[condition]))
        for example in picks if i == 0 else picks[:1]:
            name = image_name(condition, example)
            video = EpisodeVideo(env, f"{cfg.scenario.name}, {condition}")
            _, _, _, info = video.run_episode(model, example.episode.seed)
            written = video.finish(out / "videos" / name)
            videos[name] = {**written, "mp4": f"videos/{written['mp4']}",
                            "gif": f"videos/{written['gif']}", "linking": float(info["linking"]),
                            "why": f"{condition}, {example.why}"}
        env.close()
    return {"rule": rule(n, seed=seed) + RECORDED, "videos": videos}
