"""The thesis model (Chapter 2) for one push, in plain scalar Python: the oracle.

It follows Algorithm 2.1 and the kinematics of 2.1.2 line by line, with the
readings documented in `pushlab.models.thesis` (which is the same model, both
readings of TRANSLATION_ONLY, batched in a compiled kernel). Tests check the batched model against this one to 1e-9;
the benchmark uses it as the yardstick.
"""

from __future__ import annotations

import math

import numpy as np

from pushlab.geometry import Polygon
from pushlab.models.base import (
    NO_CONTACT,
    RESTING,
    ROTATION_ONLY,
    TRANSLATION_AND_ROTATION,
    TRANSLATION_ONLY,
)
from pushlab.models.thesis import (
    CONTACT_TOL,
    DEFAULT_STEP,
    EDGE_MARGIN,
    PENETRATION_COUNT_TOL,
    ROTATION_TOL,
    SLIP_TOL,
    TURN_TOL,
)
from pushlab.models.thesis_kernel import count_steps  # bookkeeping only: how many 1 mm steps to record
from pushlab.params import GRAVITY


def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1])


def _add(a, b):
    return (a[0] + b[0], a[1] + b[1])


def _scale(a, k):
    return (a[0] * k, a[1] * k)


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1]


def _cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


def _norm(a):
    return math.hypot(a[0], a[1])


def _rot(a, angle):
    c, s = math.cos(angle), math.sin(angle)
    return (c * a[0] - s * a[1], s * a[0] + c * a[1])


def _sign(x):
    return 1.0 if x > 0 else (-1.0 if x < 0 else 0.0)


def tractrix_travel(psi0, length, remaining, turn):
    """Tip travel (m) of one TRANSLATION_AND_ROTATION segment: until the tractrix at rod length `length` (m)
    has turned `turn` (rad) from psi0 (rad), at most what is left; all of it when psi0 + turn reaches pi."""
    if psi0 + turn >= math.pi:
        return remaining
    return min(length * math.log(math.tan(0.5 * (psi0 + turn)) / math.tan(0.5 * psi0)), remaining)


def turn_to_line(v, d, sense):
    """The turn (rad, in [0, pi]) in `sense` (+1 counter-clockwise, -1 clockwise) that brings unit vector v
    onto the line along unit vector d; 0 when v lies on it to round-off (its sign may flip at once)."""
    if abs(_cross(v, d)) <= 1e-12:
        return 0.0
    beta = math.atan2(sense * _cross(v, d), _dot(v, d))
    return beta if beta > 0.0 else beta + math.pi


def _wrap(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def nearest_boundary(vertices, p):
    """Closest boundary point, signed distance and outward normal of point p (object frame), and the index
    of the edge whose own normal that is (None when it points from a vertex); any simple counter-clockwise
    polygon (inside by the crossing number of a ray along +x)."""
    n_v = len(vertices)
    best = None
    inside = False
    for i in range(n_v):
        a, b = vertices[i], vertices[(i + 1) % n_v]
        ab = _sub(b, a)
        edge_n = (ab[1] / _norm(ab), -ab[0] / _norm(ab))
        if (a[1] > p[1]) != (b[1] > p[1]) and a[0] + (p[1] - a[1]) * ab[0] / ab[1] > p[0]:
            inside = not inside
        t = min(max(_dot(_sub(p, a), ab) / _dot(ab, ab), 0.0), 1.0)
        q = _add(a, _scale(ab, t))
        d = _norm(_sub(p, q))
        if best is None or d < best[1]:
            best = (q, d, edge_n, t, i)
    q, d, edge_n, t, i = best
    if inside or 0.0 < t < 1.0 or d <= 1e-12:
        normal, edge = edge_n, i
    else:
        normal, edge = _scale(_sub(p, q), 1.0 / d), None
    return q, (-d if inside else d), normal, edge


def first_contact_distance(vertices, s, d, max_dist, r):
    """Travel of the tip centre from s along unit d until the disc touches; inf if beyond max_dist."""
    if nearest_boundary(vertices, s)[1] <= r + 1e-12:
        return 0.0
    best = math.inf
    n_v = len(vertices)
    for i in range(n_v):
        a, b = vertices[i], vertices[(i + 1) % n_v]
        ab = _sub(b, a)
        n = (ab[1] / _norm(ab), -ab[0] / _norm(ab))
        dn = _dot(d, n)
        if dn < -1e-15:  # an offset edge, met from outside
            a_off = _add(a, _scale(n, r))
            t = _dot(_sub(a_off, s), n) / dn
            u = _dot(_sub(_add(s, _scale(d, t)), a_off), ab) / _dot(ab, ab)
            if t >= 0.0 and 0.0 <= u <= 1.0:
                best = min(best, t)
        rel = _sub(s, a)  # the arc of radius r around vertex a
        bb = _dot(rel, d)
        disc = bb * bb - (_dot(rel, rel) - r * r)
        if disc >= 0.0:
            root = -bb - math.sqrt(disc)
            if root >= 0.0:
                best = min(best, root)
    return best if best <= max_dist else math.inf


def _cone_edge_force(f_max, edges, cc):
    """Alg 2.1 "get friction cone edge based on f_MAX": the smaller consistent edge force, or None."""
    m = _norm(f_max)
    best = None
    for e in edges:
        if _dot(e, cc) <= 0.0:  # the pusher can only push within +-90 deg of its motion
            continue
        c = -_dot(e, f_max) / m
        if c <= 1e-12:
            continue
        if best is None or m / c < best[0]:
            best = (m / c, e)
    return None if best is None else _scale(best[1], best[0])


def contact_force_state(f_sliding, f_rotating, cc, n_in, mu_p):
    """Algorithm 2.1: the motion state for contact step cc with inward normal n_in."""
    f0 = _scale(_add(f_sliding, f_rotating), -1.0)
    half = math.atan(mu_p)
    if _dot(f0, n_in) >= _norm(f0) * math.cos(half):
        return TRANSLATION_AND_ROTATION
    edges = (_rot(n_in, half), _rot(n_in, -half))
    if _norm(f_rotating) == 0.0:  # no torque to oppose: turning costs nothing
        return ROTATION_ONLY
    f = _cone_edge_force(f_rotating, edges, cc)
    if f is not None:
        f_par = _add(f, f_rotating)
        if _norm(f_par) < _norm(f_sliding):
            return ROTATION_ONLY
    f = _cone_edge_force(f_sliding, edges, cc)
    if f is not None:
        f_perp = _add(f, f_sliding)
        if _norm(f_perp) < _norm(f_rotating):
            return TRANSLATION_ONLY
    return RESTING


def slip_travel(dw, w0, a, b):
    """Tip travel (m) for a slipping contact's offset along the edge to go from w0 to w0 + dw (m):
    dw/ds = a + b w (a = u.t, b = u.n_in / d, d G's depth inside the edge's line) gives
    w(s) = (w0 + a/b) e^(b s) - a/b, so s = log1p(b dw / (a + b w0)) / b; inf if never."""
    rate = a + b * w0
    q = b * dw / rate if rate != 0.0 else (0.0 if dw == 0.0 else -1.0)
    return math.log1p(q) / b if q > -1.0 else math.inf


def _slip_segment(ends, g, gc, n, u, remaining, weight, torque, mu_p):
    """The exact slip segment of a TRANSLATION_ONLY contact on the edge with world end points `ends`, or
    None when shorter than SLIP_TOL: (tip travel (m), the contact's move along the edge (m), unit tangent t).

    The box translates along CG by as much as keeps the tip on the edge: with the contact at offset w along
    t from G's foot on the edge's line and G at depth d, a tip step ds moves the box by -(gc / d)(u.n_in) ds,
    so dw = (u.t + w u.n_in / d) ds and d stays. The segment runs to the edge's end, the push's end or the
    first offset where Alg 2.1's state (`contact_state`, weight (N), torque (N m), mu_p) is no longer
    TRANSLATION_ONLY, found by bisection to SLIP_TOL and taken SLIP_TOL beyond."""
    t = (-n[1], n[0])
    d = _dot(gc, n)
    if d <= SLIP_TOL:
        return None
    w0 = _dot(gc, t)
    a = _dot(u, t)
    b = -_dot(u, n) / d

    def state_at(w):
        return contact_state(_add(_scale(t, w), _scale(n, d)), n, u, weight, torque, mu_p)

    w_ends = [_dot(_sub(e, g), t) for e in ends]
    w_end = max(w_ends) if a + b * w0 > 0.0 else min(w_ends)
    travel = slip_travel(w_end - w0, w0, a, b)
    if travel <= SLIP_TOL:
        return None
    if travel > remaining:
        travel = remaining
        w_end = w0 + (a + b * w0) * math.expm1(b * remaining) / b
    if state_at(w_end) != TRANSLATION_ONLY:
        lo = w0  # TRANSLATION_ONLY holds on one interval of w: the change is between lo and w_end
        while abs(w_end - lo) > SLIP_TOL:
            mid = 0.5 * (lo + w_end)
            if state_at(mid) == TRANSLATION_ONLY:
                lo = mid
            else:
                w_end = mid
        w_end += SLIP_TOL if w_end > lo else -SLIP_TOL  # past the change, whatever the next step's round-off
        travel = min(slip_travel(w_end - w0, w0, a, b), remaining)
    return travel, w_end - w0, t


def _edge_ends(vertices, edge, position, th):
    """Edge `edge`'s two end points in the world, the object at `position` with heading th (rad)."""
    return [_add(position, _rot(vertices[i % len(vertices)], th)) for i in (edge, edge + 1)]


def _first_root(b, c):
    """The smallest positive root of s^2 + 2 b s + c = 0, inf if none."""
    if b * b - c < 0.0:
        return math.inf
    roots = [s for s in (-b - math.sqrt(b * b - c), -b + math.sqrt(b * b - c)) if s > 0.0]
    return min(roots) if roots else math.inf


def _push_signs(g_hat, u, e1, e2):
    """u.g, g x u, u.e1, u.e2, g x e1, g x e2: the signs through which Alg 2.1 and the vote see the push."""
    return (_dot(u, g_hat), _cross(g_hat, u), _dot(u, e1), _dot(u, e2), _cross(g_hat, e1), _cross(g_hat, e2))


def _cone_edges(n, mu_p):
    """The friction cone's edges about the inward normal -n: turned by +atan(mu_p) and -atan(mu_p)."""
    half = math.atan(mu_p)
    n_in = _scale(n, -1.0)
    return _rot(n_in, half), _rot(n_in, -half)


def rotation_frame(s, q0, u, t, n, h, side, r):
    """A ROTATION_ONLY turn about G after tip travel s (m), the tip kept on its line: G to the contact point
    and the push direction in the box's frame at the start (tip at q0 from G, push u, the line's tangent t
    and outward normal n, h (m) from G, the tip on the `side` of G's foot, tip radius r (m)), and the turn."""
    q = _add(q0, _scale(u, s))
    w = side * math.sqrt(max(_dot(q, q) - h * h, 0.0))
    v = _add(_scale(t, w), _scale(n, h))
    turn = math.atan2(_cross(v, q), _dot(v, q))
    return _add(_scale(t, w), _scale(n, h - r)), _rot(u, -turn), turn


def rotation_holds(s, signs, path, weight, torque, mu_p):
    """Whether a ROTATION_ONLY segment still holds after tip travel s (m) along `path` (`rotation_frame`'s
    arguments): the state, the tip pushing in, and the push's signs as at the start (`signs`)."""
    n = path[3]
    gc, ub, _ = rotation_frame(s, *path)
    now = _push_signs(_scale(gc, 1.0 / _norm(gc)), ub, *_cone_edges(n, mu_p))
    if any(a * b <= 0.0 for a, b in zip(now, signs, strict=True)) or _dot(ub, n) >= 0.0:
        return False
    return contact_state(gc, n, ub, weight, torque, mu_p) == ROTATION_ONLY


def rotation_segment(p, g, n, u, ends, remaining, r, weight, torque, mu_p):
    """The exact ROTATION_ONLY segment of a tip at p on the offset line of the edge with world end points
    `ends` (outward normal n) turning the box about G (g), pushed along u, or None where the step rule acts:
    (tip travel (m), the box's turn (rad)).

    With the tip's offset w along t = (-n_y, n_x) from G's foot and h its distance from G along n,
    w(s)^2 = |p + u s - G|^2 - h^2 while the box turns about G to keep the tip on its line, so the turn for
    any travel is the angle from (w t + h n) to p + u s - G. The segment runs to the first of the push's end,
    the tip at an end of the edge or at G's foot, its closest approach to G (|w| turns back), and the first
    travel where Alg 2.1's state (`contact_state`, weight (N), torque (N m), mu_p) is no longer
    ROTATION_ONLY, the vote no longer turns the box the tip's way, the tip no longer pushes in or one of the
    push's signs (`_push_signs`) changes: found by bisection to ROTATION_TOL, the segment ending on the far
    side. None when the tip starts within EDGE_MARGIN of an edge end or of the foot, or the change is within
    2 ROTATION_TOL."""
    t = (-n[1], n[0])
    q0 = _sub(p, g)
    h = _dot(q0, n)
    w0 = _dot(q0, t)
    side = 1.0 if w0 >= 0.0 else -1.0
    w_ends = sorted(_dot(_sub(e, g), t) for e in ends)
    if abs(w0) <= EDGE_MARGIN or not (w_ends[0] + EDGE_MARGIN < w0 < w_ends[1] - EDGE_MARGIN):
        return None
    d0, b = _dot(q0, q0), _dot(u, q0)
    travel = min([remaining, _first_root(b, d0 - h * h)]
                 + [_first_root(b, d0 - h * h - w_e * w_e) for w_e in w_ends if w_e * side > 0.0])
    if EDGE_MARGIN < -b < travel:
        travel = -b
    path = (q0, u, t, n, h, side, r)
    gc0, u0, _ = rotation_frame(0.0, *path)
    signs = _push_signs(_scale(gc0, 1.0 / _norm(gc0)), u0, *_cone_edges(n, mu_p))

    def holds(s):
        return rotation_holds(s, signs, path, weight, torque, mu_p)

    if not holds(travel):
        lo = 0.0  # ROTATION_ONLY holds on one interval for one pattern of the signs (tests)
        while travel - lo > ROTATION_TOL:
            mid = 0.5 * (lo + travel)
            if holds(mid):
                lo = mid
            else:
                travel = mid
        if travel <= 2.0 * ROTATION_TOL:
            return None
    return travel, rotation_frame(travel, *path)[2]


def contact_state(gc, n, cc, weight, torque, mu_p):
    """Alg 2.1's state with G to the contact point gc (m), outward normal n and step cc (m), world frame;
    weight = mu_s m g (N), torque = tau mu_s m g R (N m)."""
    l_gc = _norm(gc)
    g_hat = _scale(gc, 1.0 / l_gc) if l_gc > 1e-12 else n
    l_gc = max(l_gc, 1e-12)
    f_sliding_p = _scale(g_hat, weight)
    f_sliding = f_sliding_p if _dot(f_sliding_p, cc) <= 0.0 else _scale(f_sliding_p, -1.0)
    f_rotating_p = _scale((g_hat[1], -g_hat[0]), torque / l_gc)
    # The frictional torque opposes the turn the push drives (see thesis.py).
    turn = _cross(gc, f_rotating_p) * _cross(gc, cc)
    f_rotating = _scale(f_rotating_p, -_sign(turn))
    return contact_force_state(f_sliding, f_rotating, cc, _scale(n, -1.0), mu_p)


def rollout_one(vertices, pose, start, direction, distance, mu_s, mu_p, tau, mass, cof_x, cof_y,
                tip_radius, step=DEFAULT_STEP, slip=True):
    """One push: returns (final pose (x, y, theta), mode codes per step, slip-rule steps).

    slip: TRANSLATION_ONLY slips along the edge (`thesis`) or sticks (`thesis-literal`)."""
    convex = Polygon(np.asarray(vertices, float)).is_convex
    vertices = [tuple(map(float, v)) for v in vertices]
    x, y, th = (float(v) for v in pose)
    p = (float(start[0]), float(start[1]))
    u = (math.cos(direction), math.sin(direction))
    r = tip_radius
    remaining = float(distance)
    cof = (cof_x, cof_y)
    r_max = max(_norm(_sub(v, cof)) for v in vertices)
    weight = mu_s * mass * GRAVITY
    modes, slips = [], 0
    while remaining > 1e-12:
        pl = _rot(_sub(p, (x, y)), -th)
        _, sd, nl, edge = nearest_boundary(vertices, pl)
        if sd > r + CONTACT_TOL:  # free motion, to the exact moment of contact
            travel = min(first_contact_distance(vertices, pl, _rot(u, -th), remaining, r), remaining)
            p = _add(p, _scale(u, travel))
            remaining -= travel
            modes.append(NO_CONTACT)
            continue
        h = min(step, remaining)
        cc = _scale(u, h)
        n = _rot(nl, th)
        n_in = _scale(n, -1.0)
        if _dot(u, n_in) <= 0.0:  # the tip slides off or leaves: the box stays
            p = _add(p, cc)
            remaining -= h
            modes.append(NO_CONTACT)
            continue
        g = _add((x, y), _rot(cof, th))
        cs = _sub(p, _scale(n, r))  # the contact point on the box
        gc = _sub(cs, g)
        l_gc = _norm(gc)
        g_hat = _scale(gc, 1.0 / l_gc) if l_gc > 1e-12 else n
        torque = tau * weight * r_max
        state = contact_state(gc, n, cc, weight, torque, mu_p)
        e1, e2 = _cone_edges(n, mu_p)
        vote = _sign(_sign(_cross(gc, cc)) + _sign(_cross(gc, e1)) + _sign(_cross(gc, e2)))
        n_steps = 1
        if state == TRANSLATION_AND_ROTATION:
            # Fig 2-9 taken to the limit of small steps: G is dragged along the line from the tip
            # at a constant distance L (a tractrix), tan(psi/2) = tan(psi0/2) e^(s/L), psi the angle
            # from the push to tip->G; the box turns with that line, the tip keeping its place on it.
            cg = _sub(g, p)
            l_cg = _norm(cg)
            psi0 = abs(math.atan2(_cross(u, cg), _dot(u, cg)))
            if vote != 0.0 and vote == _sign(_cross(u, cg)):
                # In the box's frame only the push turns: the state holds until the push meets a line
                # where one of Alg 2.1's signs flips (GC along or across it, the normal across it).
                across = (-u[1], u[0])
                turn = min(turn_to_line(g_hat, u, vote), turn_to_line(g_hat, across, vote),
                           turn_to_line(n, across, vote))
                h = tractrix_travel(psi0, l_cg, remaining, turn + TURN_TOL)
                cc = _scale(u, h)
            ang = vote * (2.0 * math.atan(math.tan(0.5 * psi0) * math.exp(h / l_cg)) - psi0)
            g_new = _add(_add(p, cc), _rot(cg, ang))
        elif state == ROTATION_ONLY:
            g_new = g
            h_line = _dot(_sub(p, g), n)
            s0 = 1.0 if _cross(n, _sub(p, g)) >= 0.0 else -1.0
            segment = None
            if convex and edge is not None and vote == s0:
                # The turn that keeps the tip on its line is exact for any travel: one segment (see thesis.py).
                ends = _edge_ends(vertices, edge, (x, y), th)
                segment = rotation_segment(p, g, n, u, ends, remaining, r, weight, torque, mu_p)
            if segment is not None:  # recorded as one ROTATION_ONLY per step
                h, ang = segment
                n_steps = count_steps(h, step)
                cc = _scale(u, h)
            else:  # one step: Fig 2-6's turn about G that puts the tip back on the line
                q = _sub(_add(p, cc), g)
                phi = math.atan2(_cross(n, q), _dot(n, q))
                ang = vote * abs(_wrap(phi - s0 * math.acos(min(h_line / _norm(q), 1.0))))
        elif state == TRANSLATION_ONLY and slip:
            # The force is outside the cone, so the contact slips along the edge (line 190): the box
            # translates along CG, as far as keeps the tip on the edge (its advance along n_in).
            cg_hat = _scale(g_hat, -1.0)
            along = _dot(cg_hat, n_in)
            segment = None
            if convex and along > 1e-9 and edge is not None:
                ends = _edge_ends(vertices, edge, (x, y), th)
                segment = _slip_segment(ends, g, gc, n, u, remaining, weight, torque, mu_p)
            if segment is not None:  # the exact segment, recorded as one TRANSLATION_ONLY per step
                h, dw, t = segment
                n_steps = count_steps(h, step)
                cc = _scale(u, h)
                move = _sub(cc, _scale(t, dw))
            else:  # one step: off the edge's interior, at its end, or a non-convex outline
                advance = _dot(cc, n_in)
                move = _scale(cg_hat, advance / along) if along > 1e-9 else _scale(n_in, advance)
            g_new, ang = _add(g, move), 0.0
        elif state == TRANSLATION_ONLY:
            # The tip-box geometry stays as it is, so every later step would decide the same:
            # the rest of the push is one segment, recorded as one TRANSLATION_ONLY per step.
            n_steps = count_steps(remaining, step)
            h = remaining
            cc = _scale(u, h)
            g_new, ang = _add(g, cc), 0.0
        else:
            g_new, ang = g, 0.0
        origin = _add(g_new, _rot(_sub((x, y), g), ang))
        x, y, th = origin[0], origin[1], th + ang
        p = _add(p, cc)
        remaining -= h
        modes.extend([state] * n_steps)
        # No-penetration rule: where the state would let the tip into the box, the box gives way
        # along the contact normal by the depth (the tip slips along the edge).
        _, sd, nl, _ = nearest_boundary(vertices, _rot(_sub(p, (x, y)), -th))
        if sd < r:
            push_out = _rot(nl, th)
            x, y = x - (r - sd) * push_out[0], y - (r - sd) * push_out[1]
            if r - sd > PENETRATION_COUNT_TOL:
                slips += 1
    return (x, y, _wrap(th)), modes, slips
