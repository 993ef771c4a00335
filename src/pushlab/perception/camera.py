"""The overhead camera: a frame rendered by MuJoCo from the scene's `overhead` camera, the tag found in it
(`pushlab.perception.tag`), and the object's pose from the tag's corners and the camera's calibration.

Geometry (world frame, m): the camera (its position, orientation and vertical field of view read from the compiled
model, as a calibrated camera's extrinsics and intrinsics) looks straight down. Each detected corner's pixel is
turned into a ray through the pinhole (focal length (H / 2) / tan(fovy / 2) px, principal point the image centre,
OpenCV's pixel coordinates at the pixels' centres; MuJoCo cameras look along their -z with y up) and met with the
plane of the tag, the object's top face (its known height). The tag's centre is the mean of the four points; its
heading the mean direction of its four edges (two along its x, two along its y turned by -90 deg). The tag sits
unrotated at the outline's area centroid, so the object's pose follows.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from pushlab.geometry import Polygon, Pose
from pushlab.perception.stream_sensors import CAMERA_RATE, RateSensor
from pushlab.perception.tag import detect

CAMERA_NAME = "overhead"
RESOLUTION = (480, 640)  # pixels, (height, width)


class OverheadCamera:
    """Renders and reads the overhead camera of a compiled model: `shape` the object's outline, `top` the tag
    plane's height (m); needs an offscreen GL backend (MUJOCO_GL=egl)."""

    def __init__(self, model: mujoco.MjModel, shape: Polygon, top: float, resolution=RESOLUTION):
        self.model, self.shape, self.top = model, shape, float(top)
        self.height, self.width = resolution
        self.camera = model.camera(CAMERA_NAME).id
        self.focal = 0.5 * self.height / math.tan(math.radians(float(model.cam_fovy[self.camera])) / 2)
        self._renderer = mujoco.Renderer(model, self.height, self.width)

    def render(self, data: mujoco.MjData) -> np.ndarray:
        """One frame (H, W, 3) uint8."""
        self._renderer.update_scene(data, camera=CAMERA_NAME)
        return self._renderer.render()

    def rays_to_plane(self, data: mujoco.MjData, pixels: np.ndarray) -> np.ndarray:
        """World points (N, 2) where the rays through pixels (N, 2; x right, y down) meet the tag plane."""
        pos = data.cam_xpos[self.camera]
        rot = data.cam_xmat[self.camera].reshape(3, 3)
        # OpenCV's pixel (i, j) is the centre of pixel i, which lies at i + 0.5 on the image plane.
        cam = np.column_stack([(pixels[:, 0] + 0.5 - 0.5 * self.width) / self.focal,
                               -(pixels[:, 1] + 0.5 - 0.5 * self.height) / self.focal, -np.ones(len(pixels))])
        rays = cam @ rot.T
        scale = (self.top - pos[2]) / rays[:, 2]
        return (pos[None, :] + scale[:, None] * rays)[:, :2]

    def pose_from_corners(self, data: mujoco.MjData, corners: np.ndarray) -> Pose:
        """The object's pose (world) from the tag's corners (4, 2) px."""
        p = self.rays_to_plane(data, corners)
        along = (p[1] - p[0]) + (p[2] - p[3])
        up = (p[0] - p[3]) + (p[1] - p[2])
        direction = along + np.array([up[1], -up[0]])
        theta = math.atan2(direction[1], direction[0])
        centre = p.mean(axis=0)
        origin = centre - Pose(0.0, 0.0, theta).rotation() @ self.shape.centroid
        return Pose(float(origin[0]), float(origin[1]), theta)

    def see(self, data: mujoco.MjData) -> Pose | None:
        """The pose seen in one frame, or None when the tag is not found."""
        frame = self.render(data)
        corners = detect(np.ascontiguousarray(frame.mean(axis=2).astype(np.uint8)))
        return None if corners is None else self.pose_from_corners(data, corners)

    def close(self) -> None:
        self._renderer.close()


class CameraSensor(RateSensor):
    """The overhead camera at `rate` Hz of simulated time, one frame of latency: `world.sim` is rendered."""

    def __init__(self, camera: OverheadCamera, rate: float = CAMERA_RATE, latency_frames: int = 1):
        super().__init__(rate, latency_frames)
        self.camera = camera

    def capture(self, world) -> Pose | None:
        return self.camera.see(world.sim.data)
