"""Planar geometry: poses, convex polygons, and the pose distance of thesis 4.3.2.

Frames: a `Pose` (x, y, theta) places the object frame in the world frame (m, rad).
Polygon vertices are counter-clockwise in the object frame (m).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from pushlab.errors import PushlabError

# 4.3.2: a rotation of 5 degrees counts as much as 1 cm of translation.
ANGLE_WEIGHT_M_PER_RAD = 0.01 * 180.0 / 5.0 / math.pi


def wrap_angle(angle):
    """Wrap an angle (rad, scalar or array) to [-pi, pi)."""
    return (np.asarray(angle) + np.pi) % (2.0 * np.pi) - np.pi


@dataclass(frozen=True)
class Pose:
    """Pose of the object frame in the world frame: x, y in m, theta in rad."""

    x: float
    y: float
    theta: float

    def __post_init__(self):
        if not all(math.isfinite(v) for v in (self.x, self.y, self.theta)):
            raise PushlabError(f"pose must be finite, got ({self.x}, {self.y}, {self.theta})")

    def as_array(self) -> np.ndarray:
        return np.array([self.x, self.y, self.theta], dtype=float)

    @classmethod
    def from_array(cls, values) -> Pose:
        x, y, theta = (float(v) for v in values)
        return cls(x, y, theta)

    def rotation(self) -> np.ndarray:
        c, s = math.cos(self.theta), math.sin(self.theta)
        return np.array([[c, -s], [s, c]])

    def to_world(self, points_object) -> np.ndarray:
        """Map points (..., 2) from the object frame to the world frame."""
        return np.asarray(points_object, float) @ self.rotation().T + [self.x, self.y]

    def to_object(self, points_world) -> np.ndarray:
        """Map points (..., 2) from the world frame to the object frame."""
        return (np.asarray(points_world, float) - [self.x, self.y]) @ self.rotation()


def pose_distance(a, b):
    """Distance of 4.3.2 between poses (x, y, theta) given as arrays (..., 3) or Poses.

    sqrt(dx^2 + dy^2 + (dtheta * 0.01 * 180 / 5 / pi)^2), dtheta wrapped to [-pi, pi].
    """
    a = a.as_array() if isinstance(a, Pose) else np.asarray(a, float)
    b = b.as_array() if isinstance(b, Pose) else np.asarray(b, float)
    d = a - b
    dtheta = wrap_angle(d[..., 2]) * ANGLE_WEIGHT_M_PER_RAD
    return np.sqrt(d[..., 0] ** 2 + d[..., 1] ** 2 + dtheta**2)


def _cross(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Counter-clockwise convex hull (Andrew's monotone chain), collinear points dropped."""
    pts = sorted(set(map(tuple, np.asarray(points, float))))
    if len(pts) < 3:
        raise PushlabError(f"a polygon needs at least 3 distinct vertices, got {len(pts)}")

    def half(seq):
        out: list = []
        for p in seq:
            while len(out) >= 2 and _cross(
                np.subtract(out[-1], out[-2]), np.subtract(p, out[-2])
            ) <= 0.0:
                out.pop()
            out.append(p)
        return out

    lower, upper = half(pts), half(reversed(pts))
    hull = np.array(lower[:-1] + upper[:-1])
    if len(hull) < 3:
        raise PushlabError("polygon vertices are collinear: the outline has no area")
    return hull


class Polygon:
    """A convex polygon in the object frame (m), vertices counter-clockwise; treat it as immutable
    (edges, normals, area and centroid are computed once).

    A non-convex or clockwise outline is replaced by its convex hull (a point
    pusher only ever meets the hull), with a warning when vertices are dropped.
    """

    def __init__(self, vertices, name: str = "polygon"):
        given = np.asarray(vertices, dtype=float)
        if given.ndim != 2 or given.shape[1] != 2 or not np.all(np.isfinite(given)):
            raise PushlabError(f"polygon vertices must be a finite (N, 2) array, got {given.shape}")
        hull = convex_hull(given)
        if len(hull) < len(_dedupe(given)):
            warnings.warn(
                f"{name}: outline is not convex; using its convex hull "
                f"({len(hull)} of {len(given)} vertices)",
                stacklevel=2,
            )
        # Keep the caller's starting vertex where it survived, so edge indices stay meaningful.
        start = _index_of_first(given, hull)
        self.vertices = np.roll(hull, -start, axis=0)
        self.name = name

    @classmethod
    def box(cls, width: float, length: float) -> Polygon:
        """Rectangle centred on the origin: `width` along the object's x, `length` along y."""
        if not (width > 0 and length > 0):
            raise PushlabError(f"box sides must be positive, got {width} x {length} m")
        w, l = width / 2.0, length / 2.0
        return cls([[-w, -l], [w, -l], [w, l], [-w, l]], name=f"box:{width}x{length}")

    def __len__(self) -> int:
        return len(self.vertices)

    def __repr__(self) -> str:
        return f"Polygon({self.name}, {len(self)} vertices)"

    @property
    def edge_starts(self) -> np.ndarray:
        return self.vertices

    @cached_property
    def edge_ends(self) -> np.ndarray:
        return np.roll(self.vertices, -1, axis=0)

    @cached_property
    def normals(self) -> np.ndarray:
        """Outward unit normals of the edges (edge i runs from vertex i to i+1)."""
        e = self.edge_ends - self.edge_starts
        n = np.stack([e[:, 1], -e[:, 0]], axis=1)
        return n / np.linalg.norm(n, axis=1, keepdims=True)

    @cached_property
    def area(self) -> float:
        v, w = self.edge_starts, self.edge_ends
        return 0.5 * float(np.sum(_cross(v, w)))

    @cached_property
    def centroid(self) -> np.ndarray:
        v, w = self.edge_starts, self.edge_ends
        c = _cross(v, w)
        return np.sum((v + w) * c[:, None], axis=0) / (3.0 * np.sum(c))

    @property
    def width(self) -> float:
        """Extent along the object's x axis (m)."""
        return float(np.ptp(self.vertices[:, 0]))

    @property
    def length(self) -> float:
        """Extent along the object's y axis (m)."""
        return float(np.ptp(self.vertices[:, 1]))

    def signed_distance(self, points) -> np.ndarray:
        """Signed distance (m) of object-frame points (..., 2) to the boundary; negative inside."""
        p = np.asarray(points, float)[..., None, :]
        a, b = self.edge_starts, self.edge_ends
        ab = b - a
        t = np.clip(np.sum((p - a) * ab, -1) / np.sum(ab * ab, -1), 0.0, 1.0)
        nearest = a + t[..., None] * ab
        dist = np.min(np.linalg.norm(p - nearest, axis=-1), axis=-1)
        inside = np.all(np.sum((p - a) * self.normals, -1) <= 0.0, axis=-1)
        return np.where(inside, -dist, dist)

    def contains(self, points) -> np.ndarray:
        return self.signed_distance(points) < 0.0

    def ray_exit(self, origin, direction) -> tuple[np.ndarray, int]:
        """Where a ray from a point inside leaves the polygon: (point, edge index)."""
        o = np.asarray(origin, float)
        d = np.asarray(direction, float)
        a, b = self.edge_starts, self.edge_ends
        best_t, best_edge = np.inf, -1
        for i in range(len(self)):
            hit = _ray_segment(o, d, a[i], b[i])
            if hit is not None and hit < best_t:
                best_t, best_edge = hit, i
        if best_edge < 0:
            raise PushlabError(f"ray from {o.tolist()} along {d.tolist()} does not leave {self.name}")
        return o + best_t * d, best_edge

    def segment_hits(self, p, q) -> list[tuple[float, int]]:
        """Crossings of segment p->q with the boundary: [(fraction along p->q, edge)], sorted."""
        p, q = np.asarray(p, float), np.asarray(q, float)
        hits = []
        for i in range(len(self)):
            t = _ray_segment(p, q - p, self.edge_starts[i], self.edge_ends[i])
            if t is not None and t <= 1.0:
                hits.append((t, i))
        return sorted(hits)

    def max_radius(self, about=(0.0, 0.0)) -> float:
        """Largest distance (m) from an object-frame point to the outline."""
        return float(np.max(np.linalg.norm(self.vertices - np.asarray(about, float), axis=1)))


def _ray_segment(o, d, a, b):
    """Ray parameter t >= 0 where o + t d crosses segment a-b, or None."""
    e = b - a
    denom = _cross(d, e)
    if abs(denom) < 1e-15:
        return None
    t = _cross(a - o, e) / denom
    u = _cross(a - o, d) / denom
    if t >= 0.0 and -1e-12 <= u <= 1.0 + 1e-12:
        return float(t)
    return None


def _dedupe(points: np.ndarray) -> np.ndarray:
    keep = [points[0]]
    for p in points[1:]:
        if np.linalg.norm(p - keep[-1]) > 1e-12:
            keep.append(p)
    if len(keep) > 1 and np.linalg.norm(keep[0] - keep[-1]) <= 1e-12:
        keep.pop()
    return np.array(keep)


def _index_of_first(given: np.ndarray, hull: np.ndarray) -> int:
    for p in given:
        match = np.where(np.all(np.abs(hull - p) < 1e-12, axis=1))[0]
        if len(match):
            return int(match[0])
    return 0


def parse_shape(text: str) -> Polygon:
    """Parse a shape argument: `box:WxL` (m), W along the object's x and L along its y."""
    kind, _, size = text.partition(":")
    if kind != "box":
        raise PushlabError(f"unknown shape {text!r}: expected box:WxL, for example box:0.10x0.15")
    try:
        width, length = (float(v) for v in size.lower().split("x"))
    except ValueError:
        raise PushlabError(f"malformed box size {size!r}: expected WxL in m, for example 0.10x0.15") from None
    return Polygon.box(width, length)
