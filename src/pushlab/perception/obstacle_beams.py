"""Keep the tracker off known obstacles: drop the scan beams that may have hit one.

A beam from the scanner at `origin` to its measured point (world frame, m) may have hit an obstacle when
its ray enters the obstacle's prism (footprint grown by `grow`, height by `grow`) before the measured
range plus `sigmas` standard deviations of the range noise: a beam that returned from the obstacle
measures about its entry range, so with 3 sigmas all but 0.1 % of obstacle returns are dropped, while a
beam that hit the object or the table well in front of an obstacle is kept. The beams dropped carry no
evidence either way; those kept are explained by the tracker's object-and-table model as before, so an
obstacle is never taken for the object (tests/perception/test_obstacle_beams.py).
"""

from __future__ import annotations

import math

import numpy as np

GROW = 0.005  # m: the prisms' growth, room for the beams' pointing jitter at the obstacle's edges
SIGMAS = 3.0


def obstacle_entry_range(origin, directions: np.ndarray, layout, grow: float = GROW) -> np.ndarray:
    """For rays from `origin` (3,) along unit `directions` (N, 3): the range (m) at which each first
    enters an obstacle's grown prism (`layout` a `pushlab.obstacles.Layout`), +inf when it enters none."""
    o = np.asarray(origin, float)
    u = np.asarray(directions, float).reshape(-1, 3)
    best = np.full(len(u), np.inf)
    for ob in layout.obstacles:
        h = ob.height + grow
        with np.errstate(divide="ignore", invalid="ignore"):
            tz = np.stack([(0.0 - o[2]) / u[:, 2], (h - o[2]) / u[:, 2]], axis=1)
        lo, hi = np.nanmin(tz, axis=1), np.nanmax(tz, axis=1)
        rel = o[:2] - np.asarray(ob.centre)
        if ob.kind == "box":
            c, s = math.cos(ob.angle), math.sin(ob.angle)
            ol = np.array([c * rel[0] + s * rel[1], -s * rel[0] + c * rel[1]])
            ul = np.stack([c * u[:, 0] + s * u[:, 1], -s * u[:, 0] + c * u[:, 1]], axis=1)
            for k, half in enumerate((ob.size[0] / 2 + grow, ob.size[1] / 2 + grow)):
                with np.errstate(divide="ignore", invalid="ignore"):
                    t1, t2 = (-half - ol[k]) / ul[:, k], (half - ol[k]) / ul[:, k]
                inside = np.abs(ol[k]) <= half  # a ray parallel to the slab: within it or never
                t1 = np.where(ul[:, k] == 0.0, np.where(inside, -np.inf, np.inf), t1)
                t2 = np.where(ul[:, k] == 0.0, np.where(inside, np.inf, -np.inf), t2)
                lo, hi = np.maximum(lo, np.minimum(t1, t2)), np.minimum(hi, np.maximum(t1, t2))
        else:
            r = ob.size[0] + grow
            a = u[:, 0] ** 2 + u[:, 1] ** 2
            b = 2.0 * (u[:, 0] * rel[0] + u[:, 1] * rel[1])
            disc = b * b - 4.0 * a * (rel @ rel - r * r)
            root = np.sqrt(np.maximum(disc, 0.0))
            with np.errstate(divide="ignore", invalid="ignore"):
                t1, t2 = (-b - root) / (2 * a), (-b + root) / (2 * a)
            miss = (disc < 0.0) | (a == 0.0)
            lo = np.where(miss, np.inf, np.maximum(lo, t1))
            hi = np.where(miss, -np.inf, np.minimum(hi, t2))
        enter = np.maximum(lo, 0.0)
        best = np.where((hi >= enter) & (enter < best), enter, best)
    return best


def drop_obstacle_beams(points: np.ndarray, origin, layout, range_noise: float,
                        grow: float = GROW, sigmas: float = SIGMAS) -> np.ndarray:
    """The scan points (N, 3; world, m) whose beams cannot have hit an obstacle (module docstring)."""
    pts = np.asarray(points, float).reshape(-1, 3)
    if not layout or not len(pts):
        return pts
    v = pts - np.asarray(origin, float)
    r = np.linalg.norm(v, axis=1)
    enter = obstacle_entry_range(origin, v / r[:, None], layout, grow)
    return pts[enter >= r + sigmas * max(float(range_noise), 0.005)]
