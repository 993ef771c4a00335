"""Replay MIT push dataset pushes in the MuJoCo world (a third predictor beside the models).

The scene is the world's own (`scene.build_scene`): the object on planar joints, a uniform
grid of support spheres (uniform pressure), the kinematic `TipPusher`. Any outline of the
dataset: a box is one box geom, any other outline one convex mesh prism per piece of its
convex decomposition, as the world builds them.

Physics (the dataset's stainless-steel objects on ABS): pusher friction mu_p (the files'
0.25), support friction MU_S_STEEL_ABS (not in the files; quasi-statically it drops out,
it sets only how fast the box stops), mass from steel of STEEL_THICKNESS (m) over the outline's area. The scene's
object is BOX_HEIGHT tall so the tip, which pushes at `pusher.PUSH_HEIGHT` above the table,
meets its side; the height changes only the (irrelevant) inertia about x and y.

Each push: the box is reset at rest at the measured initial pose moved to the world origin
(the table is finite; the push is translated with it and the result translated back), the tip
descends BACK_OFF (m) behind the push start along the push line (a tip that starts touching
would meet the box on the way down) and strokes the push's length plus BACK_OFF at the
file's speed; the pose is read after the box settles. World frame, m, rad.
"""

from __future__ import annotations

import numpy as np

from pushlab.errors import PushlabError
from pushlab.geometry import Polygon, Pose
from pushlab.push import Push
from pushlab.world.materials import Material
from pushlab.world.pusher import TipPusher

MU_S_STEEL_ABS = 0.25
STEEL_DENSITY = 7900.0  # kg/m^3
STEEL_THICKNESS = 0.013  # m, assumed (not in the files)
BOX_HEIGHT = 0.04  # m
BACK_OFF = 0.003  # m
GRID_N = 8


def check_pushes(init_poses, starts, directions, distances):
    """The pushes as arrays (N, 3), (N, 2), (N,), (N,); PushlabError unless finite with distances >= 0 m."""
    init_poses = np.asarray(init_poses, float).reshape(-1, 3)
    n = len(init_poses)
    starts = np.asarray(starts, float).reshape(n, 2)
    directions = np.asarray(directions, float).reshape(n)
    distances = np.asarray(distances, float).reshape(n)
    if not (np.all(np.isfinite(init_poses)) and np.all(np.isfinite(starts)) and np.all(np.isfinite(directions))
            and np.all(np.isfinite(distances)) and np.all(distances >= 0)):
        raise PushlabError("engine replay: poses, starts, directions must be finite and distances >= 0 m")
    return init_poses, starts, directions, distances


def replay_at_origin(push_one, init_poses, starts, directions, distances, progress=None) -> np.ndarray:
    """Final poses (N, 3) of N pushes, each run by `push_one(theta0, start (2,), direction, length)` with the
    object at rest at (0, 0, theta0) and the tip starting BACK_OFF behind the push's start (translated with
    the object), stroking BACK_OFF plus the push's length; push_one returns the settled (x, y, theta), which
    is translated back. `progress`: optional callable run after each push. World frame, m, rad."""
    init_poses, starts, directions, distances = check_pushes(init_poses, starts, directions, distances)
    out = np.empty((len(init_poses), 3))
    for i, (x0, y0, th0) in enumerate(init_poses):
        u = np.array([np.cos(directions[i]), np.sin(directions[i])])
        x, y, th = push_one(float(th0), starts[i] - [x0, y0] - BACK_OFF * u, float(directions[i]),
                            float(distances[i] + BACK_OFF))
        out[i] = [x + x0, y + y0, th]
        if progress is not None:
            progress()
    return out


def steel_mass(shape: Polygon) -> float:
    """kg: a steel plate of STEEL_THICKNESS with the outline's area."""
    return STEEL_DENSITY * shape.area * STEEL_THICKNESS


def replay(outline, init_poses, starts, directions, distances, speed: float, mu_p: float = 0.25,
           tip_radius: float = 0.00475, mu_s: float = MU_S_STEEL_ABS, progress=None) -> np.ndarray:
    """Final poses (N, 3) (world frame, m, rad) of N pushes simulated in the MuJoCo world.

    outline: (V, 2) simple polygon, convex or not (object frame, m); init_poses (N, 3); starts (N, 2) tip
    centres clear of the outline; directions (N,) rad; distances (N,) m; speed (m/s); mu_p, mu_s
    friction coefficients; tip_radius (m). `progress`: optional callable run after each push.
    """
    from pushlab.world.world import World

    shape = Polygon(np.asarray(outline, float), name="replayed")
    pushes = check_pushes(init_poses, starts, directions, distances)
    mass = steel_mass(shape)
    material = Material("steel-on-abs", mass, float(mu_s), float(mu_p), "grid")
    world = World(material=material, perception="perfect", actuation_noise=False, tip_radius=tip_radius,
                  box_size=(shape.width, shape.length, BOX_HEIGHT), pusher="tip", grid_n=GRID_N, shape=shape,
                  mass=mass)
    # The stroke speed is read at each push; set it on the world's own tip (validated by a TipPusher).
    # (Passing a TipPusher instance is refused: the runtime Pusher check reads `contact_geoms` before bind.)
    world.pusher.speed = TipPusher(tip_radius, speed).speed

    def push_one(theta0, start, direction, length):
        final = world.rollout(Pose(0.0, 0.0, theta0), Push((float(start[0]), float(start[1])), direction, length))
        return final.x, final.y, final.theta

    return replay_at_origin(push_one, *pushes, progress=progress)
