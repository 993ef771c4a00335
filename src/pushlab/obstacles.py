"""Obstacles on the table: fixed boxes (walls are long thin boxes) and cylinders, a layout of them, and
batched clearance checks of object outlines and tip paths against them.

Frames and units: world frame, metres and radians (the `--obstacle` strings and the scene file give
degrees where they say so). An obstacle stands on the table from z = 0 to its `height`.

`--obstacle` strings: `box:CX,CY,W,L[,DEG]` (centre, the side along the box's own x, the side along its
y, its heading in degrees, default 0) and `cylinder:CX,CY,R`.

Scene file (`--scene FILE.json`), one JSON object:

    {"obstacles": [
        {"type": "box", "centre": [0.1, 0.0], "size": [0.02, 0.3], "angle_deg": 0, "height": 0.05},
        {"type": "cylinder", "centre": [0.12, 0.0], "radius": 0.025},
        {"type": "wall", "from": [0.0, -0.1], "to": [0.3, -0.1], "thickness": 0.02}
    ]}

`height` (m) is optional everywhere (default DEFAULT_HEIGHT, lower than the object so the scanner sees
over it); `angle_deg` is optional for a box; a wall is the box whose centre line runs from `from` to
`to` (its length) with the given `thickness` (default WALL_THICKNESS). Unknown keys are refused.

Clearance (`Layout.outline_clearance`, `Layout.path_clearance`): the smallest distance (m) from a
polygon at each of N poses, or from a swept disc (a capsule), to any obstacle, 0 where they overlap;
computed in closed form (segment-segment distances, containment by the crossing number, point to
polygon for cylinders) so thousands of states cost one numpy pass. tests/test_obstacles.py checks
them against shapely on random outlines.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import shapely

from pushlab.errors import PushlabError
from pushlab.geometry import Polygon, cross

DEFAULT_HEIGHT = 0.05  # m: below the object's 7 cm, so the scanner sees the object over an obstacle
WALL_THICKNESS = 0.02  # m
TABLE_BOUNDS = ((-0.5, 0.7), (-0.6, 0.6))  # m, world x and y of the table top (pushlab.world.scene's slab)
KINDS = ("box", "cylinder")
_FORMS = "box:CX,CY,W,L[,DEG] or cylinder:CX,CY,R (m, degrees)"


@dataclass(frozen=True)
class Obstacle:
    """A fixed obstacle: kind "box" (size = (side along its x, side along its y)) or "cylinder"
    (size = (radius,)); centre (m, world), angle (rad, a box's heading), height (m)."""

    kind: str
    centre: tuple[float, float]
    size: tuple[float, ...]
    angle: float = 0.0
    height: float = DEFAULT_HEIGHT

    def __post_init__(self):
        if self.kind not in KINDS:
            raise PushlabError(f"unknown obstacle type {self.kind!r}: allowed box, cylinder, wall")
        values = [*self.centre, *self.size, self.angle, self.height]
        if not all(math.isfinite(v) for v in values):
            raise PushlabError(f"obstacle {self.describe()} has a non-finite number")
        if len(self.size) != (2 if self.kind == "box" else 1) or not all(0.002 <= s <= 1.2 for s in self.size):
            raise PushlabError(f"obstacle {self.describe()}: sizes must be in [0.002, 1.2] m")
        if not 0.005 <= self.height <= 0.5:
            raise PushlabError(f"obstacle {self.describe()}: height must be in [0.005, 0.5] m, got {self.height}")

    def describe(self) -> str:
        """The obstacle as its `--obstacle` string (m, degrees)."""
        nums = [*self.centre, *self.size] + ([math.degrees(self.angle)] if self.kind == "box" and self.angle else [])
        return f"{self.kind}:" + ",".join(f"{v:g}" for v in nums)

    def corners(self) -> np.ndarray:
        """A box's corners (4, 2), world frame, counter-clockwise."""
        hx, hy = self.size[0] / 2, self.size[1] / 2
        local = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
        c, s = math.cos(self.angle), math.sin(self.angle)
        return local @ np.array([[c, s], [-s, c]]) + np.asarray(self.centre)

    def footprint(self) -> shapely.Geometry:
        """The footprint as a shapely polygon (a cylinder's to 0.1 % of its radius), for drawing and checks."""
        if self.kind == "box":
            return shapely.Polygon(self.corners())
        return shapely.Point(self.centre).buffer(self.size[0], quad_segs=32)

    def to_dict(self) -> dict:
        d = {"type": self.kind, "centre": list(self.centre), "height": self.height}
        if self.kind == "box":
            d.update(size=list(self.size), angle_deg=math.degrees(self.angle))
        else:
            d["radius"] = self.size[0]
        return d


def wall(start, end, thickness: float = WALL_THICKNESS, height: float = DEFAULT_HEIGHT) -> Obstacle:
    """A wall: the box whose centre line runs from `start` to `end` (world, m), `thickness` m thick."""
    a, b = np.asarray(start, float), np.asarray(end, float)
    length = float(np.hypot(*(b - a)))
    if length < 0.002:
        raise PushlabError(f"wall from {a.tolist()} to {b.tolist()} has no length")
    centre = (a + b) / 2
    return Obstacle("box", (float(centre[0]), float(centre[1])), (length, float(thickness)),
                    math.atan2(b[1] - a[1], b[0] - a[0]), float(height))


def parse_obstacle(text: str) -> Obstacle:
    """An `--obstacle` string (module docstring) as an Obstacle; one-line PushlabError when malformed."""
    kind, _, rest = text.partition(":")
    try:
        nums = [float(v) for v in rest.split(",")]
    except ValueError:
        raise PushlabError(f"malformed --obstacle {text!r}: expected {_FORMS}") from None
    if kind == "box" and len(nums) in (4, 5):
        return Obstacle("box", (nums[0], nums[1]), (nums[2], nums[3]), math.radians(nums[4]) if len(nums) == 5 else 0.0)
    if kind == "cylinder" and len(nums) == 3:
        return Obstacle("cylinder", (nums[0], nums[1]), (nums[2],))
    raise PushlabError(f"malformed --obstacle {text!r}: expected {_FORMS}")


_KEYS = {"box": {"type", "centre", "size", "angle_deg", "height"}, "cylinder": {"type", "centre", "radius", "height"},
         "wall": {"type", "from", "to", "thickness", "height"}}


def obstacle_from_dict(d: dict) -> Obstacle:
    """One scene-file entry (module docstring) as an Obstacle; PushlabError naming what is wrong."""
    if not isinstance(d, dict) or d.get("type") not in _KEYS:
        raise PushlabError(f"scene obstacle {d!r}: needs \"type\" box, cylinder or wall")
    extra = set(d) - _KEYS[d["type"]]
    if extra:
        raise PushlabError(f"scene obstacle {d!r}: unknown keys {sorted(extra)}; allowed {sorted(_KEYS[d['type']])}")
    try:
        height = float(d.get("height", DEFAULT_HEIGHT))
        if d["type"] == "wall":
            return wall(_pair(d["from"]), _pair(d["to"]), float(d.get("thickness", WALL_THICKNESS)), height)
        if d["type"] == "box":
            return Obstacle("box", _pair(d["centre"]), _pair(d["size"]), math.radians(float(d.get("angle_deg", 0.0))),
                            height)
        return Obstacle("cylinder", _pair(d["centre"]), (float(d["radius"]),), 0.0, height)
    except (KeyError, TypeError, ValueError) as exc:
        raise PushlabError(f"scene obstacle {d!r}: missing or malformed {exc}") from None


def _pair(v) -> tuple[float, float]:
    x, y = v
    return float(x), float(y)


PUSH_OUT_DIRECTIONS = 32  # Layout.moved_clear's search: directions, step (m), reach (m)
PUSH_OUT_STEP = 0.001
PUSH_OUT_REACH = 0.1


class Layout:
    """The obstacles on the table (a tuple of `Obstacle`), and clearance checks against all of them."""

    def __init__(self, obstacles=()):
        self.obstacles = tuple(obstacles)
        for ob in self.obstacles:
            (x0, x1), (y0, y1) = TABLE_BOUNDS
            bx0, by0, bx1, by1 = ob.footprint().bounds
            if bx0 < x0 or bx1 > x1 or by0 < y0 or by1 > y1:
                raise PushlabError(f"obstacle {ob.describe()} lies outside the table (x in [{x0}, {x1}], "
                                   f"y in [{y0}, {y1}] m)")
        boxes = [ob for ob in self.obstacles if ob.kind == "box"]
        self._corners = np.array([ob.corners() for ob in boxes]).reshape(len(boxes), 4, 2)
        circles = [ob for ob in self.obstacles if ob.kind == "cylinder"]
        self._centres = np.array([ob.centre for ob in circles], float).reshape(len(circles), 2)
        self._radii = np.array([ob.size[0] for ob in circles], float)

    def __len__(self) -> int:
        return len(self.obstacles)

    def __bool__(self) -> bool:
        return bool(self.obstacles)

    @classmethod
    def read(cls, path) -> Layout:
        """A scene file (module docstring); PushlabError when it is missing or malformed."""
        p = Path(path)
        try:
            data = json.loads(p.read_text())
        except FileNotFoundError:
            raise PushlabError(f"--scene {str(p)!r} does not exist") from None
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise PushlabError(f"--scene {str(p)!r} is not a JSON scene file ({type(exc).__name__})") from None
        try:
            return cls.from_dict(data)
        except PushlabError as exc:
            raise PushlabError(f"--scene {str(p)!r}: {exc}") from None

    @classmethod
    def from_dict(cls, data) -> Layout:
        """A scene file's object (module docstring) as a Layout; PushlabError when malformed."""
        if not isinstance(data, dict) or not isinstance(data.get("obstacles"), list) or set(data) - {"obstacles"}:
            raise PushlabError("a scene is one object {\"obstacles\": [...]} (pushlab.obstacles)")
        return cls(obstacle_from_dict(d) for d in data["obstacles"])

    def to_dict(self) -> dict:
        return {"obstacles": [ob.to_dict() for ob in self.obstacles]}

    def to_json(self) -> str:
        """The scene file's text, canonical (sorted keys), \"\" for no obstacles."""
        return json.dumps(self.to_dict(), sort_keys=True) if self.obstacles else ""

    def union(self) -> shapely.Geometry:
        """All footprints as one shapely geometry (empty for no obstacles)."""
        return shapely.union_all([ob.footprint() for ob in self.obstacles])

    def outline_clearance(self, shape: Polygon, poses) -> np.ndarray:
        """The smallest distance (m) from `shape` (object frame) at each pose (N, 3; world) to any obstacle,
        0 where it overlaps one; +inf without obstacles. Shape (N,)."""
        poses = np.asarray(poses, float).reshape(-1, 3)
        out = np.full(len(poses), np.inf)
        world = outlines_at(shape, poses)  # (N, V, 2)
        a, b = world, np.roll(world, -1, axis=1)
        for corners in self._corners:
            # Outlines whose edges do not cross the box's are nearest at a vertex of one to an edge of the other.
            c, d = corners, np.roll(corners, -1, axis=0)
            crossing = _segments_cross(a[:, :, None], b[:, :, None], c[None, None], d[None, None]).any(axis=(1, 2))
            dist = np.minimum(_point_segment_distance(a[:, :, None], c, d).min(axis=(1, 2)),
                              _point_segment_distance(c, a[:, :, None], b[:, :, None]).min(axis=(1, 2)))
            overlap = crossing | _inside(world, corners).any(axis=1) | _inside_each(corners, world).any(axis=1)
            out = np.minimum(out, np.where(overlap, 0.0, dist))
        for centre, radius in zip(self._centres, self._radii, strict=True):
            dist = _point_segment_distance(centre, a, b).min(axis=1)
            inside = _inside_each(centre[None], world)[:, 0]
            out = np.minimum(out, np.where(inside, 0.0, np.maximum(dist - radius, 0.0)))
        return out

    def moved_clear(self, shape: Polygon, pose) -> np.ndarray:
        """`pose` (3,; world) when `shape`'s outline there overlaps no obstacle; else the pose moved by the
        shortest translation (PUSH_OUT_DIRECTIONS directions, steps of PUSH_OUT_STEP up to PUSH_OUT_REACH m)
        after which it clears every obstacle, heading kept; `pose` unchanged when none within reach does."""
        pose = np.asarray(pose, float).reshape(3)
        if self.outline_clearance(shape, pose)[0] > 0.0:
            return pose
        angles = np.linspace(0.0, 2 * np.pi, PUSH_OUT_DIRECTIONS, endpoint=False)
        steps = np.arange(1, int(round(PUSH_OUT_REACH / PUSH_OUT_STEP)) + 1) * PUSH_OUT_STEP
        shift = (steps[:, None, None] * np.stack([np.cos(angles), np.sin(angles)], axis=1)[None]).reshape(-1, 2)
        moved = np.column_stack([pose[:2] + shift, np.full(len(shift), pose[2])])
        clear = np.flatnonzero(self.outline_clearance(shape, moved) > 0.0)  # ordered by the step's length
        return moved[clear[0]] if len(clear) else pose

    def path_clearance(self, start, end, radius: float) -> np.ndarray:
        """The smallest distance (m) from a disc of `radius` swept from `start` to `end` (N, 2 each; world)
        to any obstacle, 0 where it touches one; +inf without obstacles. Shape (N,)."""
        p, q = np.asarray(start, float).reshape(-1, 2), np.asarray(end, float).reshape(-1, 2)
        out = np.full(len(p), np.inf)
        for corners in self._corners:
            c, d = corners, np.roll(corners, -1, axis=0)
            dist = _segment_distance(p[:, None], q[:, None], c[None], d[None]).min(axis=1)
            dist = np.where(_inside(p[:, None], corners)[:, 0], 0.0, dist)
            out = np.minimum(out, np.maximum(dist - radius, 0.0))
        for centre, r in zip(self._centres, self._radii, strict=True):
            out = np.minimum(out, np.maximum(_point_segment_distance(centre, p, q) - r - radius, 0.0))
        return out


def outlines_at(shape: Polygon, poses) -> np.ndarray:
    """The outline's vertices at each pose (N, 3; world): (N, V, 2), world frame (m)."""
    poses = np.asarray(poses, float).reshape(-1, 3)
    c, s = np.cos(poses[:, 2])[:, None], np.sin(poses[:, 2])[:, None]
    x, y = shape.vertices[None, :, 0], shape.vertices[None, :, 1]
    return np.stack([poses[:, :1] + c * x - s * y, poses[:, 1:2] + s * x + c * y], axis=-1)


def _point_segment_distance(p, a, b):
    """Distance from points p to segments a-b (broadcast, ..., 2)."""
    ab, ap = b - a, p - a
    t = np.clip(np.sum(ap * ab, axis=-1) / np.maximum(np.sum(ab * ab, axis=-1), 1e-300), 0.0, 1.0)
    return np.linalg.norm(ap - t[..., None] * ab, axis=-1)


def _segments_cross(a, b, c, d):
    """Whether segments a-b and c-d (broadcast, ..., 2) cross or touch (not counting collinear ones)."""
    d1, d2 = cross(b - a, c - a), cross(b - a, d - a)
    d3, d4 = cross(d - c, a - c), cross(d - c, b - c)
    return (d1 * d2 <= 0) & (d3 * d4 <= 0) & ~((d1 == 0) & (d2 == 0) & (d3 == 0) & (d4 == 0))


def _segment_distance(a, b, c, d):
    """Distance between segments a-b and c-d (broadcast, ..., 2): 0 when they cross or touch."""
    crossing = _segments_cross(a, b, c, d)
    ends = np.minimum(np.minimum(_point_segment_distance(a, c, d), _point_segment_distance(b, c, d)),
                      np.minimum(_point_segment_distance(c, a, b), _point_segment_distance(d, a, b)))
    return np.where(crossing, 0.0, ends)


def _inside(points, polygon):
    """Whether points (..., 2) lie inside one polygon (M, 2) (crossing number)."""
    x, y = points[..., 0], points[..., 1]
    inside = np.zeros(points.shape[:-1], bool)
    for (x0, y0), (x1, y1) in zip(polygon, np.roll(polygon, -1, axis=0), strict=True):
        if y0 == y1:
            continue
        crosses = (y0 > y) != (y1 > y)
        inside ^= crosses & (x < x0 + (y - y0) * (x1 - x0) / (y1 - y0))
    return inside


def _inside_each(points, polygons):
    """Whether points (P, 2) lie inside each of N polygons (N, V, 2): (N, P) (crossing number)."""
    x, y = points[None, :, 0], points[None, :, 1]
    inside = np.zeros((len(polygons), len(points)), bool)
    a, b = polygons, np.roll(polygons, -1, axis=1)
    for k in range(polygons.shape[1]):
        x0, y0, x1, y1 = a[:, k, 0:1], a[:, k, 1:2], b[:, k, 0:1], b[:, k, 1:2]
        with np.errstate(divide="ignore", invalid="ignore"):
            crosses = ((y0 > y) != (y1 > y)) & (x < x0 + (y - y0) * (x1 - x0) / (y1 - y0))
        inside ^= crosses
    return inside


def check_layout(layout: Layout, shape: Polygon, start, start_half_range, goal) -> None:
    """Refuse (one-line PushlabError) a layout whose obstacles overlap any start the trials may draw (the
    outline at `start` (x, y, theta; world) moved by up to `start_half_range` (hx, hy) m) or the outline at
    `goal` (x, y, theta)."""
    if not layout:
        return
    start, goal = np.asarray(start, float), np.asarray(goal, float)
    reach = math.hypot(*start_half_range)
    for ob in layout.obstacles:
        one = Layout([ob])
        if one.outline_clearance(shape, start)[0] <= reach:
            raise PushlabError(f"obstacle {ob.describe()} overlaps the object's start (the outline at "
                               f"({start[0]:g}, {start[1]:g}) m, +-{start_half_range[0]:g}, "
                               f"+-{start_half_range[1]:g} m): move it at least {reach * 100:.1f} cm clear")
        if one.outline_clearance(shape, goal)[0] <= 0.0:
            raise PushlabError(f"the goal ({goal[0]:g}, {goal[1]:g}, {math.degrees(goal[2]):g} deg) puts the "
                               f"object inside obstacle {ob.describe()}")
