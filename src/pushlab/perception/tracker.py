"""The top-face tracker of thesis 3.1: fit the known top face (any outline) at its known height to a scan.

Method (world frame, m, rad): a ray-casting model fit. Every scan point is a beam from the
scanner at `origin` (m, world) with a measured range. For a candidate pose (x, y, theta)
of the known top face (the object's outline, convex or not) at `height`, each beam's range is predicted
analytically: the beam crosses the top plane at q; if q lies on the top face the
predicted range is the range to q; otherwise the beam either enters the box through a
side face below the top plane (a side hit, range to that face) or passes the box and
reaches the table (z = 0). The fit maximises the likelihood of the measured ranges,
Gaussian of `range_noise` (m) about the prediction, mixed with a uniform outlier share
`outlier`; the face boundary is blurred by `blur` (m, a logistic in the signed distance
of q to the outline) so the likelihood is smooth and the optimum sits midway between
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
last estimate (the known outline resolves all but its own rotational symmetry, so the fit
stays near the last heading; headings are reported as the equivalent nearest the last).
Then a grid descent refines (x, y, theta): the likelihood on a 3 x 3 x 3 grid around the
pose (4 mm, 1.5 deg), a move to the best neighbour, or, when the centre is best, the
minimum of a quadratic fitted to the grid and a grid 0.4
times as fine, down to `tol` (m). The likelihood is a compiled (numba) loop over the
beams near the outline. `observe` averages the fits of several scans (5 in thesis 4.2);
with too few points it keeps the last estimate.

Among obstacles (`obstacles`, a `pushlab.obstacles.Layout`) the world first points each sweep by them
(`pushlab.perception.scan_registration`), then drops the beams that may have hit one
(`pushlab.perception.obstacle_beams`), and each scan is fitted as on the empty table. The object
cannot be inside an obstacle: when the average of an observation's fits puts its outline into one, the
average is moved out by the shortest translation (`Layout.moved_clear`). The constraint is applied to the
average, not to each fit: a fit penalised for reaching into a wall (the previous rule) was pushed away from
it and lost its heading against the penalty. Beside the `wall` preset's wall, 0.5 and 1.5 cm from it, the
tracker started 5 cm behind (benchmarks/tracker_wall.py, 30 poses each; benchmarks/obstacle-runs/): y error
sd 0.24 and 0.29 cm, -0.25 and -0.24 cm on average, heading error sd 2.2 and 1.9 deg (max 4.7); with the
sweeps as reported (not pointed) y sd 0.85 and 1.24 cm, heading sd 3.7 and 2.7 deg (max 7.3); with the
previous rule 15.8 and 12.0 deg (max 35), y +1.15 and +0.96 cm away from the wall
(tests/perception/test_obstacle_beams.py).

Measured error (tests/world/test_world.py, 100 random box poses in x in [-0.05, 0.30],
y in [-0.10, 0.10] m, any heading, tracker started 1 cm / 3 deg off, scanner defaults:
range noise 0.03 m, per-sweep tilt 0.6 deg and pan 2.5 deg jitter, per-line 1.0 deg
jitter; 5 scans averaged): mean translation error 1.49 cm (max 3.5), mean rotation
error 2.35 deg (max 10); mean signed error x -0.02 cm, y -0.05 cm (standard errors
0.05, 0.16), theta +0.00 deg (0.31). Over 300 poses: 1.43 cm, 2.23 deg, signed x -0.01,
y -0.03 cm, theta +0.15 deg. Range noise alone (no pointing jitter): 0.10 cm, 0.65 deg.
The previous extents fit had 1.54 cm and 2.6 deg with no jitter, nearly all of it a bias
of -1.52 cm in x (toward the scanner). Thesis 3.1: 1-2 cm, 1-5 deg. observe() takes
about 36 ms (5 scans). MEASURED holds the figures; the README has the error per shape (the MIT
outlines, benchmarks/tracker_shapes.py): 1.43-1.57 cm and 1.8-7.6 deg (ellip2, nearly round, the most).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from pushlab.geometry import DISC_ORDER, Polygon, Pose, angle_difference, wrap_angle
from pushlab.models.thesis_kernel import polygon_edges

# Filled in from a run of tests/world/test_world.py::test_tracker_error_in_thesis_range.
MEASURED = ("mean translation error 0.0149 m (max 0.035), mean rotation error 2.35 deg (max 10), "
            "mean signed error x -0.0002 m, y -0.0005 m, theta +0.00 deg, seed 1")


# A fit counts only if its beams are this much likelier (nats) with the box than with the table alone: a
# box in view gains 180-370 nats, top-height table hits (3 cm range noise) with the box out of view lose.
SEEN_NATS = 50.0
_NO_BOX = np.array([10.0, 10.0, 0.0])  # m: the box moved far away, every beam on the table


class TopFaceTracker:
    """Tracks the known top face of an outline (a `pushlab.geometry.Polygon`, convex or not) at `height` (m)
    above the table, seen from `origin` (m, world).

    The fit uses the outline simplified by `simplify` (m, Douglas-Peucker) so the likelihood's inner loop over
    edges stays short (butter: 636 -> 44 edges). Headings are compared modulo the outline's rotational
    symmetry (`Polygon.symmetry_order`): a fit's heading is the one of its equivalents nearest the last
    estimate, and a disc's heading is not fitted at all (it keeps the last estimate's).
    """

    def __init__(self, shape: Polygon, height: float, origin=(-0.5, 0.0, 0.6),
                 range_noise: float = 0.03, band: float = 0.02, gate: float = 0.06,
                 search: float = math.radians(30.0), step: float = math.radians(5.0), blur: float = 0.004,
                 outlier: float = 0.05, acquire: float = 0.5,
                 tol: float = 0.001, max_moves: int = 12, simplify: float = 0.0005, obstacles=None):
        self.shape = shape
        self.outline = shape.simplified(simplify) if len(shape) > 8 else shape
        self.edges = polygon_edges(np.ascontiguousarray(self.outline.vertices, dtype=float))
        self.centroid = shape.centroid
        self.reach = shape.max_radius(about=self.centroid)  # m, the face's extent from its centroid
        self.order = shape.symmetry_order
        self.disc = self.order >= DISC_ORDER
        self.height = float(height)
        self.origin = np.asarray(origin, float)
        self.sigma = max(float(range_noise), 0.005)
        self.band, self.gate, self.blur, self.outlier = float(band), float(gate), float(blur), float(outlier)
        self.acquire = float(acquire)
        self.tol, self.max_moves = float(tol), int(max_moves)
        self.offsets = np.zeros(1) if self.disc else np.arange(-search, search + step / 2, step)
        self.obstacles = obstacles if obstacles else None

    def _poses_at(self, centres: np.ndarray, thetas: np.ndarray) -> np.ndarray:
        """Poses (K, 3) whose outline centroid lies at `centres` (K, 2; world, m) with headings `thetas` (K,)."""
        c, s = np.cos(thetas), np.sin(thetas)
        gx, gy = self.centroid
        return np.column_stack([centres[:, 0] - (c * gx - s * gy), centres[:, 1] - (s * gx + c * gy), thetas])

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
        last_centre = last.to_world(self.centroid)  # the outline's centroid at the last estimate (world, m)
        near = top[np.hypot(*(top - last_centre).T) < self.acquire]
        if len(near) < 20:
            return None
        centre = np.median(near, axis=0)
        for _ in range(2):  # re-centre on the points within the face's reach: stray table hits drop out
            close = near[np.hypot(*(near - centre).T) < self.reach]
            if len(close) >= 20:
                centre = np.median(close, axis=0)
        beams = self._beams(pts, centre)
        if beams is None:
            return None
        # The top points' median lies nearer the scanner than the centre (denser lines there, side hits):
        # slide the start along the line of sight first, then sweep the heading there.
        sight = (centre - self.origin[:2]) / np.hypot(*(centre - self.origin[:2]))
        slide = self._poses_at(centre + np.outer(_SLIDE, sight), np.full(len(_SLIDE), last.theta))
        centre = (centre + np.outer(_SLIDE, sight))[int(np.argmin(self._nll(slide, beams)))]
        sweep = self._poses_at(np.tile(centre, (len(self.offsets), 1)), last.theta + self.offsets)
        p = sweep[int(np.argmin(self._nll(sweep, beams)))]
        step = np.array([0.004, 0.004, 0.0 if self.disc else math.radians(1.5)])
        grid = _GRID[_GRID[:, 2] == 0] if self.disc else _GRID
        for _ in range(self.max_moves):
            margin = 1.5 * (step[0] + self.reach * step[2]) + 6.0 * self.blur
            f = self._nll(p + grid * step, self._subset(beams, p, margin))
            k = int(np.argmin(f))
            if not np.all(grid[k] == 0):  # downhill to the best neighbour, same grid
                p = p + grid[k] * step
                continue
            if not self.disc:
                coef = _QUAD_FIT @ f
                h = _hessian(coef)
                if np.all(np.linalg.eigvalsh(h) > 0):  # the quadratic's minimum, kept inside the cell
                    p = p + np.clip(-np.linalg.solve(h, coef[1:4]), -1.0, 1.0) * step
            if step[0] <= self.tol:
                break
            step = step * 0.4
        if self._nll(p[None], beams)[0] > self._nll(p[None] + _NO_BOX, beams)[0] - SEEN_NATS:
            return None  # the beams are no likelier with the box there than with no box: out of view
        theta = last.theta + float(angle_difference(p[2] - last.theta, self.order)) if not self.disc else last.theta
        # The outline turns about its origin: an equivalent heading (modulo the symmetry) is the same pose.
        return Pose(float(p[0]), float(p[1]), float(wrap_angle(theta)))

    def _subset(self, beams, p: np.ndarray, margin: float):
        """The beams whose top-plane crossing is within `margin` (m) of the face's outline at pose p;
        the others add a pose-independent amount for poses near p."""
        sd = self.outline.signed_distance(Pose.from_array(p).to_object(beams[0]))
        keep = np.abs(sd) < margin
        return tuple(x[keep] for x in beams)

    def _beams(self, pts: np.ndarray, centre: np.ndarray):
        """Per beam near the object (centre: its outline centroid, world m): top-plane crossing q (n, 2), unit
        horizontal direction (n, 2), measured range, range to the top plane, range to the table (m),
        horizontal run per unit range, drop per run."""
        v = pts - self.origin
        r = np.linalg.norm(v, axis=1)
        d = v / r[:, None]
        down = d[:, 2] < -1e-6
        d, r = d[down], r[down]
        rho = (self.origin[2] - self.height) / -d[:, 2]
        q = self.origin[:2] + rho[:, None] * d[:, :2]
        keep = np.hypot(*(q - centre).T) < self.reach + self.gate
        if keep.sum() < 20:
            return None
        d, r, rho, q = d[keep], r[keep], rho[keep], q[keep]
        run = np.hypot(d[:, 0], d[:, 1])
        return q, d[:, :2] / run[:, None], r, rho, self.origin[2] / -d[:, 2], run, -d[:, 2] / run

    def _nll(self, poses: np.ndarray, beams) -> np.ndarray:
        """Negative log-likelihood of the beams' ranges for each of K poses (K, 3): (K,)."""
        q, e, r, rho, table, run, drop = beams
        return _nll_kernel(np.ascontiguousarray(poses, dtype=np.float64), q, e, r, rho, table, run, drop,
                           *self.edges, self.height, self.sigma, self.blur, self.outlier)

    def average(self, fits: list[Pose], last: Pose) -> Pose:
        """Mean of several fits, headings averaged on the circle as differences from `last` modulo the
        outline's symmetry, moved clear of the obstacles (module docstring); `last` when there are none."""
        if not fits:
            return last
        arr = np.array([f.as_array() for f in fits])
        d = angle_difference(arr[:, 2] - last.theta, self.order)
        theta = last.theta + math.atan2(np.sin(d).mean(), np.cos(d).mean())
        mean = Pose(float(arr[:, 0].mean()), float(arr[:, 1].mean()), float(wrap_angle(theta)))
        if self.obstacles is None:
            return mean
        return Pose.from_array(self.obstacles.moved_clear(self.shape, mean.as_array()))


# The 3 x 3 x 3 grid of pose offsets (in units of the round's step) and the least-squares fit of a
# quadratic c0 + g.z + z'Hz/2 to values on it: coefficients [c0, g (3), H00, H11, H22, H01, H02, H12].
_GRID = np.array([[i, j, k] for i in (-1, 0, 1) for j in (-1, 0, 1) for k in (-1, 0, 1)], float)
_SLIDE = np.arange(-0.02, 0.0601, 0.01)  # m, start offsets along the line of sight
_QUAD_FIT = np.linalg.pinv(np.column_stack([
    np.ones(len(_GRID)), _GRID, 0.5 * _GRID ** 2,
    _GRID[:, 0] * _GRID[:, 1], _GRID[:, 0] * _GRID[:, 2], _GRID[:, 1] * _GRID[:, 2]]))


def _hessian(coef: np.ndarray) -> np.ndarray:
    h00, h11, h22, h01, h02, h12 = coef[4:]
    return np.array([[h00, h01, h02], [h01, h11, h12], [h02, h12, h22]])


@njit(cache=True)
def _nll_kernel(poses, q, e, r, rho, table, run, drop, vx, vy, ex, ey, enx, eny, inv_ll, height, sigma, blur,
                outlier):
    """TopFaceTracker._nll compiled: for each pose, the sum over beams of -log(the mixture likelihood).

    The outline is given by `pushlab.models.thesis_kernel.polygon_edges` (object frame, m; any simple polygon).
    Per beam: its top-plane crossing q in the candidate object frame, its signed distance sd to the face
    (negative inside, by the crossing number); the alternative to a top hit is the side face the beam enters
    below the top plane (the first crossing of its horizontal ray with the outline, above the table) or the
    table; inside the face, the nearest edge's side face when it faces the scanner, else the table. The top's
    weight is a logistic in sd of width `blur`; each range is Gaussian of `sigma` about its prediction, plus
    `outlier`."""
    k_n, n, nv = poses.shape[0], q.shape[0], vx.shape[0]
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
            bx, by = c * e[i, 0] + s * e[i, 1], -s * e[i, 0] + c * e[i, 1]
            best_d2 = math.inf
            best_j = 0
            inside = False
            hit = math.inf  # horizontal run to the first crossing of the beam's ray with the outline
            for j in range(nv):
                wx, wy = vx[j] - qx, vy[j] - qy
                if (vy[j] > qy) != (vy[j] + ey[j] > qy) and vx[j] - wy * ex[j] / ey[j] > qx:
                    inside = not inside
                t = min(max(-(wx * ex[j] + wy * ey[j]) * inv_ll[j], 0.0), 1.0)
                dx, dy = -wx - t * ex[j], -wy - t * ey[j]
                d2 = dx * dx + dy * dy
                if d2 < best_d2:
                    best_d2, best_j = d2, j
                den = bx * ey[j] - by * ex[j]
                if den != 0.0:
                    tau = (wx * ey[j] - wy * ex[j]) / den
                    u = (wx * by - wy * bx) / den
                    if 0.0 <= tau < hit and 0.0 <= u <= 1.0:
                        hit = tau
            sd = -math.sqrt(best_d2) if inside else math.sqrt(best_d2)
            if inside:
                g = enx[best_j] * bx + eny[best_j] * by
                g_alt = g_top[i] if g < 0.0 else g_tab[i]
            elif hit < math.inf and hit * drop[i] <= height:
                d_alt = r[i] - rho[i] - hit / run[i]
                g_alt = math.exp(-inv2s2 * d_alt * d_alt)
            else:
                g_alt = g_tab[i]
            z = sd / blur  # 0.5 (1 - tanh(z / 2)) = 1 / (1 + e^z), saturated beyond |z| = 40
            ptop = 0.0 if z > 40.0 else (1.0 if z < -40.0 else 1.0 / (1.0 + math.exp(z)))
            total -= math.log(ptop * g_top[i] + (1.0 - ptop) * g_alt + outlier)
        out[k] = total
    return out
