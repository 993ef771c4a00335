"""Replay MIT push dataset pushes in the MuJoCo world (a third predictor beside the models).

The scene is the world's own (`scene.build_scene`): the box on planar joints, a uniform
grid of support spheres (uniform pressure), the kinematic `TipPusher`. The world only
builds boxes, so only outlines that are an axis-aligned rectangle centred on the object
frame (rect1-3) are replayed; anything else raises PushlabError.

Physics (the dataset's stainless-steel objects on ABS): pusher friction mu_p (the files'
0.25), support friction MU_S_STEEL_ABS (not in the files; quasi-statically it drops out,
it sets only how fast the box stops), mass from steel of STEEL_THICKNESS (m). The scene's
box is BOX_HEIGHT tall so the tip, which pushes at `pusher.PUSH_HEIGHT` above the table,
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
from pushlab.geometry import Pose
from pushlab.push import Push
from pushlab.world.materials import Material
from pushlab.world.pusher import TipPusher

MU_S_STEEL_ABS = 0.25
STEEL_DENSITY = 7900.0  # kg/m^3
STEEL_THICKNESS = 0.013  # m, assumed (not in the files)
BOX_HEIGHT = 0.04  # m
BACK_OFF = 0.003  # m
GRID_N = 8


def box_size_of(outline: np.ndarray) -> tuple[float, float]:
    """(width along object x, length along object y) in m of a centred, axis-aligned rectangle outline."""
    v = np.asarray(outline, float)
    if v.ndim != 2 or v.shape != (4, 2):
        raise PushlabError("the MuJoCo world builds boxes only: the outline must be a rectangle of 4 vertices")
    hx, hy = np.abs(v[:, 0]).max(), np.abs(v[:, 1]).max()
    if not np.allclose(np.abs(v), [hx, hy], atol=1e-6) or not np.allclose(v.mean(axis=0), 0.0, atol=1e-6):
        raise PushlabError("the MuJoCo world builds boxes only: the outline must be an axis-aligned rectangle "
                           "centred on the object frame")
    return 2.0 * float(hx), 2.0 * float(hy)


def replay(outline, init_poses, starts, directions, distances, speed: float, mu_p: float = 0.25,
           tip_radius: float = 0.00475, mu_s: float = MU_S_STEEL_ABS, progress=None) -> np.ndarray:
    """Final poses (N, 3) (world frame, m, rad) of N pushes simulated in the MuJoCo world.

    outline: (4, 2) rectangle (object frame, m); init_poses (N, 3); starts (N, 2) tip centres
    clear of the outline; directions (N,) rad; distances (N,) m; speed (m/s); mu_p, mu_s
    friction coefficients; tip_radius (m). `progress`: optional callable run after each push.
    """
    from pushlab.world.world import World

    w, l = box_size_of(outline)
    init_poses = np.asarray(init_poses, float).reshape(-1, 3)
    n = len(init_poses)
    starts = np.asarray(starts, float).reshape(n, 2)
    directions = np.asarray(directions, float).reshape(n)
    distances = np.asarray(distances, float).reshape(n)
    if not (np.all(np.isfinite(init_poses)) and np.all(np.isfinite(starts)) and np.all(np.isfinite(directions))
            and np.all(np.isfinite(distances)) and np.all(distances >= 0)):
        raise PushlabError("MuJoCo replay: poses, starts, directions must be finite and distances >= 0 m")
    mass = STEEL_DENSITY * w * l * STEEL_THICKNESS
    material = Material("steel-on-abs", mass, float(mu_s), float(mu_p), "grid")
    world = World(material=material, perception="perfect", actuation_noise=False, tip_radius=tip_radius,
                  box_size=(w, l, BOX_HEIGHT), pusher="tip", grid_n=GRID_N)
    # The stroke speed is read at each push; set it on the world's own tip (validated by a TipPusher).
    # (Passing a TipPusher instance is refused: the runtime Pusher check reads `contact_geoms` before bind.)
    world.pusher.speed = TipPusher(tip_radius, speed).speed
    out = np.empty((n, 3))
    for i in range(n):
        x0, y0, th0 = init_poses[i]
        u = np.array([np.cos(directions[i]), np.sin(directions[i])])
        start = starts[i] - [x0, y0] - BACK_OFF * u
        final = world.rollout(Pose(0.0, 0.0, float(th0)),
                              Push((float(start[0]), float(start[1])), float(directions[i]),
                                   float(distances[i] + BACK_OFF)))
        out[i] = [final.x + x0, final.y + y0, final.theta]
        if progress is not None:
            progress()
    return out
