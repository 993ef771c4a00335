"""The ellipsoidal limit-surface model of quasi-static pushing (Howe and Cutkosky 1996;
Lynch, Maekawa and Tanie 1992), for a disc pusher with Coulomb friction.

Frames and units: everything inside is in the object frame (m, rad), wrenches and
twists about the centre of friction (COF). The limit surface is the ellipsoid
(fx/f_max)^2 + (fy/f_max)^2 + (m/m_max)^2 = 1 with f_max = mu_s m g and
m_max = c f_max; the object's twist is along its normal, so up to a scale
v = f and omega = m / c^2. Only the ratio c (m) matters for the motion: mu_s and
mass scale every force alike and drop out quasi-statically.

c comes from the pressure over the support: c = integral p |r| dA / integral p dA
about the COF (uniform pressure by default), the usual ellipsoid fit. With
`torque_from="tau"` it comes instead from the parameter tau, read as in
`pushlab.params` (m_max = tau mu_s m g R, R the largest COF-to-vertex distance),
so c = tau R.

Reading of the integration (one line each, as DESIGN.md asks):
- The tip moves in steps of `step` (m); the contact mode is re-decided every step. With
  `exact` (the default) a contact on one edge, sticking or sliding, is instead integrated
  in its own two coordinates by Runge-Kutta segments under error control, and elsewhere a
  sticking contact is one closed-form segment until the tip's motion leaves the motion
  cone (`pushlab.models.limit_surface_kernel`).
- Before contact the object does not move; the moment of contact is found exactly.
- Contact point: the nearest boundary point to the tip centre; the normal turns
  continuously around a vertex (the disc rolls round the corner onto the next edge).
- Contact ends when the tip's motion relative to the object leaves the inward normal.
- After a pushing step the object is moved along the contact normal so the disc
  touches exactly (removes the integration's second-order drift; the tip never ends inside).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pushlab.errors import PushlabError
from pushlab.geometry import Polygon, perpendicular
from pushlab.models.base import (
    NO_CONTACT,
    SLIDING_LEFT,
    SLIDING_RIGHT,
    START_INSIDE_TOL,
    STICKING,
    Rollout,
    check_batch,
    expand,
    param_columns,
    starts_inside,
)
from pushlab.models.contact import first_contact_distance, nearest_boundary
from pushlab.params import PhysicalParams, distinct_points
from pushlab.push import DEFAULT_TIP_RADIUS

# A tip this close to the offset boundary (m) counts as touching.
CONTACT_TOL = 1e-7
# A re-projection larger than this fraction of the step counts as a no-penetration correction.
SLIP_RULE_FRACTION = 0.05

_GL_S = np.polynomial.legendre.leggauss(4)  # radial: integrand s^2 |.| (uniform) is exact with 4 points
_GL_T = np.polynomial.legendre.leggauss(16)  # along the edge: |a + t(b - a)| is smooth


def _cross(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def torque_ratio(support: np.ndarray, cof: np.ndarray, pressure=None) -> np.ndarray:
    """Ellipsoid ratio c = integral p|r| dA / integral p dA (m) about each COF.

    support: (V, 2) simple polygon (object frame, m; convex or not, either orientation);
    cof: (B, 2) centres of friction (object frame, m); pressure: None for uniform, else
    a function of object-frame points (..., 2) returning the pressure (any unit, >= 0).
    Numerical: the polygon is fanned into signed triangles (cof, v_i, v_i+1), each
    integrated with Gauss-Legendre in the Duffy coordinates (s, t), p = cof + s (a + t (b - a)).
    """
    support = np.asarray(support, float)
    cof = np.atleast_2d(np.asarray(cof, float))
    s_nodes, s_w = (0.5 * (_GL_S[0] + 1.0), 0.5 * _GL_S[1])
    t_nodes, t_w = (0.5 * (_GL_T[0] + 1.0), 0.5 * _GL_T[1])
    a = support[None, :, :] - cof[:, None, :]  # (B, V, 2)
    b = np.roll(support, -1, axis=0)[None, :, :] - cof[:, None, :]
    area2 = _cross(a, b)  # (B, V) twice the signed triangle areas
    # The edge's quadrature points a + t (b - a), x and y apart (B, V, T): a third of the time of (B, V, T, 2).
    edge_x = a[:, :, None, 0] + t_nodes * (b - a)[:, :, None, 0]
    edge_y = a[:, :, None, 1] + t_nodes * (b - a)[:, :, None, 1]
    edge_r = np.sqrt(edge_x * edge_x + edge_y * edge_y)
    if pressure is None:
        # p = 1: the radial integral of s^2 is 1/3 and of s is 1/2, in closed form.
        radial = edge_r @ t_w  # (B, V)
        num = np.sum(area2 * radial, axis=1) / 3.0
        den = np.sum(area2, axis=1) / 2.0
    else:
        edge_pt = np.stack([edge_x, edge_y], axis=-1)  # (B, V, T, 2)
        pts = cof[:, None, None, None, :] + s_nodes[None, None, None, :, None] * edge_pt[:, :, :, None, :]
        p = np.asarray(pressure(pts), float)  # (B, V, T, S)
        if np.any(p < 0) or not np.all(np.isfinite(p)):
            raise PushlabError("pressure must be finite and >= 0 over the support")
        r = s_nodes[None, None, None, :] * edge_r[..., None]
        w = t_w[:, None] * (s_w * s_nodes)[None, :]  # Jacobian s
        num = np.sum(area2 * np.einsum("bvts,ts->bv", p * r, w), axis=1)
        den = np.sum(area2 * np.einsum("bvts,ts->bv", p, w), axis=1)
    if np.any(np.abs(den) <= 0):
        raise PushlabError("the support carries no pressure: the limit surface is undefined")
    return num / den


def contact_twist(p, n_in, u, mu, c):
    """Quasi-static response of the object to one small pusher motion at a point contact.

    p: (B, 2) contact point relative to the COF; n_in: (B, 2) unit normal into the object;
    u: (B, 2) pusher displacement relative to the (still) object; mu: (B,) pusher friction;
    c: (B,) ellipsoid ratio m_max / f_max (m). All object frame, m.
    Returns twist (B, 3) as a displacement (dx, dy of the COF in m, dtheta in rad),
    the contact force direction (B, 2) scaled so that twist = (f, p x f / c^2), and the
    mode code (STICKING, SLIDING_LEFT, SLIDING_RIGHT, or NO_CONTACT when the tip leaves).
    SLIDING_LEFT: the pusher slides towards perp(n_in) (left of the push) along the object.
    """
    p, n_in, u = (np.asarray(x, float) for x in (p, n_in, u))
    mu, c2 = np.asarray(mu, float), np.asarray(c, float) ** 2
    q = perpendicular(p)  # contact-point velocity per unit rotation
    tang = perpendicular(n_in)
    f_left = n_in + mu[:, None] * tang
    f_right = n_in - mu[:, None] * tang

    def contact_velocity(f):
        omega = _cross(p, f) / c2
        return f + omega[:, None] * q

    v_left, v_right = contact_velocity(f_left), contact_velocity(f_right)
    un = np.sum(u * n_in, axis=-1)
    beyond_left = _cross(v_left, u) > 0.0
    beyond_right = _cross(u, v_right) > 0.0
    # Behind both edges (a motion cone opening past a half-turn, near-tangential pushes far from the
    # COF): the pusher slides along the object the way it moves, so that side's friction edge holds.
    both = beyond_left & beyond_right
    slides_left = np.sum(u * tang, axis=-1) > 0.0
    beyond_left, beyond_right = np.where(both, slides_left, beyond_left), np.where(both, ~slides_left, beyond_right)
    # Sticking: the contact point moves with the pusher, f = M^-1 u with M = I + q q^T / c^2.
    f_stick = u - q * (np.sum(q * u, -1) / (c2 + np.sum(p * p, -1)))[:, None]
    # Sliding: the force on the cone edge, scaled so the normal velocities match.
    f_edge = np.where(beyond_left[:, None], f_left, f_right)
    vn_edge = np.sum(contact_velocity(f_edge) * n_in, axis=-1)
    sliding = (beyond_left | beyond_right) & (vn_edge > 1e-12)
    scale = un / np.where(vn_edge > 1e-12, vn_edge, 1.0)
    force = np.where(sliding[:, None], f_edge * scale[:, None], f_stick)
    touching = un > 0.0
    force = np.where(touching[:, None], force, 0.0)
    twist = np.concatenate([force, (_cross(p, force) / c2)[:, None]], axis=1)
    mode = np.where(sliding, np.where(beyond_left, SLIDING_LEFT, SLIDING_RIGHT), STICKING)
    return twist, force, np.where(touching, mode, NO_CONTACT)


def _se2_step(twist):
    """Exact displacement (in the frame at the step's start) of a constant body twist (B, 3)."""
    vx, vy, w = twist[:, 0], twist[:, 1], twist[:, 2]
    small = np.abs(w) < 1e-9
    ws = np.where(small, 1.0, w)
    sin_w = np.where(small, 1.0 - w * w / 6.0, np.sin(w) / ws)
    cos_w = np.where(small, w / 2.0, (1.0 - np.cos(w)) / ws)
    return np.stack([sin_w * vx - cos_w * vy, cos_w * vx + sin_w * vy], axis=1)


def _rot(theta):
    c, s = np.cos(theta), np.sin(theta)
    return np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)  # (B, 2, 2)


@dataclass(frozen=True)
class LimitSurfaceModel:
    """Batched ellipsoidal limit-surface model (see the module docstring).

    step: tip travel per integration step (m) with exact=False; slide_step: tip travel per
    midpoint-rule sliding step (m) with exact=True (near corners and the ends of slides); exact:
    integrate contacts on an edge by Runge-Kutta segments, sticking elsewhere in closed form
    (see `limit_surface_kernel`);
    torque_from: "pressure" (c from the pressure over the support, tau ignored) or "tau" (c = tau R); support: optional
    (V, 2) outline carrying the pressure (object frame, m; default the shape itself);
    pressure: optional pressure function of object-frame points (default uniform).
    """

    name: str = "limit-surface"
    step: float = 0.0005
    exact: bool = True
    slide_step: float = 0.002
    torque_from: str = "pressure"
    support: np.ndarray | None = None
    pressure: object = None

    def __post_init__(self):
        for label in ("step", "slide_step"):
            value = getattr(self, label)
            if not (np.isfinite(value) and value > 0):
                raise PushlabError(f"{label} must be a positive number of m, got {value}")
        if self.torque_from not in ("pressure", "tau"):
            raise PushlabError(f"torque_from must be 'pressure' or 'tau', got {self.torque_from!r}")

    def ratio(self, shape: Polygon, cof: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """The ellipsoid ratio c (m) for each COF (B, 2) and tau (B,)."""
        support = shape.vertices if self.support is None else np.asarray(self.support, float)
        if self.torque_from == "tau":
            radius = np.max(np.linalg.norm(support[None] - cof[:, None], axis=-1), axis=1)
            return np.asarray(tau, float) * radius
        # The ratio depends only on the COF: compute it once per distinct COF.
        unique, inverse = distinct_points(cof)
        return torque_ratio(support, unique, self.pressure)[inverse]

    def _inputs(self, shape: Polygon, poses, starts, directions, distances, params: PhysicalParams,
                tip_radius: float):
        """Validated inputs: poses (B, 3), starts (B, 2), directions (B,), distances (B,), cof (B, 2),
        c (B,) and mu_p (B,) as float arrays; raises PushlabError on bad input."""
        poses, starts, directions, distances = check_batch(shape, poses, starts, directions, distances, params,
                                                           tip_radius)
        n = len(starts)
        poses = expand(poses, n)
        _, mu_p, tau, _, cof_x, cof_y = (expand(column, n) for column in param_columns(params, n))
        cof = np.empty((n, 2))
        cof[:, 0], cof[:, 1] = cof_x, cof_y
        c = self.ratio(shape, cof, tau)
        if np.any(~np.isfinite(c) | (c <= 0)):
            raise PushlabError("torque ratio must be > 0: tau must be > 0 with torque_from='tau'")
        mu = mu_p
        return poses, starts, directions, distances, cof, c, mu

    def rollout(self, shape: Polygon, poses, starts, directions, distances, params: PhysicalParams,
                tip_radius: float = DEFAULT_TIP_RADIUS, record_modes: bool = False) -> Rollout:
        """Push B objects: poses (B, 3) world (m, m, rad), tip starts (B, 2) world m,
        directions (B,) rad, distances (B,) m, params arrays of shape (B,).

        Runs the compiled kernel (`pushlab.models.limit_surface_kernel`, on `pushlab.models.threads`'s
        threads): with `exact` (default) a contact on an edge is integrated by Runge-Kutta segments,
        sticking elsewhere in closed form, sliding elsewhere by the midpoint rule in steps of `slide_step`;
        with exact=False it is the fixed-step integration of `rollout_numpy`, to round-off.
        Modes are recorded one per integration segment (a closed-form sticking segment counts once)."""
        from pushlab.models.limit_surface_kernel import rollout_batch
        from pushlab.models.threads import run_chunked

        poses, starts, directions, distances, cof, c, mu = self._inputs(
            shape, poses, starts, directions, distances, params, tip_radius)
        n = len(poses)
        out = np.empty((n, 3))
        slips = np.zeros(n, dtype=np.int64)
        n_modes = np.zeros(n, dtype=np.int64)
        inside = np.zeros(n, dtype=np.bool_)
        finest = min(self.step, self.slide_step)
        cap = 2 * int(np.ceil(np.max(distances, initial=0.0) / finest)) + 6 if record_modes else 0
        modes = np.full((n, cap), -1, dtype=np.int64)
        verts = np.ascontiguousarray(shape.vertices, dtype=float)
        poses, starts, directions, distances, mu, c = (np.ascontiguousarray(a) for a in
                                                       (poses, starts, directions, distances, mu, c))
        cof_x, cof_y = np.ascontiguousarray(cof[:, 0]), np.ascontiguousarray(cof[:, 1])

        def push(lo, hi):
            return rollout_batch(verts, poses[lo:hi], starts[lo:hi], directions[lo:hi], distances[lo:hi], mu[lo:hi],
                                 c[lo:hi], cof_x[lo:hi], cof_y[lo:hi], float(tip_radius), float(self.step),
                                 float(self.slide_step), bool(self.exact), CONTACT_TOL, SLIP_RULE_FRACTION,
                                 START_INSIDE_TOL, out[lo:hi], slips[lo:hi], inside[lo:hi], modes[lo:hi],
                                 n_modes[lo:hi], bool(record_modes))

        unfinished = sum(run_chunked(n, push))
        if unfinished:
            raise PushlabError("limit-surface integration did not finish: step too small for the push")
        if record_modes:
            used = int(n_modes.max(initial=0))
            if used > cap:
                raise RuntimeError(f"mode record overflow: {used} segments > {cap}")
            modes = modes[:, :used]
        if not shape.is_convex:  # the kernel's signed distance is a convex polygon's
            inside = starts_inside(shape, poses, starts, tip_radius)
        return Rollout(poses=out, slip_rule_steps=slips, modes=modes if record_modes else None,
                       starts_inside=inside)

    def rollout_numpy(self, shape: Polygon, poses, starts, directions, distances, params: PhysicalParams,
                      tip_radius: float = DEFAULT_TIP_RADIUS, record_modes: bool = False) -> Rollout:
        """The numpy oracle of `rollout` (fixed steps of `step`, vectorised over the batch, slow):
        same inputs and units. `rollout` with exact=False agrees with it to round-off."""
        poses, starts, directions, distances, cof, c, mu = self._inputs(
            shape, poses, starts, directions, distances, params, tip_radius)
        n = len(poses)
        verts = shape.vertices
        direction = np.stack([np.cos(directions), np.sin(directions)], axis=1)

        pose = poses.copy()
        travelled = np.zeros(n)
        slips = np.zeros(n, dtype=int)
        modes: list[np.ndarray] = []

        # Free motion up to the first contact, found exactly (the object is still).
        local_start = np.einsum("bji,bj->bi", _rot(pose[:, 2]), starts - pose[:, :2])
        local_dir = np.einsum("bji,bj->bi", _rot(pose[:, 2]), direction)
        hit = first_contact_distance(verts, local_start, local_dir, distances, tip_radius)
        travelled = np.where(np.isfinite(hit), hit, distances)
        if record_modes:
            modes.append(np.full(n, NO_CONTACT))

        max_iter = int(np.ceil(np.max(distances, initial=0.0) / self.step)) * 3 + 10
        for _ in range(max_iter):
            active = travelled < distances - 1e-12
            if not np.any(active):
                break
            idx = np.nonzero(active)[0]
            step = np.minimum(self.step, distances[idx] - travelled[idx])
            rot = _rot(pose[idx, 2])
            tip_world = starts[idx] + travelled[idx, None] * direction[idx]
            tip = np.einsum("bji,bj->bi", rot, tip_world - pose[idx, :2])
            dir_local = np.einsum("bji,bj->bi", rot, direction[idx])
            closest, sdist, normal, _ = nearest_boundary(verts, tip)
            gap = sdist - tip_radius
            u = dir_local * step[:, None]
            twist, _, mode = contact_twist(closest - cof[idx], -normal, u, mu[idx], c[idx])
            pushing = (gap <= CONTACT_TOL) & (mode != NO_CONTACT)
            mode = np.where(pushing, mode, NO_CONTACT)

            # Free tips move to the end of the step or to the next contact, whichever is first.
            free = ~pushing
            advance = step.copy()
            if np.any(free):
                f = np.nonzero(free)[0]
                reach = first_contact_distance(verts, tip[f], dir_local[f], step[f], tip_radius)
                # A tip already touching but leaving has reach 0: let it leave the whole step.
                reach = np.where(reach <= 0.0, step[f], reach)
                advance[f] = np.minimum(step[f], reach)

            # Pushing tips: move the object by the twist (exact SE(2) motion about the COF).
            p_idx = idx[pushing]
            if len(p_idx):
                tw = twist[pushing]
                theta0 = pose[p_idx, 2]
                cof_world0 = pose[p_idx, :2] + np.einsum("bij,bj->bi", _rot(theta0), cof[p_idx])
                cof_world = cof_world0 + np.einsum("bij,bj->bi", _rot(theta0), _se2_step(tw))
                theta = theta0 + tw[:, 2]
                origin = cof_world - np.einsum("bij,bj->bi", _rot(theta), cof[p_idx])
                # Re-establish exact touching along the contact normal (no penetration, no drift).
                tip_end = tip_world[pushing] + advance[pushing, None] * direction[p_idx]
                rot_new = _rot(theta)
                local = np.einsum("bji,bj->bi", rot_new, tip_end - origin)
                _, sd, nrm, _ = nearest_boundary(verts, local)
                err = sd - tip_radius
                origin = origin + err[:, None] * np.einsum("bij,bj->bi", rot_new, nrm)
                slips[p_idx] += np.abs(err) > SLIP_RULE_FRACTION * step[pushing]
                pose[p_idx, :2] = origin
                pose[p_idx, 2] = theta
            travelled[idx] += advance
            if record_modes:
                row = np.full(n, -1)
                row[idx] = mode
                modes.append(row)
        else:
            raise PushlabError("limit-surface integration did not finish: step too small for the push")

        out_modes = np.stack(modes, axis=1) if record_modes else None
        return Rollout(poses=pose, slip_rule_steps=slips, modes=out_modes)
