"""The exact limit surface of a pressure distribution (Goyal, Ruina and Papadopoulos 1991), for a disc
pusher with Coulomb friction: the support's friction summed over points instead of the ellipsoid.

The ellipsoidal model (`pushlab.models.limit_surface`) keeps one number of the pressure distribution,
c = mean |r|; the exact surface keeps its whole shape. Near pure translation along v^, for example,
the torque the support resists with per unit turn is integral p (r . v^)^2, not c^2: for a uniform
disc of radius R a quarter of R^2 against the ellipsoid's 4/9 R^2, and for an elongated object it
depends on the direction of motion, which the ellipsoid cannot express.

Physics and numerics (`pushlab.models.exact_limit_surface_kernel`): uniform pressure over the
support outline (default the pushed shape), sampled on a grid of about `support_points` cell centres
of equal weight; the contact is decided every step (sticking or sliding on the friction cone's edge)
by two monotone root solves; the pose follows by the midpoint rule in steps of `step` m of tip travel
and the tip is re-touched along the normal after each step, as in the ellipsoidal model. Only mu_p
of the parameters is used: the pressure fixes the centre of friction and the torque (tau, cof_x,
cof_y are ignored), and mu_s and mass drop out quasi-statically.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pushlab.errors import PushlabError
from pushlab.geometry import Polygon
from pushlab.models.base import Rollout, check_batch, expand, param_columns, starts_inside
from pushlab.params import PhysicalParams
from pushlab.push import DEFAULT_TIP_RADIUS

CONTACT_TOL = 1e-7  # m: a tip this close to the offset boundary counts as touching
SLIP_RULE_FRACTION = 0.05  # a re-touch larger than this fraction of the step counts as a correction


def uniform_support(outline, points: int) -> tuple[np.ndarray, np.ndarray]:
    """Uniform pressure over a simple outline (a Polygon or (V, 2) vertices, object frame, m; convex or
    not): the centres (N, 2) of a grid of about `points` near-square cells tiling the outline's bounding
    box, kept where inside, and equal weights (N,) summing to 1. The points are then shifted by the
    grid's sub-cell offset so that their mean is the outline's area centroid (the centre of friction of
    uniform pressure) exactly."""
    poly = outline if isinstance(outline, Polygon) else Polygon(outline, name="support")
    if not (int(points) == points and points >= 1):
        raise PushlabError(f"the support needs >= 1 grid point, got {points}")
    h = float(np.sqrt(poly.area / points))
    lo, hi = poly.vertices.min(axis=0), poly.vertices.max(axis=0)
    axes = []
    for k in range(2):
        count = max(int(round((hi[k] - lo[k]) / h)), 1)
        axes.append(lo[k] + (np.arange(count) + 0.5) * (hi[k] - lo[k]) / count)
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 2)
    inside = grid[poly.contains(grid)]
    if len(inside) == 0:
        raise PushlabError(f"the support {poly.name!r} is too thin for its grid: raise support_points")
    inside = inside + (poly.centroid - inside.mean(axis=0))
    return inside, np.full(len(inside), 1.0 / len(inside))


def pressure_cells(outline, cells: int, points: int) -> tuple[np.ndarray, np.ndarray]:
    """A piecewise-constant pressure basis over a simple outline (Polygon or (V, 2) vertices, object frame,
    m): the `uniform_support` points (N, 2) of about `points` points and a basis (N, K) whose column k
    spreads a unit of pressure evenly over the points of cell k of a cells x cells grid over the outline's
    bounding box (cells holding no point are dropped). The weights of coefficients q (K,) >= 0 are
    basis @ q; q proportional to each cell's point count is uniform pressure."""
    if not (int(cells) == cells and cells >= 1):
        raise PushlabError(f"the pressure grid needs >= 1 cell a side, got {cells}")
    pts, _ = uniform_support(outline, points)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    ij = np.clip(((pts - lo) / np.maximum(hi - lo, 1e-12) * cells).astype(int), 0, int(cells) - 1)
    cell = ij[:, 0] * int(cells) + ij[:, 1]
    used, index = np.unique(cell, return_inverse=True)
    basis = np.zeros((len(pts), len(used)))
    basis[np.arange(len(pts)), index] = 1.0
    return pts, basis / basis.sum(axis=0)


@dataclass(frozen=True)
class ExactLimitSurfaceModel:
    """Batched exact limit-surface model (see the module docstring).

    step: tip travel per midpoint step in contact (m); support_points: grid points of the support;
    support: optional Polygon or (V, 2) outline carrying the pressure (object frame, m; default the shape);
    pressure: optional (points (N, 2) object frame m, weights (N,) >= 0, not all 0) that replaces the
    uniform support (support and support_points are then ignored; the weights' scale drops out).
    """

    name: str = "limit-surface-exact"
    step: float = 0.002
    support_points: int = 400
    support: np.ndarray | None = None
    pressure: tuple | None = None

    def __post_init__(self):
        if not (np.isfinite(self.step) and self.step > 0):
            raise PushlabError(f"step must be a positive number of m, got {self.step}")
        if not (int(self.support_points) == self.support_points and self.support_points >= 1):
            raise PushlabError(f"support_points must be a whole number >= 1, got {self.support_points}")
        if self.pressure is not None:
            pts, weights = (np.asarray(a, float) for a in self.pressure)
            if (pts.ndim != 2 or pts.shape[1] != 2 or weights.shape != (len(pts),) or not np.all(np.isfinite(pts))
                    or not np.all(np.isfinite(weights)) or np.any(weights < 0) or weights.sum() <= 0):
                raise PushlabError("pressure must be points (N, 2) and finite weights (N,) >= 0 with a positive sum")

    def support_of(self, shape: Polygon) -> tuple[np.ndarray, np.ndarray]:
        """The support points (N, 2) (object frame, m) and their weights (N,) summing to 1 for `shape`."""
        if self.pressure is not None:
            pts, weights = (np.asarray(a, float) for a in self.pressure)
            return pts, weights / weights.sum()
        return uniform_support(shape if self.support is None else self.support, int(self.support_points))

    def rollout(self, shape: Polygon, poses, starts, directions, distances, params: PhysicalParams,
                tip_radius: float = DEFAULT_TIP_RADIUS, record_modes: bool = False) -> Rollout:
        """Push B objects: poses (B, 3) world (m, m, rad), tip starts (B, 2) world m, directions (B,) rad,
        distances (B,) m, params arrays of shape (B,) (only mu_p is used; inputs checked as every model's,
        `pushlab.models.base.check_batch`); `shape` a Polygon, convex or not."""
        from pushlab.models.exact_limit_surface_kernel import rollout_batch

        poses, starts, directions, distances = (np.ascontiguousarray(a) for a in check_batch(
            shape, poses, starts, directions, distances, params, tip_radius))
        n = len(starts)
        poses = expand(poses, n)
        verts = np.ascontiguousarray(shape.vertices, dtype=float)
        pts, weights = self.support_of(shape)
        mu = expand(param_columns(params, n)[1], n)
        out = np.empty((n, 3))
        slips = np.zeros(n, dtype=np.int64)
        n_modes = np.zeros(n, dtype=np.int64)
        cap = 2 * int(np.ceil(np.max(distances, initial=0.0) / self.step)) + 6 if record_modes else 0
        modes = np.full((n, cap), -1, dtype=np.int64)
        unfinished = rollout_batch(verts, np.ascontiguousarray(pts[:, 0]), np.ascontiguousarray(pts[:, 1]),
                                   np.ascontiguousarray(weights), poses, starts, directions, distances, mu,
                                   float(tip_radius), float(self.step), CONTACT_TOL, SLIP_RULE_FRACTION, out, slips,
                                   modes, n_modes, bool(record_modes))
        if unfinished:
            raise PushlabError("exact limit-surface integration did not finish: step too small for the push")
        if record_modes:
            modes = modes[:, :int(n_modes.max(initial=0))]
        return Rollout(poses=out, slip_rule_steps=slips, modes=modes if record_modes else None,
                       starts_inside=starts_inside(shape, poses, starts, tip_radius))
