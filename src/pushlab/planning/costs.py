"""Cost functions of thesis 4.3.2, on batches of poses (..., 3) against one goal pose.

`order`: the object's n-fold rotational symmetry (`pushlab.geometry.Polygon.symmetry_order`); angles are
compared modulo it, and not at all for a disc (`pushlab.geometry.angle_difference`).
"""

from __future__ import annotations

import numpy as np

from pushlab.errors import PushlabError
from pushlab.geometry import ANGLE_WEIGHT_M_PER_RAD, angle_difference

SAFE_BAND_HALF_WIDTH = 0.02  # m: the safety cost's band |y| <= 0.02 (4 cm wide, centred on the x axis)
COST_NAMES = ("distance", "safety")


def _squared_distance(poses, goal, order: int = 1):
    poses, goal = np.asarray(poses, float), np.asarray(goal, float)
    # Column by column: a planning step scores 10^4 poses, and whole-array temporaries cost more than the sums.
    dx = poses[..., 0] - goal[..., 0]
    dy = poses[..., 1] - goal[..., 1]
    da = angle_difference(poses[..., 2] - goal[..., 2], order) * ANGLE_WEIGHT_M_PER_RAD
    return dx * dx + dy * dy + da * da


def distance_cost(poses, goal, order: int = 1):
    """The pose distance (4.3.2): 1 cm of translation weighs as 5 degrees of rotation."""
    return np.sqrt(_squared_distance(poses, goal, order))


def safety_cost(poses, goal, order: int = 1):
    """Distance plus a unit penalty, inside the square root as printed, when |y| > 0.02 m.

    The printed formula's `q_x - g_y` and `|q_y - .02| > 0` are read as the
    distance to the goal and as the box centre leaving the band |y| <= 0.02 m.
    """
    outside = np.abs(np.asarray(poses, float)[..., 1]) > SAFE_BAND_HALF_WIDTH
    return np.sqrt(_squared_distance(poses, goal, order) + outside.astype(float))


def get_cost(name: str):
    """The cost function called `name`: "distance" or "safety"."""
    if name == "distance":
        return distance_cost
    if name == "safety":
        return safety_cost
    raise PushlabError(f"unknown cost {name!r}: allowed {', '.join(COST_NAMES)}")
