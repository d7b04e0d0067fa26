"""Offscreen pictures of a scene from a fixed three-quarter view of the robot and the body."""

from __future__ import annotations

import mujoco
import numpy as np

from wam.sim.scene import Scene


def make_camera(scene: Scene, azimuth: float = 215.0, elevation: float = -30.0,
                distance: float = 2.1) -> mujoco.MjvCamera:
    """A free camera looking at the humanoid's shoulder centre from behind-left of the robot."""
    cam = mujoco.MjvCamera()
    cam.lookat[:] = scene.humanoid_pose()[0] - np.array([0.15, 0.0, 0.1])
    cam.distance, cam.azimuth, cam.elevation = distance, azimuth, elevation
    return cam


def render_frame(renderer: mujoco.Renderer, scene: Scene, show_curves: bool = True,
                 camera: mujoco.MjvCamera | None = None) -> np.ndarray:
    """RGB image ``(H, W, 3) uint8`` of the scene; curve sites shown when ``show_curves``."""
    option = mujoco.MjvOption()
    option.sitegroup[3] = int(show_curves)
    renderer.update_scene(scene.data, camera or make_camera(scene), option)
    return renderer.render().copy()
