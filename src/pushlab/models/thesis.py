"""The thesis's quasi-static push model (Chapter 2), batched over pushes x parameters.

Readings of the thesis where it is loose (each tested in tests/models):
- A push is integrated in steps of DEFAULT_STEP (1 mm) of tip travel while in
  contact, re-deciding the state (Alg 2.1) at each; free motion is one exact
  jump to the moment of contact; around a corner the contact follows the
  boundary offset by the tip radius; contact ends when the tip separates or
  moves tangentially away (then the box stays).
- G is the centre of friction (cof_x, cof_y in the object frame); forces act at
  the contact point on the box, the kinematics move the tip centre.
- f_ROTATING's sign: we take the one that makes the frictional torque oppose
  the turn the push drives about G. Read literally with a right-handed cross
  product, the printed formula gives the opposite sign, which would turn the
  box against the voting theorem.
- Cone edges (Alg 2.1): an edge qualifies when f_dir . CC' > 0 and it has a
  positive component against f_MAX; of those the smaller force wins, the edge
  rotated +atan(mu) on a tie. With f_ROTATING = 0 (tau = 0, or a push line
  through G) and f_0 outside the cone, the state is ROTATION_ONLY: there is no
  torque to oppose.
- ROTATION_ONLY: the box turns about G by the angle that keeps the tip on the
  contact edge's offset line (2.1.2, Fig 2-6); TRANSLATION_AND_ROTATION moves G
  along CG and turns about it (Fig 2-9); the sign of both comes from the
  voting theorem (2.1.3), a tie meaning no rotation.
- No-penetration rule: when the state (RESTING above all) would leave the tip
  inside the box, the box is moved along the contact normal by the depth, so
  the tip slips along the edge. `Rollout.slip_rule_steps` counts the steps where
  this moved the box by more than PENETRATION_COUNT_TOL.
- tau is the fraction of mu_s m g R, R the largest distance from the centre of
  friction to a vertex (see pushlab.params).
"""

from __future__ import annotations

import numpy as np

from pushlab.geometry import Polygon, wrap_angle
from pushlab.models.base import (
    NO_CONTACT,
    RESTING,
    ROTATION_ONLY,
    TRANSLATION_AND_ROTATION,
    TRANSLATION_ONLY,
    Rollout,
)
from pushlab.models.contact import first_contact_distance, nearest_boundary
from pushlab.params import GRAVITY, PhysicalParams
from pushlab.push import DEFAULT_TIP_RADIUS

DEFAULT_STEP = 0.001  # m of tip travel per integration step in contact
CONTACT_TOL = 1e-9  # m: a tip centre this close to the offset boundary is in contact
PENETRATION_COUNT_TOL = 1e-6  # m: smaller corrections are round-off, not counted


def _cross(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _dot(a, b):
    return np.sum(a * b, axis=-1)


def _rot(v, angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.stack([c * v[..., 0] - s * v[..., 1], s * v[..., 0] + c * v[..., 1]], axis=-1)


def _norm(v):
    return np.hypot(v[..., 0], v[..., 1])


def _cone_edge_force(f_max, e1, e2, cc):
    """Alg 2.1's cone-edge force opposing f_max, (B, 2), and whether one exists (B,)."""
    m = _norm(f_max)
    safe_m = np.where(m > 0, m, 1.0)
    c1, c2 = -_dot(e1, f_max) / safe_m, -_dot(e2, f_max) / safe_m
    ok1 = (_dot(e1, cc) > 0.0) & (c1 > 1e-12)
    ok2 = (_dot(e2, cc) > 0.0) & (c2 > 1e-12)
    mag1 = m / np.where(ok1, c1, 1.0)
    mag2 = m / np.where(ok2, c2, 1.0)
    use1 = ok1 & (~ok2 | (mag1 <= mag2))
    f = np.where(use1[:, None], e1 * mag1[:, None], e2 * mag2[:, None])
    return f, ok1 | ok2


def contact_force_state(f_sliding, f_rotating, cc, n_in, mu_p):
    """Algorithm 2.1, batched: the state code (B,) for contact steps cc with inward normals n_in."""
    f0 = -(f_sliding + f_rotating)
    half = np.arctan(mu_p)
    in_cone = _dot(f0, n_in) >= _norm(f0) * np.cos(half)
    e1, e2 = _rot(n_in, half), _rot(n_in, -half)
    f, ok = _cone_edge_force(f_rotating, e1, e2, cc)
    rot_only = (_norm(f_rotating) == 0.0) | (ok & (_norm(f + f_rotating) < _norm(f_sliding)))
    f, ok = _cone_edge_force(f_sliding, e1, e2, cc)
    trans_only = ok & (_norm(f + f_sliding) < _norm(f_rotating))
    return np.select([in_cone, rot_only, trans_only], [TRANSLATION_AND_ROTATION, ROTATION_ONLY, TRANSLATION_ONLY],
                     RESTING)


class ThesisModel:
    """Chapter 2's model: Alg 2.1 state per step, 2.1.2 kinematics, voting-theorem rotation sense."""

    name = "thesis"

    def __init__(self, step: float = DEFAULT_STEP):
        self.step = step

    def rollout(self, shape: Polygon, poses, starts, directions, distances, params: PhysicalParams,
                tip_radius: float = DEFAULT_TIP_RADIUS, record_modes: bool = False) -> Rollout:
        """Push B objects; see `pushlab.models.base.PushModel.rollout` (SI units, world frame)."""
        verts = shape.vertices
        pose = np.array(poses, dtype=float, copy=True).reshape(-1, 3)
        n = len(pose)
        tip = np.array(starts, dtype=float, copy=True).reshape(n, 2)
        u_all = np.stack([np.cos(directions), np.sin(directions)], axis=-1).reshape(n, 2)
        remaining = np.array(distances, dtype=float, copy=True).reshape(n)
        prm = params.as_arrays(n)
        cof_all = np.stack([prm.cof_x, prm.cof_y], axis=-1)
        r_max_all = np.max(np.linalg.norm(verts[None] - cof_all[:, None], axis=-1), axis=1)
        weight_all = prm.mu_s * prm.mass * GRAVITY
        r = tip_radius
        slips = np.zeros(n, dtype=int)
        history = []
        while True:
            idx = np.nonzero(remaining > 1e-12)[0]
            if len(idx) == 0:
                break
            codes = np.full(n, -1, dtype=np.int8)
            th = pose[idx, 2]
            p, u, rem = tip[idx], u_all[idx], remaining[idx]
            pl = _rot(p - pose[idx, :2], -th)
            _, sd, nl, _ = nearest_boundary(verts, pl)

            # Free motion: one exact jump to the moment of contact (or to the end).
            free = sd > r + CONTACT_TOL
            if np.any(free):
                f_idx = idx[free]
                travel = np.minimum(
                    first_contact_distance(verts, pl[free], _rot(u[free], -th[free]), rem[free], r), rem[free])
                tip[f_idx] += u[free] * travel[:, None]
                remaining[f_idx] -= travel
                codes[f_idx] = NO_CONTACT

            touching = ~free
            h = np.minimum(self.step, rem)
            cc = u * h[:, None]
            n_out = _rot(nl, th)
            leaving = touching & (_dot(u, -n_out) <= 0.0)
            if np.any(leaving):
                l_idx = idx[leaving]
                tip[l_idx] += cc[leaving]
                remaining[l_idx] -= h[leaving]
                codes[l_idx] = NO_CONTACT

            push = touching & ~leaving
            if np.any(push):
                k = idx[push]
                self._contact_step(verts, pose, tip, remaining, slips, codes, k, cc[push], h[push], n_out[push],
                                   cof_all[k], r_max_all[k], weight_all[k], prm.tau[k], prm.mu_p[k], r)
            if record_modes:
                history.append(codes)
        pose[:, 2] = wrap_angle(pose[:, 2])
        modes = np.stack(history, axis=1) if record_modes and history else (
            np.full((n, 0), -1, np.int8) if record_modes else None)
        return Rollout(poses=pose, slip_rule_steps=slips, modes=modes)

    @staticmethod
    def _contact_step(verts, pose, tip, remaining, slips, codes, k, cc, h, n, cof, r_max, weight, tau, mu_p, r):
        """One step of tip travel cc (B, 2) for the pushes k in contact; updates arrays in place."""
        x, y, th = pose[k, 0], pose[k, 1], pose[k, 2]
        p = tip[k]
        origin = np.stack([x, y], axis=-1)
        n_in = -n
        g = origin + _rot(cof, th)
        gc = p - r * n - g
        l_gc = _norm(gc)
        tiny = l_gc <= 1e-12
        g_hat = np.where(tiny[:, None], n, gc / np.where(tiny, 1.0, l_gc)[:, None])
        l_gc = np.maximum(l_gc, 1e-12)
        f_sliding_p = g_hat * weight[:, None]
        f_sliding = np.where((_dot(f_sliding_p, cc) <= 0.0)[:, None], f_sliding_p, -f_sliding_p)
        f_rotating_p = np.stack([g_hat[:, 1], -g_hat[:, 0]], -1) * (tau * weight * r_max / l_gc)[:, None]
        f_rotating = f_rotating_p * -np.sign(_cross(gc, f_rotating_p) * _cross(gc, cc))[:, None]
        state = contact_force_state(f_sliding, f_rotating, cc, n_in, mu_p)
        half = np.arctan(mu_p)
        vote = np.sign(np.sign(_cross(gc, cc)) + np.sign(_cross(gc, _rot(n_in, half)))
                       + np.sign(_cross(gc, _rot(n_in, -half))))

        # TRANSLATION_AND_ROTATION (Fig 2-9): G moves along CG, the box turns about it.
        cg = g - p
        l_cg = _norm(cg)
        cos_a = _dot(cg, cc) / (l_cg * h)
        sin_a = _cross(cg, cc) / (l_cg * h)
        l_cg_new = h * cos_a + np.sqrt(np.maximum(l_cg**2 - (h * sin_a) ** 2, 0.0))
        g_tr = p + cg * (l_cg_new / l_cg)[:, None]
        v1, v2 = p - g_tr, p + cc - g_tr
        ang_tr = vote * np.arccos(np.clip(_dot(v1, v2) / (_norm(v1) * _norm(v2)), -1.0, 1.0))

        # ROTATION_ONLY (Fig 2-6): turn about G keeping the tip on the edge's offset line.
        h_line = _dot(p - g, n)
        s0 = np.where(_cross(n, p - g) >= 0.0, 1.0, -1.0)
        q = p + cc - g
        phi = np.arctan2(_cross(n, q), _dot(n, q))
        ang_rot = vote * np.abs(wrap_angle(phi - s0 * np.arccos(np.minimum(h_line / _norm(q), 1.0))))

        is_tr = (state == TRANSLATION_AND_ROTATION)[:, None]
        is_t = (state == TRANSLATION_ONLY)[:, None]
        g_new = np.where(is_tr, g_tr, np.where(is_t, g + cc, g))
        ang = np.select([state == TRANSLATION_AND_ROTATION, state == ROTATION_ONLY], [ang_tr, ang_rot], 0.0)
        origin = g_new + _rot(origin - g, ang)
        th = th + ang
        p = p + cc

        # No-penetration rule (module docstring).
        _, sd, nl, _ = nearest_boundary(verts, _rot(p - origin, -th))
        depth = np.maximum(r - sd, 0.0)
        origin = origin - _rot(nl, th) * depth[:, None]
        slips[k] += depth > PENETRATION_COUNT_TOL

        pose[k, 0], pose[k, 1], pose[k, 2] = origin[:, 0], origin[:, 1], th
        tip[k] = p
        remaining[k] -= h
        codes[k] = state
