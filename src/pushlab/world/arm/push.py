"""The constrained straight push (thesis Alg 3.6): the push point along a horizontal line.

A segment [a, b] of the line (world, m) is planned by solving IK for b from the joint
angles at a (roll and pitch held, yaw loose) and joining the two by a straight line in
joint space. Where the push point, on that joint-space line, strays from the segment
by more than `line_tol` (m) or tilts by more than `tilt_tol` (rad), or the arm collides,
the segment is split at its midpoint and each half planned alone, down to `min_segment`
(m); a shorter segment that still fails makes the whole push fail.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pushlab.world.arm.collision import ArmCollision
from pushlab.world.arm.ik import PushPointIK


def point_line_distance(points, a, b) -> np.ndarray:
    """Distance (m) of points (N, 3) from the segment a-b (3,) in the world."""
    points, a, b = np.atleast_2d(points), np.asarray(a, float), np.asarray(b, float)
    ab = b - a
    s = np.clip((points - a) @ ab / max(float(ab @ ab), 1e-18), 0.0, 1.0)
    return np.linalg.norm(points - (a + s[:, None] * ab), axis=1)


@dataclass
class StraightPush:
    """Joint waypoints (N, 7) in rad whose joint-space interpolation keeps the push point on the line."""

    waypoints: np.ndarray
    max_deviation: float  # m, largest distance of the push point from the line, checked densely
    segments: int


class StraightPushPlanner:
    """Alg 3.6, constrainedMove, with a deviation check on every planned segment."""

    def __init__(self, ik: PushPointIK, checker: ArmCollision, line_tol: float = 0.003,
                 tilt_tol: float = 0.05, min_segment: float = 0.004, check_step: float = 0.002):
        self.ik, self.checker = ik, checker
        self.line_tol, self.tilt_tol = line_tol, tilt_tol
        self.min_segment, self.check_step = min_segment, check_step

    def plan(self, q0, a, b, yaw: float) -> StraightPush | None:
        """Plan from q0 (push point at a) to b along the line; None when Alg 3.6 gives up."""
        a, b = np.asarray(a, float), np.asarray(b, float)
        out = [np.asarray(q0, float)]
        dev = [0.0]
        if not self._plan(out, dev, a, b, a, b, yaw):
            return None
        return StraightPush(np.array(out), dev[0], len(out) - 1)

    def _plan(self, out, dev, a, b, line_a, line_b, yaw) -> bool:
        q0 = out[-1]
        res = self.ik.solve(q0, b, yaw, max_iters=200, posture=q0)
        if res.ok:
            d = self._segment_deviation(q0, res.q, line_a, line_b, a, b)
            if d is not None:
                out.append(res.q)
                dev[0] = max(dev[0], d)
                return True
        if np.linalg.norm(b - a) <= self.min_segment:
            return False
        mid = 0.5 * (a + b)
        return self._plan(out, dev, a, mid, line_a, line_b, yaw) and self._plan(out, dev, mid, b, line_a, line_b, yaw)

    def _segment_deviation(self, q0, q1, line_a, line_b, a, b):
        n = max(2, int(np.ceil(np.linalg.norm(b - a) / self.check_step)) + 1)
        pts = []
        for s in np.linspace(0.0, 1.0, n):
            q = q0 + s * (q1 - q0)
            pos, rot = self.ik.site_pose(q)
            if np.arccos(np.clip(rot[2, 2], -1.0, 1.0)) > self.tilt_tol:
                return None
            if not self.checker.is_free(q, with_box=False):
                return None
            pts.append(pos)
        d = float(np.max(point_line_distance(np.array(pts), line_a, line_b)))
        return d if d <= self.line_tol else None
