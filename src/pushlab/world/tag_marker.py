"""The camera's hardware in the scene: the fiducial tag pasted on the object's top face and the overhead camera.

`add_camera_and_tag(spec, config)` is a `World(decorate=...)` hook. Both are inert: the tag is a flat box geom
of no mass on the box body, in geom group 2 (the laser sees group 0 only) and colliding with nothing, so a
world with them moves exactly as one without. The tag (`pushlab.perception.tag`) lies unrotated at the
outline's area centroid, its first edge along the object's +x. The camera looks straight down from
`CAMERA_POS`, image right along world +x and up along +y, its vertical field of view `FOVY` degrees: the
table from x = -0.35 to 0.45 m and y = -0.30 to 0.30 m at the box's top.
"""

from __future__ import annotations

import mujoco

from pushlab.perception.camera import CAMERA_NAME
from pushlab.perception.tag import tag_side, tag_texture
from pushlab.world.scene import SceneConfig
from pushlab.world.video import MARKER_GROUP

CAMERA_POS = (0.05, 0.0, 1.0)  # m, world frame
FOVY = 36.0  # degrees
TAG_THICKNESS = 0.0005  # m, half the tag geom's height above the top face
TEXTURE_PIXELS = 256


def add_camera_and_tag(spec: mujoco.MjSpec, config: SceneConfig) -> None:
    """Paste the tag on the box's top face and add the overhead camera (module docstring)."""
    image = tag_texture(TEXTURE_PIXELS)
    texture = spec.add_texture(name="tag", type=mujoco.mjtTexture.mjTEXTURE_2D, width=image.shape[1],
                               height=image.shape[0], nchannel=3)
    texture.data = image.tobytes()
    material = spec.add_material(name="tag")
    material.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "tag"
    half = 0.5 * tag_side(config.footprint)
    cx, cy = (float(v) for v in config.footprint.centroid)
    geom = spec.body("box").add_geom(name="tag", type=mujoco.mjtGeom.mjGEOM_BOX, size=[half, half, TAG_THICKNESS],
                                     pos=[cx, cy, config.box_size[2] + TAG_THICKNESS], material="tag",
                                     group=MARKER_GROUP, mass=0.0)
    geom.contype, geom.conaffinity = 0, 0
    spec.worldbody.add_camera(name=CAMERA_NAME, pos=list(CAMERA_POS), xyaxes=[1, 0, 0, 0, 1, 0], fovy=FOVY)


def tag_top(config: SceneConfig) -> float:
    """The height (m) of the tag's face above the table."""
    return config.box_size[2] + 2 * TAG_THICKNESS
