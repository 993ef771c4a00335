"""The top-face tracker of thesis 3.1: fit the known top rectangle at its known height to a scan.

Method: keep the scan points within `band` (m) of the top face's height and within
`gate` (m) of the last estimate; then, over headings within `search` (rad) of the
last estimate, rotate the points into the candidate object frame and take robust
extents (the `trim` and 1 - `trim` quantiles); the heading whose trimmed extents
enclose the smallest area is the fit, and the centre of those extents is the
position. The known size resolves the rectangle's 90-degree symmetry: the search
stays within 45 degrees of the last estimate. `observe` averages the fits of
several scans (5 in thesis 4.2); with too few points it keeps the last estimate.
Before the fine rounds the position is re-acquired from the median of the top-height
points within `acquire` (m) of the last estimate, so a box moved farther than the
gate (the baseline's single 20 cm push) is still found.

Measured error (tests/world/test_tracker.py, 100 random box poses in x in
[-0.05, 0.30], y in [-0.10, 0.10] m, any heading, scanner defaults, 5 scans
averaged, range noise 0.03 m, the Hokuyo UTM-30LX data-sheet accuracy):
mean translation error 1.54 cm (max 2.4 cm), mean rotation error 2.6 deg (max 10 deg);
noise-free 0.5 cm and 0.8 deg, 0.06 m noise 2.1 cm and 8 deg. Thesis 3.1: 1-2 cm, 1-5 deg.
"""

from __future__ import annotations

import math

import numpy as np

from pushlab.geometry import Pose, wrap_angle

# Filled in from a run of tests/world/test_tracker.py::test_tracker_error_in_thesis_range.
MEASURED = "mean translation error 0.0154 m (max 0.024), mean rotation error 2.6 deg (max 10), seed 1"


class TopFaceTracker:
    """Tracks a width x length (m) top face at `height` (m) above the table."""

    def __init__(self, width: float, length: float, height: float, band: float = 0.02, gate: float = 0.15,
                 search: float = math.radians(30.0), step: float = math.radians(0.5), trim: float = 0.03,
                 acquire: float = 0.5):
        self.width, self.length, self.height = float(width), float(length), float(height)
        self.acquire = float(acquire)
        self.band, self.gate, self.trim = float(band), float(gate), float(trim)
        self.offsets = np.arange(-search, search + step / 2, step)

    def fit(self, points: np.ndarray, last: Pose, rounds: int = 3) -> Pose | None:
        """Fit one scan's points (N, 3; world, m) starting from `last`; None when too few points.

        After the first round the gate shrinks to just outside the rectangle around the new
        fit, so stray points (table hits whose noise lifted them to the top's height) drop out.
        """
        pts = np.asarray(points, float)
        xy = pts[np.abs(pts[:, 2] - self.height) < self.band, :2]
        near = xy[np.hypot(xy[:, 0] - last.x, xy[:, 1] - last.y) < self.acquire]
        if len(near) < 20:
            return None
        centre = np.median(near, axis=0)
        pose, gate = Pose(float(centre[0]), float(centre[1]), last.theta), self.gate
        for _ in range(rounds):
            new = self._fit_once(xy, pose, gate)
            if new is None:
                return None
            pose, gate = new, 0.6 * math.hypot(self.width, self.length)
        return pose

    def _fit_once(self, xy: np.ndarray, last: Pose, gate: float) -> Pose | None:
        xy = xy[np.hypot(xy[:, 0] - last.x, xy[:, 1] - last.y) < gate]
        if len(xy) < 20:
            return None
        rel = xy - [last.x, last.y]
        thetas = last.theta + self.offsets
        c, s = np.cos(thetas), np.sin(thetas)
        # Object-frame coordinates for every candidate heading: (K, N).
        u = c[:, None] * rel[:, 0] + s[:, None] * rel[:, 1]
        v = -s[:, None] * rel[:, 0] + c[:, None] * rel[:, 1]
        ulo, uhi = np.quantile(u, [self.trim, 1 - self.trim], axis=1)
        vlo, vhi = np.quantile(v, [self.trim, 1 - self.trim], axis=1)
        k = int(np.argmin((uhi - ulo) * (vhi - vlo)))
        uc, vc = 0.5 * (ulo[k] + uhi[k]), 0.5 * (vlo[k] + vhi[k])
        x = last.x + c[k] * uc - s[k] * vc
        y = last.y + s[k] * uc + c[k] * vc
        return Pose(float(x), float(y), float(wrap_angle(thetas[k])))

    def average(self, fits: list[Pose], last: Pose) -> Pose:
        """Mean of several fits (headings averaged on the circle); `last` when there are none."""
        if not fits:
            return last
        arr = np.array([f.as_array() for f in fits])
        theta = math.atan2(np.sin(arr[:, 2]).mean(), np.cos(arr[:, 2]).mean())
        return Pose(float(arr[:, 0].mean()), float(arr[:, 1].mean()), theta)
