"""The top-face tracker of thesis 3.1: fit the known top rectangle at its known height to a scan.

Method (world frame, m, rad): a ray-casting model fit. Every scan point is a beam from the
scanner at `origin` (m, world) with a measured range. For a candidate pose (x, y, theta)
of the known width x length top face at `height`, each beam's range is predicted
analytically: the beam crosses the top plane at q; if q lies on the top face the
predicted range is the range to q; otherwise the beam either enters the box through a
side face below the top plane (a side hit, range to that face) or passes the box and
reaches the table (z = 0). The fit maximises the likelihood of the measured ranges,
Gaussian of `range_noise` (m) about the prediction, mixed with a uniform outlier share
`outlier`; the face boundary is blurred by `blur` (m, a logistic in the signed distance
of q to the rectangle) so the likelihood is smooth and the optimum sits midway between
the last beam on the face and the first beam off it. Side-face hits are thus explained
by the model instead of being counted as top points, and the sparse sampling near the
far edge is handled exactly, so the fit is unbiased.

Start: the position is re-acquired from the median of the top-height points (within
`band` of `height`) within `acquire` (m) of the last estimate, re-centred twice on the
points within the face's reach, so a box moved farther than the gate (the baseline's
single 20 cm push) is still found; the beams used are those whose top-plane crossing
lies within `gate` (m) of the box outline there. The start slides -2..+6 cm along the
line of sight (the top points' median lies nearer the scanner than the centre), then the
heading starts from the best of a sweep within `search` (rad, steps of `step`) of the
last estimate (the known size resolves the rectangle's 90-degree symmetry, so the fit
stays near the last heading). Then a grid descent refines (x, y, theta): the likelihood
on a 3 x 3 x 3 grid around the pose (4 mm, 1.5 deg), a move to the best neighbour, or,
when the centre is best, the minimum of a quadratic fitted to the grid and a grid 0.4
times as fine, down to `tol` (m). The likelihood is a compiled (numba) loop over the
beams near the outline. `observe` averages the fits of several scans (5 in thesis 4.2);
with too few points it keeps the last estimate.

Measured error (tests/world/test_world.py, 100 random box poses in x in [-0.05, 0.30],
y in [-0.10, 0.10] m, any heading, tracker started 1 cm / 3 deg off, scanner defaults:
range noise 0.03 m, per-sweep tilt 0.6 deg and pan 2.5 deg jitter, per-line 1.0 deg
jitter; 5 scans averaged): mean translation error 1.49 cm (max 3.5), mean rotation
error 2.35 deg (max 10); mean signed error x -0.02 cm, y -0.05 cm (standard errors
0.05, 0.16), theta +0.00 deg (0.31). Over 300 poses: 1.43 cm, 2.23 deg, signed x -0.01,
y -0.03 cm, theta +0.15 deg. Range noise alone (no pointing jitter): 0.10 cm, 0.65 deg.
The previous extents fit had 1.54 cm and 2.6 deg with no jitter, nearly all of it a bias
of -1.52 cm in x (toward the scanner). Thesis 3.1: 1-2 cm, 1-5 deg. observe() takes
about 36 ms (5 scans). MEASURED holds the figures.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from pushlab.geometry import Pose, wrap_angle

# Filled in from a run of tests/world/test_world.py::test_tracker_error_in_thesis_range.
MEASURED = ("mean translation error 0.0149 m (max 0.035), mean rotation error 2.35 deg (max 10), "
            "mean signed error x -0.0002 m, y -0.0005 m, theta +0.00 deg, seed 1")


# A fit counts only if its beams are this much likelier (nats) with the box than with the table alone: a
# box in view gains 180-370 nats, top-height table hits (3 cm range noise) with the box out of view lose.
SEEN_NATS = 50.0
_NO_BOX = np.array([10.0, 10.0, 0.0])  # m: the box moved far away, every beam on the table


class TopFaceTracker:
    """Tracks a width x length (m) top face at `height` (m) above the table, seen from `origin` (m, world)."""

    def __init__(self, width: float, length: float, height: float, origin=(-0.5, 0.0, 0.6),
                 range_noise: float = 0.03, band: float = 0.02, gate: float = 0.06,
                 search: float = math.radians(30.0), step: float = math.radians(5.0), blur: float = 0.004,
                 outlier: float = 0.05, acquire: float = 0.5,
                 tol: float = 0.001, max_moves: int = 12):
        self.width, self.length, self.height = float(width), float(length), float(height)
        self.half = np.array([self.width / 2.0, self.length / 2.0])
        self.origin = np.asarray(origin, float)
        self.sigma = max(float(range_noise), 0.005)
        self.band, self.gate, self.blur, self.outlier = float(band), float(gate), float(blur), float(outlier)
        self.acquire = float(acquire)
        self.tol, self.max_moves = float(tol), int(max_moves)
        self.offsets = np.arange(-search, search + step / 2, step)

    def fit(self, points: np.ndarray, last: Pose) -> Pose | None:
        """Fit one scan's points (N, 3; world, m) starting from `last`; None when too few top points or when
        the best pose explains the beams no better than the table alone (SEEN_NATS): the box is out of view.

        After the median re-acquisition, the slide along the line of sight and the heading sweep, at
        most `max_moves` rounds evaluate the likelihood on a 3 x 3 x 3 grid of poses around the current
        one and move to the best neighbour, or, when the centre is best, to the minimum of a quadratic
        fitted to the grid (kept within the grid) and shrink the grid by 0.4, until it is under `tol`.
        """
        pts = np.asarray(points, float)
        top = pts[np.abs(pts[:, 2] - self.height) < self.band, :2]
        near = top[np.hypot(top[:, 0] - last.x, top[:, 1] - last.y) < self.acquire]
        if len(near) < 20:
            return None
        centre = np.median(near, axis=0)
        for _ in range(2):  # re-centre on the points within the face's reach: stray table hits drop out
            close = near[np.hypot(*(near - centre).T) < np.hypot(*self.half)]
            if len(close) >= 20:
                centre = np.median(close, axis=0)
        beams = self._beams(pts, centre)
        if beams is None:
            return None
        # The top points' median lies nearer the scanner than the centre (denser lines there, side hits):
        # slide the start along the line of sight first, then sweep the heading there.
        sight = (centre - self.origin[:2]) / np.hypot(*(centre - self.origin[:2]))
        slide = np.column_stack([centre + np.outer(_SLIDE, sight), np.full(len(_SLIDE), last.theta)])
        centre = slide[int(np.argmin(self._nll(slide, beams))), :2]
        sweep = np.column_stack([np.full(len(self.offsets), centre[0]), np.full(len(self.offsets), centre[1]),
                                 last.theta + self.offsets])
        p = sweep[int(np.argmin(self._nll(sweep, beams)))]
        step = np.array([0.004, 0.004, math.radians(1.5)])
        for _ in range(self.max_moves):
            margin = 1.5 * (step[0] + np.hypot(*self.half) * step[2]) + 6.0 * self.blur
            f = self._nll(p + _GRID * step, self._subset(beams, p, margin))
            k = int(np.argmin(f))
            if k != _CENTRE:  # downhill to the best neighbour, same grid
                p = p + _GRID[k] * step
                continue
            coef = _QUAD_FIT @ f
            h = _hessian(coef)
            if np.all(np.linalg.eigvalsh(h) > 0):  # the quadratic's minimum, kept inside the cell
                p = p + np.clip(-np.linalg.solve(h, coef[1:4]), -1.0, 1.0) * step
            if step[0] <= self.tol:
                break
            step = step * 0.4
        if self._nll(p[None], beams)[0] > self._nll(p[None] + _NO_BOX, beams)[0] - SEEN_NATS:
            return None  # the beams are no likelier with the box there than with no box: out of view
        return Pose(float(p[0]), float(p[1]), float(wrap_angle(p[2])))

    def _subset(self, beams, p: np.ndarray, margin: float):
        """The beams whose top-plane crossing is within `margin` (m) of the face's outline at pose p;
        the others add a pose-independent amount for poses near p."""
        sd = self._signed_distance(beams[0], p[None, :])[0]
        keep = np.abs(sd) < margin
        return tuple(x[keep] for x in beams)

    def _signed_distance(self, q: np.ndarray, poses: np.ndarray) -> np.ndarray:
        c, s = np.cos(poses[:, 2])[:, None], np.sin(poses[:, 2])[:, None]
        rx, ry = q[:, 0] - poses[:, 0:1], q[:, 1] - poses[:, 1:2]
        dx, dy = np.abs(c * rx + s * ry) - self.half[0], np.abs(-s * rx + c * ry) - self.half[1]
        return np.hypot(np.maximum(dx, 0), np.maximum(dy, 0)) + np.minimum(np.maximum(dx, dy), 0)

    def _beams(self, pts: np.ndarray, centre: np.ndarray):
        """Per beam near the box: top-plane crossing q (n, 2), unit horizontal direction (n, 2), measured
        range, range to the top plane, range to the table (m), horizontal run per unit range, drop per run."""
        v = pts - self.origin
        r = np.linalg.norm(v, axis=1)
        d = v / r[:, None]
        down = d[:, 2] < -1e-6
        d, r = d[down], r[down]
        rho = (self.origin[2] - self.height) / -d[:, 2]
        q = self.origin[:2] + rho[:, None] * d[:, :2]
        keep = np.hypot(*(q - centre).T) < np.hypot(*self.half) + self.gate
        if keep.sum() < 20:
            return None
        d, r, rho, q = d[keep], r[keep], rho[keep], q[keep]
        run = np.hypot(d[:, 0], d[:, 1])
        return q, d[:, :2] / run[:, None], r, rho, self.origin[2] / -d[:, 2], run, -d[:, 2] / run

    def _nll(self, poses: np.ndarray, beams) -> np.ndarray:
        """Negative log-likelihood of the beams' ranges for each of K poses (K, 3): (K,)."""
        q, e, r, rho, table, run, drop = beams
        return _nll_kernel(np.ascontiguousarray(poses, dtype=np.float64), q, e, r, rho, table, run, drop,
                           self.half[0], self.half[1], self.height, self.sigma, self.blur, self.outlier)

    def average(self, fits: list[Pose], last: Pose) -> Pose:
        """Mean of several fits (headings averaged on the circle); `last` when there are none."""
        if not fits:
            return last
        arr = np.array([f.as_array() for f in fits])
        theta = math.atan2(np.sin(arr[:, 2]).mean(), np.cos(arr[:, 2]).mean())
        return Pose(float(arr[:, 0].mean()), float(arr[:, 1].mean()), theta)


# The 3 x 3 x 3 grid of pose offsets (in units of the round's step) and the least-squares fit of a
# quadratic c0 + g.z + z'Hz/2 to values on it: coefficients [c0, g (3), H00, H11, H22, H01, H02, H12].
_GRID = np.array([[i, j, k] for i in (-1, 0, 1) for j in (-1, 0, 1) for k in (-1, 0, 1)], float)
_CENTRE = 13
_SLIDE = np.arange(-0.02, 0.0601, 0.01)  # m, start offsets along the line of sight
_QUAD_FIT = np.linalg.pinv(np.column_stack([
    np.ones(len(_GRID)), _GRID, 0.5 * _GRID ** 2,
    _GRID[:, 0] * _GRID[:, 1], _GRID[:, 0] * _GRID[:, 2], _GRID[:, 1] * _GRID[:, 2]]))


def _hessian(coef: np.ndarray) -> np.ndarray:
    h00, h11, h22, h01, h02, h12 = coef[4:]
    return np.array([[h00, h01, h02], [h01, h11, h12], [h02, h12, h22]])


@njit(cache=True)
def _nll_kernel(poses, q, e, r, rho, table, run, drop, a, b, height, sigma, blur, outlier):
    """TopFaceTracker._nll compiled: for each pose, the sum over beams of -log(the mixture likelihood).

    Per beam: its top-plane crossing q in the candidate object frame, its signed distance sd to the face
    (negative inside); the alternative to a top hit is the side face the beam enters below the top plane
    (slab entry of its horizontal ray into the footprint, above the table) or the table; inside the face,
    the nearest edge's side face when it faces the scanner, else the table. The top's weight is a logistic
    in sd of width `blur`; each range is Gaussian of `sigma` about its prediction, plus `outlier`."""
    k_n, n = poses.shape[0], q.shape[0]
    out = np.zeros(k_n)
    inv2s2 = 0.5 / (sigma * sigma)
    g_top, g_tab = np.empty(n), np.empty(n)  # the pose-independent likelihoods of a top hit, a table hit
    for i in range(n):
        g_top[i] = math.exp(-inv2s2 * (r[i] - rho[i]) ** 2)
        g_tab[i] = math.exp(-inv2s2 * (r[i] - table[i]) ** 2)
    for k in range(k_n):
        c, s = math.cos(poses[k, 2]), math.sin(poses[k, 2])
        total = 0.0
        for i in range(n):
            rx, ry = q[i, 0] - poses[k, 0], q[i, 1] - poses[k, 1]
            qx, qy = c * rx + s * ry, -s * rx + c * ry
            ex, ey = c * e[i, 0] + s * e[i, 1], -s * e[i, 0] + c * e[i, 1]
            dx, dy = abs(qx) - a, abs(qy) - b
            ox, oy = max(dx, 0.0), max(dy, 0.0)
            sd = math.sqrt(ox * ox + oy * oy) + min(max(dx, dy), 0.0)
            if sd <= 0.0:
                g = (1.0 if qx > 0 else (-1.0 if qx < 0 else 0.0)) * ex if dx > dy else \
                    (1.0 if qy > 0 else (-1.0 if qy < 0 else 0.0)) * ey
                g_alt = g_top[i] if g < 0.0 else g_tab[i]
            else:
                # slab entry of the ray q + t (ex, ey), t >= 0, into |x| <= a, |y| <= b
                lo, hi = -math.inf, math.inf
                if ex != 0.0:
                    t1, t2 = (-a - qx) / ex, (a - qx) / ex
                    lo, hi = max(lo, min(t1, t2)), min(hi, max(t1, t2))
                elif abs(qx) > a:
                    lo = math.inf
                if ey != 0.0:
                    t1, t2 = (-b - qy) / ey, (b - qy) / ey
                    lo, hi = max(lo, min(t1, t2)), min(hi, max(t1, t2))
                elif abs(qy) > b:
                    lo = math.inf
                if lo >= 0.0 and lo <= hi and lo * drop[i] <= height:
                    d_alt = r[i] - rho[i] - lo / run[i]
                    g_alt = math.exp(-inv2s2 * d_alt * d_alt)
                else:
                    g_alt = g_tab[i]
            z = sd / blur  # 0.5 (1 - tanh(z / 2)) = 1 / (1 + e^z), saturated beyond |z| = 40
            ptop = 0.0 if z > 40.0 else (1.0 if z < -40.0 else 1.0 / (1.0 + math.exp(z)))
            total -= math.log(ptop * g_top[i] + (1.0 - ptop) * g_alt + outlier)
        out[k] = total
    return out
