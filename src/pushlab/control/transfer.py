"""Moving the tip round the object to another edge without touching it: the continuous loop's edge switch.

The path is planned in the object frame from the perceived pose (nothing touches the object while the tip travels,
so it stands still) as waypoints: the tip leaves the pushed edge along its -n to `CLEARANCE` + `SLACK` off the
edge's line (its place on the edge kept, within the edge), travels round the object's convex hull inflated by the
tip's radius plus `CLEARANCE` + `SLACK` (a mitred offset: its straight sides that far from the hull's, its corners
further) to the same distance before the new edge's approach point, and goes in along the new edge's n to that
point (the caller's: the loop's is `START_GAP` behind the edge at its plan's first contact). Of the two ways round
the shorter is taken whose every travelling leg keeps the tip's centre at least the tip's radius plus `CLEARANCE`
from the outline (the leaving and arriving legs: at least the radius less `PRESSED_IN`, they start and end at an
edge); with neither, there is no transfer.

The tip follows the waypoints as velocity commands at the control period, at the world's limits
(`pushlab.world.stream`'s `V_MAX`, `A_MAX`): towards the next waypoint at the speed from which it can stop there
with `BRAKE` of the world's deceleration, at most `V_MAX` and what reaches the waypoint in one period; within
`WAYPOINT_TOL` of a waypoint it goes on to the next. Units: m, s.
"""

from __future__ import annotations

import math

import numpy as np
import shapely

from pushlab.control.pusher_slider import PusherSlider
from pushlab.geometry import Polygon, Pose
from pushlab.world.stream import A_MAX, V_MAX

CLEARANCE = 0.005  # m between the tip's surface and the outline while it travels: the camera's error is below a
# millimetre, and a released object may slide on by a few
SLACK = 0.002  # m more at the waypoints: the tip rounds each at the world's acceleration limit, in period steps
BRAKE = 0.5  # the share of A_MAX the tip plans to stop with at each waypoint (the command is held a whole period)
WAYPOINT_TOL = 0.0005  # m: a waypoint this near is reached
PRESSED_IN = 0.001  # m: the leaving and arriving legs may come this much nearer the outline than the tip's radius
# (the tip leaves from an edge it was pressed into)


def _ring_way(ring: shapely.LinearRing, a: float, b: float) -> list[np.ndarray]:
    """The ring's vertices passed going forwards along it from arc length a to arc length b (m)."""
    coords = np.asarray(ring.coords)[:-1]
    total = ring.length
    arcs = np.array([ring.project(shapely.Point(p)) for p in coords])
    ahead = (arcs - a) % total
    order = np.argsort(ahead)
    return [coords[i] for i in order if 0.0 < ahead[i] < (b - a) % total]


def transfer_path(shape: Polygon, pose: Pose, tip_world, old: PusherSlider, new: PusherSlider,
                  approach_world) -> np.ndarray | None:
    """Waypoints (K, 2; world m) that take the tip at `tip_world` from `old`'s edge of `shape` (at `pose`) round
    the object to `approach_world` (world m, behind `new`'s edge), or None when neither way round keeps clear
    (module docstring)."""
    off = old.tip_radius + CLEARANCE + SLACK
    tip, approach = pose.to_object(np.asarray(tip_world, float)), pose.to_object(np.asarray(approach_world, float))
    lo, hi = old.s_range
    left = min(max(old.place_of(pose, tip_world)[0], lo), hi)
    leave = old.contact_point(left) - off * old.normal(left)
    place = new.place_of(pose, approach_world)[0]
    arrive = new.contact_point(place) - off * new.normal(place)
    ring = shapely.LinearRing(shape.hull.shapely.buffer(off, join_style="mitre").exterior.coords)
    a, b = ring.project(shapely.Point(leave)), ring.project(shapely.Point(arrive))
    on_a, on_b = (np.asarray(ring.interpolate(x).coords)[0] for x in (a, b))
    ways = [_ring_way(ring, a, b), _ring_way(ring, b, a)[::-1]]
    outline = shape.shapely
    candidates = []
    for way in ways:
        travel = _dedupe([leave, on_a, *way, on_b, arrive])
        points = np.vstack([tip, travel, approach])
        clear = (len(travel) < 2 or shapely.LineString(travel).distance(outline) >= old.tip_radius + CLEARANCE - 1e-9)
        ends = all(shapely.LineString(leg).distance(outline) >= old.tip_radius - PRESSED_IN
                   for leg in ((tip, leave), (arrive, approach)) if np.hypot(*(leg[1] - leg[0])) > 1e-12)
        if clear and ends:
            candidates.append((path_length(points), points))
    if not candidates:
        return None
    return pose.to_world(min(candidates, key=lambda c: c[0])[1])


def _dedupe(points) -> np.ndarray:
    out = [np.asarray(points[0], float)]
    for p in points[1:]:
        if np.hypot(*(np.asarray(p) - out[-1])) > 1e-9:
            out.append(np.asarray(p, float))
    return np.array(out)


def path_length(points: np.ndarray) -> float:
    """The length (m) of the polyline through `points` (K, 2)."""
    return float(np.sum(np.hypot(*np.diff(points, axis=0).T)))


def transfer_time(points: np.ndarray) -> float:
    """The time (s) the follower takes through `points` (K, 2), stopping at each: every leg speeds up and stops at
    `BRAKE` times A_MAX within V_MAX."""
    accel = BRAKE * A_MAX
    total = 0.0
    for leg in np.hypot(*np.diff(points, axis=0).T):
        total += leg / V_MAX + V_MAX / accel if leg >= V_MAX**2 / accel else 2.0 * math.sqrt(leg / accel)
    return total


class Transfer:
    """The tip's way round to another edge (`slider`) along `waypoints` (K, 2; world m); `velocity` gives each
    period's command."""

    def __init__(self, waypoints: np.ndarray, slider: PusherSlider):
        self.waypoints, self.slider = np.asarray(waypoints, float), slider
        self._next = 0

    def velocity(self, tip, period: float) -> np.ndarray | None:
        """The world velocity (m/s) to send for one `period` s from the tip at `tip` (world m), or None when the
        last waypoint is reached."""
        tip = np.asarray(tip, float)
        while self._next < len(self.waypoints) and \
                np.hypot(*(self.waypoints[self._next] - tip)) < WAYPOINT_TOL:
            self._next += 1
        if self._next == len(self.waypoints):
            return None
        ahead = self.waypoints[self._next] - tip
        dist = float(np.hypot(*ahead))
        return ahead / dist * min(V_MAX, math.sqrt(2.0 * BRAKE * A_MAX * dist), dist / period)
