"""Episode videos (``wam.protocols.video``): frames sampled from the substeps, MP4 and GIF
written and read back, numbers unchanged by recording, the evaluate protocol and the transport
switch."""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest

pytest.importorskip("imageio_ffmpeg")

from wam.agents.manifest import resolve_policy  # noqa: E402
from wam.agents.rollout import deterministic_episode  # noqa: E402
from wam.config import load_run_config  # noqa: E402
from wam.envs.holding import HoldingEnv  # noqa: E402
from wam.protocols.video import (  # noqa: E402
    EpisodeVideo,
    TextDrawer,
    count_frames,
    video_protocol,
    write_gif,
    write_mp4,
)

REPO = Path(__file__).resolve().parents[1]
SHIPPED = resolve_policy("upright-paper-wl")


class ConstantPolicy:
    """A stand-in with ``RecurrentPPO.predict``'s call: the same action at every step."""

    def __init__(self, value: float) -> None:
        self.action = np.full(14, value, dtype=np.float32)

    def predict(self, obs: Any, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, None]:
        return self.action.copy(), None


def _frames(n: int, height: int = 48, width: int = 64) -> list[np.ndarray]:
    rng = np.random.default_rng(0)
    return [rng.integers(0, 255, (height, width, 3), dtype=np.uint8) for _ in range(n)]


def test_mp4_and_gif_frame_counts_read_back(tmp_path: Path) -> None:
    from PIL import Image

    write_mp4(_frames(12), tmp_path / "a.mp4", fps=15)
    assert count_frames(tmp_path / "a.mp4") == 12
    write_gif(_frames(5), tmp_path / "a.gif", fps=7.5)
    with Image.open(tmp_path / "a.gif") as gif:
        assert gif.n_frames == 5 and gif.info["loop"] == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.gif", "a.mp4"]


def test_text_is_drawn_in_the_top_band() -> None:
    frame = np.full((60, 120, 3), 100, dtype=np.uint8)
    TextDrawer().draw(frame, ["\u0393 +1.85", "step 3/10"])
    band = frame[:34]
    assert band.max() > 200  # white glyphs
    assert (band < 100).any()  # darkened background
    np.testing.assert_array_equal(frame[40:], 100)  # below the band: untouched
    drawer = TextDrawer()
    assert drawer.bitmap("step 10/10").shape[1] > drawer.bitmap("step 1").shape[1]


def test_episode_video_samples_substeps_at_the_frame_rate(tmp_path: Path) -> None:
    """Frames every 1/fps simulated seconds across the policy steps, the last frame's Γ is the
    episode's final Γ, and the recorded episode equals the unrecorded one exactly."""
    policy = ConstantPolicy(0.6)
    env = HoldingEnv(max_steps=2)
    reference = deterministic_episode(policy, env, seed=5)[3]
    reference_q = env.scene.arm_qpos()
    video = EpisodeVideo(env, "test", fps=10.0)
    _, _, _, info = video.run_episode(policy, seed=5)
    assert info["linking"] == reference["linking"]
    np.testing.assert_array_equal(env.scene.arm_qpos(), reference_q)
    written = video.finish(tmp_path / "ep", hold_end=0.5)
    times = np.array([r.time for r in video.records])
    assert times[0] == 0.0 and np.all(np.diff(times[:-1]) >= 0.1 - 1e-9)
    assert np.all(np.diff(times[:-1]) < 0.1 + 0.02 + 1e-9)  # one controller chunk of slack
    assert [r.step for r in video.records][0] == 1 and video.records[-1].step == 2
    assert video.records[-1].linking == info["linking"]
    assert written["frames"] == len(video.records) + 4 == count_frames(tmp_path / "ep.mp4")
    assert (tmp_path / "ep.gif").is_file()


def test_video_protocol_records_the_pictures_examples(tmp_path: Path) -> None:
    """The pictures' rule: the first condition's examples, the others' random placement."""
    cfg = load_run_config(SHIPPED / "config.yaml")
    conditions = {c: {"body": c, "max_steps": 1} for c in ("slim", "stout")}
    record = video_protocol(cfg, ConstantPolicy(-0.3), conditions, tmp_path, seed=7, episodes=2)
    assert "2 deterministic episodes (seeds 7–8)" in record["rule"]
    videos = record["videos"]
    assert [n for n in videos if not n.startswith("slim")] == ["stout"]
    entry = videos["slim"]
    assert entry["mp4"] == "videos/slim.mp4" and entry["gif"] == "videos/slim.gif"
    assert entry["why"].startswith("slim, random placement, seed 7: Γ ")
    assert count_frames(tmp_path / entry["mp4"]) == entry["frames"] > 1
    assert entry["final_linking"] == entry["linking"]


@pytest.mark.slow
def test_evaluate_video_protocol_cli(cli: Any, tmp_path: Path) -> None:
    run = tmp_path / "run"
    run.mkdir()
    for name in ("config.yaml", "final_model.zip", "summary.json"):
        shutil.copy(SHIPPED / name, run / name)
    proc = cli("evaluate", f"run_dir='{run}'", "protocols=[video]", timeout=600)
    assert proc.returncode == 0, proc.stderr
    videos = json.loads((run / "eval" / "videos.json").read_text())["videos"]
    assert {"floating", "slim", "standard", "stout"} <= set(videos)
    assert all(n in {"floating", "slim", "stout"} or n.startswith("standard") for n in videos)
    for entry in videos.values():
        assert count_frames(run / "eval" / entry["mp4"]) == entry["frames"]
        assert (run / "eval" / entry["gif"]).is_file()


@pytest.mark.slow
def test_transport_video_cli(tiny_run: Any, cli: Any, tmp_path: Path) -> None:
    run = tmp_path / "run"
    run.mkdir()
    for name in ("config.yaml", "final_model.zip", "summary.json"):
        shutil.copy(tiny_run.run_dir / name, run / name)
    proc = cli("transport", f"run_dir='{run}'", "task=drag", "episodes=1", "bodies=[standard]",
               "frames=false", "video=true", timeout=600)
    assert proc.returncode == 0, proc.stderr
    assert count_frames(run / "eval" / "videos" / "transport_drag.mp4") > 45  # > 3 s of drag
    assert (run / "eval" / "videos" / "transport_drag.gif").is_file()


def test_transport_bad_video_value_exits_2(cli: Any, tmp_path: Path) -> None:
    proc = cli("transport", f"run_dir='{tmp_path}'", "video=maybe", timeout=60)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: video=maybe"), proc.stderr
