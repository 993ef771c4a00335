"""Planar geometry: poses, simple polygons (convex or not), rotational symmetry, and the pose
distance of thesis 4.3.2.

Frames: a `Pose` (x, y, theta) places the object frame in the world frame (m, rad).
Polygon vertices are counter-clockwise in the object frame (m). Validity, containment,
distances, hulls and simplification come from shapely; the compiled kernels keep their
own inner loops over the same edge list.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import shapely

from pushlab.errors import PushlabError
from pushlab.limits import MAX_VERTICES, check_count, real_array

# 4.3.2: a rotation of 5 degrees counts as much as 1 cm of translation.
ANGLE_WEIGHT_M_PER_RAD = 0.01 * 180.0 / 5.0 / math.pi
# An outline that maps onto itself under a turn of 360/n degrees about its origin for some n >= DISC_ORDER
# has no observable heading (a disc): only its position counts.
DISC_ORDER = 16
MAX_SYMMETRY_ORDER = 128
SYMMETRY_TOLERANCE = 1e-3  # symmetric difference under this fraction of the area counts as the same outline
MIN_AREA = 1e-4  # m^2 (1 cm^2): smaller outlines are degenerate


def _wrap(angle, period):
    """angle (rad, scalar or array) less the whole periods that bring it into [-period/2, period/2) (to
    round-off); by floor, several times faster than numpy's float modulo."""
    angle = np.asarray(angle, float)
    return angle - period * np.floor(angle / period + 0.5)


def wrap_angle(angle):
    """Wrap an angle (rad, scalar or array) to [-pi, pi)."""
    return _wrap(angle, 2.0 * np.pi)


def angle_difference(dtheta, order: int = 1):
    """An angle difference (rad, scalar or array) modulo an n-fold symmetry (`order` n), wrapped to
    [-pi/n, pi/n); zero for a disc (n >= DISC_ORDER), whose heading is not observable."""
    order = int(order)
    if order >= DISC_ORDER:
        return np.zeros_like(np.asarray(dtheta, float))
    return _wrap(dtheta, 2.0 * np.pi / max(order, 1))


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


def to_object_frames(poses, points) -> np.ndarray:
    """World points (B, 2) each mapped into the object frame of its own pose (B, 3): m, the batched
    form of `Pose.to_object`."""
    poses, points = np.asarray(poses, float), np.asarray(points, float)
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    d = points - poses[:, :2]
    return np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]], axis=1)


def to_world_frames(poses, points) -> np.ndarray:
    """Object-frame points (B, 2), each in the frame of its own pose (B, 3), mapped to the world (m): the
    batched form of `Pose.to_world`, the inverse of `to_object_frames`."""
    poses, points = np.asarray(poses, float), np.asarray(points, float)
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    return poses[:, :2] + np.stack([c * points[:, 0] - s * points[:, 1], s * points[:, 0] + c * points[:, 1]], 1)


def pose_distance(a, b, order: int = 1):
    """Distance of 4.3.2 between poses (x, y, theta) given as arrays (..., 3) or Poses.

    sqrt(dx^2 + dy^2 + (dtheta * 0.01 * 180 / 5 / pi)^2), dtheta wrapped to [-pi, pi], or modulo the
    object's n-fold rotational symmetry (`order` n, see `Polygon.symmetry_order`; a disc: position only).
    """
    a = a.as_array() if isinstance(a, Pose) else np.asarray(a, float)
    b = b.as_array() if isinstance(b, Pose) else np.asarray(b, float)
    d = a - b
    dtheta = angle_difference(d[..., 2], order) * ANGLE_WEIGHT_M_PER_RAD
    return np.sqrt(d[..., 0] ** 2 + d[..., 1] ** 2 + dtheta**2)


def cross(a, b):
    """The z component of the cross product of 2-D vectors a and b (..., 2), broadcast: a_x b_y - a_y b_x."""
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def perpendicular(v) -> np.ndarray:
    """2-D vectors v (..., 2) turned by +90 deg: (-y, x)."""
    v = np.asarray(v)
    out = np.empty_like(v)
    out[..., 0], out[..., 1] = -v[..., 1], v[..., 0]
    return out


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Counter-clockwise convex hull (N, 2) of points (m), collinear points dropped (shapely)."""
    pts = np.asarray(points, float)
    hull = shapely.convex_hull(shapely.multipoints(pts))
    if not isinstance(hull, shapely.Polygon) or hull.area <= 0.0:
        raise PushlabError("polygon vertices are collinear: the outline has no area")
    return np.asarray(shapely.orient_polygons(hull).exterior.coords)[:-1]


class Polygon:
    """A simple polygon (convex or not) in the object frame (m), vertices counter-clockwise; treat it as
    immutable (edges, normals, area, centroid, hull and symmetry are computed once).

    A clockwise outline is reversed; a self-intersecting or degenerate one (fewer than 3 distinct
    vertices, an area under 1 cm^2) is refused with a PushlabError naming it.
    """

    def __init__(self, vertices, name: str = "polygon"):
        given = real_array(vertices, f"{name}: polygon vertices")
        if given.ndim != 2 or given.shape[1] != 2 or not np.all(np.isfinite(given)):
            raise PushlabError(f"{name}: polygon vertices must be a finite (N, 2) array, got shape {given.shape}")
        check_count(len(given), f"{name}: the number of vertices", 0, MAX_VERTICES)
        verts = _dedupe(given) if len(given) else given
        if len(verts) < 3:
            raise PushlabError(f"{name}: a polygon needs at least 3 distinct vertices, got {len(verts)}")
        poly = shapely.Polygon(verts)
        if max(poly.area, poly.convex_hull.area) < MIN_AREA:  # collinear or tiny (a bow tie has zero area)
            raise PushlabError(f"{name}: the outline is degenerate (area {poly.area:.2e} m^2, at least "
                               f"{MIN_AREA:g} m^2 allowed)")
        if not poly.is_valid:
            reason = shapely.is_valid_reason(poly)
            raise PushlabError(f"{name}: the outline is not a simple polygon ({reason}); give the vertices in order "
                               "around an outline that does not cross itself")
        if not shapely.is_ccw(poly.exterior):
            verts = np.roll(verts[::-1], 1, axis=0)  # counter-clockwise, same starting vertex
        self.vertices = verts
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

    @cached_property
    def shapely(self) -> shapely.Polygon:
        """The outline as a (prepared) shapely polygon, object frame (m)."""
        poly = shapely.Polygon(self.vertices)
        shapely.prepare(poly)
        return poly

    @cached_property
    def _boundary(self):
        ring = self.shapely.exterior
        shapely.prepare(ring)
        return ring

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
    def edge_lengths(self) -> np.ndarray:
        return np.linalg.norm(self.edge_ends - self.edge_starts, axis=1)

    @cached_property
    def area(self) -> float:
        v, w = self.edge_starts, self.edge_ends
        return 0.5 * float(np.sum(cross(v, w)))

    @cached_property
    def centroid(self) -> np.ndarray:
        """Area centroid (m, object frame): where the prior and the world put the centre of friction."""
        v, w = self.edge_starts, self.edge_ends
        c = cross(v, w)
        return np.sum((v + w) * c[:, None], axis=0) / (3.0 * np.sum(c))

    @cached_property
    def second_moments(self) -> np.ndarray:
        """Area moments about the centroid (m^4): [integral y^2 dA, integral x^2 dA, integral x y dA]."""
        v = self.vertices - self.centroid
        w = np.roll(v, -1, axis=0)
        c = cross(v, w)
        ixx = np.sum(c * (v[:, 1] ** 2 + v[:, 1] * w[:, 1] + w[:, 1] ** 2)) / 12.0
        iyy = np.sum(c * (v[:, 0] ** 2 + v[:, 0] * w[:, 0] + w[:, 0] ** 2)) / 12.0
        ixy = np.sum(c * (v[:, 0] * w[:, 1] + 2 * v[:, 0] * v[:, 1] + 2 * w[:, 0] * w[:, 1] + w[:, 0] * v[:, 1])) / 24
        return np.array([ixx, iyy, ixy])

    @property
    def width(self) -> float:
        """Extent along the object's x axis (m)."""
        return float(np.ptp(self.vertices[:, 0]))

    @property
    def length(self) -> float:
        """Extent along the object's y axis (m)."""
        return float(np.ptp(self.vertices[:, 1]))

    @cached_property
    def is_convex(self) -> bool:
        return bool(self.shapely.convex_hull.area <= self.area * (1.0 + 1e-9))

    @cached_property
    def hull(self) -> Polygon:
        """The convex hull as a Polygon (itself when convex)."""
        return self if self.is_convex else Polygon(convex_hull(self.vertices), name=f"hull of {self.name}")

    @cached_property
    def is_box(self) -> bool:
        """An axis-aligned rectangle centred on the origin (the thesis's box)."""
        half = np.abs(self.vertices).max(axis=0)
        return len(self) == 4 and bool(np.allclose(np.abs(self.vertices), half, atol=1e-9))

    def convex_parts(self, tolerance: float = 2e-4) -> list[np.ndarray]:
        """A decomposition into convex pieces (each (N, 2), counter-clockwise, object frame m) covering the
        outline to within `tolerance` (m; the outline is simplified by it first, so a densely sampled
        outline makes a few pieces quickly): the constrained Delaunay triangles (shapely) merged greedily
        while the union stays convex (Hertel-Mehlhorn). [vertices] when convex."""
        if self.is_convex:
            return [self.vertices.copy()]
        outline = shapely.simplify(self.shapely, tolerance, preserve_topology=True)
        parts = [t for t in shapely.get_parts(shapely.constrained_delaunay_triangles(outline)) if t.area > 0]
        merged = True
        while merged:
            merged = False
            for i in range(len(parts)):
                for j in range(i + 1, len(parts)):
                    shared = parts[i].boundary.intersection(parts[j].boundary).length
                    if shared <= 1e-12:
                        continue
                    union = shapely.union(parts[i], parts[j])
                    if isinstance(union, shapely.Polygon) and union.convex_hull.area <= union.area * (1 + 1e-9):
                        parts[i] = shapely.simplify(union, 0.0)
                        del parts[j]
                        merged = True
                        break
                if merged:
                    break
        return [np.asarray(shapely.orient_polygons(p).exterior.coords)[:-1] for p in parts]

    def simplified(self, tolerance: float) -> Polygon:
        """The outline with vertices dropped while it stays within `tolerance` (m) of this one
        (Douglas-Peucker, topology kept): fewer edges for the tracker's inner loop."""
        poly = shapely.simplify(self.shapely, tolerance, preserve_topology=True)
        return Polygon(np.asarray(poly.exterior.coords)[:-1], name=self.name)

    @cached_property
    def symmetry_order(self) -> int:
        """n of the outline's n-fold rotational symmetry about the object origin (1 for none): the largest n
        <= MAX_SYMMETRY_ORDER whose turn by 360/n degrees maps the outline onto itself (symmetric difference
        under SYMMETRY_TOLERANCE of the area). n >= DISC_ORDER is a disc (`angle_difference`)."""
        for n in range(MAX_SYMMETRY_ORDER, 1, -1):
            turned = shapely.affinity.rotate(self.shapely, 360.0 / n, origin=(0.0, 0.0))
            if shapely.symmetric_difference(self.shapely, turned).area < SYMMETRY_TOLERANCE * self.area:
                return n
        return 1

    def signed_distance(self, points) -> np.ndarray:
        """Signed distance (m) of object-frame points (..., 2) to the boundary; negative inside."""
        p = np.asarray(points, float)
        flat = p.reshape(-1, 2)
        dist = shapely.distance(self._boundary, shapely.points(flat))
        inside = shapely.contains_xy(self.shapely, flat[:, 0], flat[:, 1])
        return np.where(inside, -dist, dist).reshape(p.shape[:-1])

    def contains(self, points) -> np.ndarray:
        return self.signed_distance(points) < 0.0

    def ray_exit(self, origin, direction) -> tuple[np.ndarray, int]:
        """Where a ray from a point inside finally leaves the polygon: (point, edge index)."""
        o = np.asarray(origin, float)
        d = np.asarray(direction, float)
        a, b = self.edge_starts, self.edge_ends
        best_t, best_edge = -np.inf, -1
        for i in range(len(self)):
            hit = _ray_segment(o, d, a[i], b[i])
            if hit is not None and hit > best_t:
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
    denom = cross(d, e)
    if abs(denom) < 1e-15:
        return None
    t = cross(a - o, e) / denom
    u = cross(a - o, d) / denom
    if t >= 0.0 and -1e-12 <= u <= 1.0 + 1e-12:
        return float(t)
    return None


def _dedupe(points: np.ndarray) -> np.ndarray:
    """Consecutive repeated vertices (and a closing copy of the first) dropped."""
    keep = [points[0]]
    for p in points[1:]:
        if np.linalg.norm(p - keep[-1]) > 1e-12:
            keep.append(p)
    if len(keep) > 1 and np.linalg.norm(keep[0] - keep[-1]) <= 1e-12:
        keep.pop()
    return np.array(keep)
