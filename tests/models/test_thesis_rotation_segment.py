"""ROTATION_ONLY as exact segments: the turn about G that keeps the tip on its line, for any travel.

With the tip's offset w along the edge from G's foot and h its distance from G, w(s)^2 = |p + u s - G|^2 - h^2,
so the box's turn after any tip travel is known in closed form and a stretch of ROTATION_ONLY is one
segment, to the edge's end, G's foot, the tip's closest approach to G, the push's end or the first change
of state or of the push's signs (bisection to ROTATION_TOL). On a convex outline only: a non-convex one
keeps the 1 mm steps, which the fine-step comparison below uses.
"""

from __future__ import annotations

import math

import numpy as np

from pushlab.models.base import ROTATION_ONLY
from pushlab.models.reference import _cone_edges, _push_signs, contact_state, rotation_holds, rotation_segment
from pushlab.models.thesis import ThesisModel
from tests.models.test_thesis_slip_segment import BOX, NOTCHED, R, _face_pushes, _pose_error


def _turned(v, a):
    c, s = math.cos(a), math.sin(a)
    return (c * v[0] - s * v[1], s * v[0] + c * v[1])


def _random_rotations(n, seed):
    """Contacts of the tip on the -x face's offset line of the 0.10 x 0.15 box at the origin, random G,
    push directions and parameters; those Alg 2.1 puts in ROTATION_ONLY with the vote turning the tip's way."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        g = (rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02))
        p = (-0.05 - R, rng.uniform(-0.07, 0.07))
        u = _turned((1.0, 0.0), rng.uniform(-1.2, 1.2))
        weight, mu_p = rng.uniform(0.2, 4.0), rng.uniform(0.0, 1.2)
        torque = rng.uniform(0.0, 1.0) * weight * 0.09
        n_out = (-1.0, 0.0)
        gc = (p[0] + R - g[0], p[1] - g[1])
        if contact_state(gc, n_out, u, weight, torque, mu_p) != ROTATION_ONLY:
            continue
        e1, e2 = _cone_edges(n_out, mu_p)
        side = 1.0 if (p[1] - g[1]) * -1.0 >= 0.0 else -1.0  # t = (-n_y, n_x) = (0, -1)
        l_gc = math.hypot(*gc)
        signs = _push_signs((gc[0] / l_gc, gc[1] / l_gc), u, e1, e2)
        vote = np.sign(np.sign(signs[1]) + np.sign(signs[4]) + np.sign(signs[5]))
        if vote == side and all(s != 0.0 for s in signs):
            out.append((p, g, u, weight, torque, mu_p))
    return out


def test_rotation_only_holds_on_one_interval_per_sign_pattern():
    """Along the exact path, ROTATION_ONLY with the start's signs, once lost, does not come back while the
    tip stays on the edge, on its side of G's foot and short of its closest approach to G (the limits of one
    segment): so checking a segment's end suffices."""
    cases = _random_rotations(3000, 5)
    assert len(cases) > 300
    n_out, t = (-1.0, 0.0), (0.0, -1.0)
    changed = 0
    for p, g, u, weight, torque, mu_p in cases:
        q0 = (p[0] - g[0], p[1] - g[1])
        h = q0[0] * n_out[0] + q0[1] * n_out[1]
        w0 = q0[0] * t[0] + q0[1] * t[1]
        side = 1.0 if w0 >= 0.0 else -1.0
        w_lo, w_hi = sorted((y - g[1]) * t[1] for y in (-0.075, 0.075))
        closest = -(q0[0] * u[0] + q0[1] * u[1])  # travel to the closest approach to G
        path = (q0, u, t, n_out, h, side, R)
        l_gc = math.hypot(w0, h - R)
        g_hat = ((w0 * t[0] + (h - R) * n_out[0]) / l_gc, (w0 * t[1] + (h - R) * n_out[1]) / l_gc)
        signs = _push_signs(g_hat, u, *_cone_edges(n_out, mu_p))
        lost = False
        for s in np.linspace(0.0, 0.05, 501)[1:]:
            q = (q0[0] + u[0] * s, q0[1] + u[1] * s)
            w_sq = q[0] ** 2 + q[1] ** 2 - h * h
            if w_sq <= 0.0 or not (w_lo < side * math.sqrt(w_sq) < w_hi) or 0.0 < closest <= s:
                break
            holds = rotation_holds(s, signs, path, weight, torque, mu_p)
            assert not (lost and holds), (p, g, u, weight, torque, mu_p, s)
            if not holds and not lost:
                lost, changed = True, changed + 1
    assert changed > 30  # many of them do change on the way


def test_a_rotation_segment_keeps_the_tip_on_its_line():
    """After the segment the tip lies on the turned edge's offset line, as far from G as it started, and
    within the edge."""
    checked = 0
    for p, g, u, weight, torque, mu_p in _random_rotations(400, 6):
        segment = rotation_segment(p, g, (-1.0, 0.0), u, [(-0.05, 0.075), (-0.05, -0.075)], 0.04, R, weight,
                                   torque, mu_p)
        if segment is None:
            continue
        travel, turn = segment
        assert 0.0 < travel <= 0.04
        n_new, t_new = _turned((-1.0, 0.0), turn), _turned((0.0, -1.0), turn)
        tip = (p[0] + u[0] * travel - g[0], p[1] + u[1] * travel - g[1])
        assert abs(n_new[0] * tip[0] + n_new[1] * tip[1] - (g[0] - p[0])) < 1e-12
        w = t_new[0] * tip[0] + t_new[1] * tip[1]  # the tip's place along the turned edge, from G's foot
        ends = sorted(g[1] - y for y in (-0.075, 0.075))  # the edge's ends along t = (0, -1)
        assert ends[0] - 1e-12 <= w <= ends[1] + 1e-12
        checked += 1
    assert checked > 20


def test_rotation_segments_are_the_limit_of_fine_steps():
    """Exact segments against 0.01 mm steps of the rotation (the notched box, every state at 0.01 mm; both
    runs step the other states at 0.01 mm): within 0.05 mm and 0.1 deg on every push that turns in
    ROTATION_ONLY, 0.003 mm on average (measured: 0.009 mm, 0.024 deg, 0.0006 mm); 1 mm steps of the
    rotation are over ten times further off on average."""
    poses, starts, dirs, dists, params = _face_pushes(300, 11)
    exact = ThesisModel(step=1e-5).rollout(BOX, poses, starts, dirs, dists, params, R, record_modes=True)
    stepped = ThesisModel(step=1e-5).rollout(NOTCHED, poses, starts, dirs, dists, params, R)
    coarse = ThesisModel().rollout(NOTCHED, poses, starts, dirs, dists, params, R)
    turned = np.any(exact.modes == ROTATION_ONLY, axis=1)
    assert turned.sum() > 50
    pos, ang = _pose_error(exact.poses, stepped.poses)
    assert pos[turned].max() < 5e-5 and ang[turned].max() < math.radians(0.1)
    assert pos[turned].mean() < 3e-6
    pos_coarse, _ = _pose_error(coarse.poses, stepped.poses)
    assert pos_coarse[turned].mean() > 10 * pos[turned].mean()
