"""What a person sees of the MuJoCo world: the goal drawn on the table, light, a visible tip, the push
number over each video frame, and a top view of the table for the demo figure.

Everything added here is inert: the goal outline is a set of flat geoms in group 2 that collide with
nothing (contype = conaffinity = 0) and that the laser, which sees group 0 only, never hits; lights
and colours do not touch the physics. So a world with markers gives the same numbers as one without.
"""

from __future__ import annotations

import numpy as np

from pushlab.geometry import Polygon, Pose

MARKER_GROUP = 2  # rendered by default, not seen by the scanner (group 0)
MARKER_RGBA = [0.1, 0.75, 0.2, 1.0]  # the goal outline: green
TIP_RGBA = [0.95, 0.1, 0.1, 1.0]
LINE_WIDTH = 0.004  # m, the goal outline's stroke
TOP_VIEW = {"lookat": (0.10, 0.0, 0.0), "distance": 0.75}  # m: start, path and goal in one view


def add_markers(spec, shape: Polygon, goal: Pose) -> None:
    """Draw `shape`'s outline at `goal` (world frame) flat on the table, light the table evenly, and
    colour the kinematic tip (when the spec has one) so it stands out."""
    import mujoco

    corners = goal.to_world(shape.vertices)
    for i, (a, b) in enumerate(zip(corners, np.roll(corners, -1, axis=0), strict=True)):
        mid, delta = 0.5 * (a + b), b - a
        g = spec.worldbody.add_geom(name=f"goal_outline{i}", type=mujoco.mjtGeom.mjGEOM_BOX,
                                    size=[0.5 * float(np.hypot(*delta)) + LINE_WIDTH / 2, LINE_WIDTH / 2, 0.0005],
                                    pos=[float(mid[0]), float(mid[1]), 0.0006],
                                    quat=_yaw(np.arctan2(delta[1], delta[0])),
                                    rgba=MARKER_RGBA, group=MARKER_GROUP)
        g.contype, g.conaffinity = 0, 0
        g.castshadow = False
    # The scene's one spot light leaves the table's far side dark and washes out the box below it:
    # dim it and add an even, soft light from above.
    for light in spec.lights:
        light.diffuse, light.specular = [0.35, 0.35, 0.35], [0.1, 0.1, 0.1]
    spec.worldbody.add_light(type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL, pos=[0.0, 0.0, 1.5],
                             dir=[0.3, 0.4, -1.0], diffuse=[0.3, 0.3, 0.3], specular=[0.0, 0.0, 0.0],
                             castshadow=False)
    spec.visual.headlight.ambient = [0.2, 0.2, 0.2]
    spec.visual.headlight.diffuse = [0.15, 0.15, 0.15]
    spec.visual.headlight.specular = [0.0, 0.0, 0.0]  # no glare on the box's top face seen from above
    for name in ("tip_geom", "tip_rod"):
        geom = spec.geom(name)
        if geom is not None:
            geom.rgba = TIP_RGBA


def _yaw(angle: float) -> list[float]:
    return [float(np.cos(angle / 2)), 0.0, 0.0, float(np.sin(angle / 2))]


def with_caption(frame: np.ndarray, text: str) -> np.ndarray:
    """The frame (H, W, 3 uint8) with `text` in white on a dark band at its top left."""
    from PIL import Image, ImageDraw

    img = Image.fromarray(frame)
    draw = ImageDraw.Draw(img)
    left, top, right, bottom = draw.textbbox((6, 4), text)
    draw.rectangle((2, 2, right + 4, bottom + 3), fill=(0, 0, 0))
    draw.text((6, 4), text, fill=(255, 255, 255))
    return np.asarray(img)


def render_top(model, data, width: int = 480, height: int = 360) -> np.ndarray:
    """A top view of the table (H, W, 3 uint8; world x to the right, y up). Needs an offscreen GL
    backend (`pushlab.world.world.video_available`)."""
    import mujoco

    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.lookat[:] = TOP_VIEW["lookat"]
    cam.distance = TOP_VIEW["distance"]
    cam.elevation, cam.azimuth = -90.0, 90.0
    with mujoco.Renderer(model, height, width) as renderer:
        renderer.update_scene(data, camera=cam)
        return renderer.render().copy()
