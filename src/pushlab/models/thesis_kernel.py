"""Compiled (numba) kernel of the thesis model: one loop over the batch, scalar code inside.

The model is the one documented in `pushlab.models.thesis` and written out
line by line in `pushlab.models.reference`; this is the same arithmetic,
rearranged for speed:
- all vectors are pairs of float locals (no arrays inside the loop);
- the polygon's edge vectors, unit normals and 1/|edge|^2 are computed once;
- per parameter set, at its first push, the cone's cosine and sine, R, mu_s m g and the torque;
- the object's cos/sin(theta) are carried and updated by the turn of each step, and the
  final heading is the start's plus the turn they record (one atan2 a push); the cosines and
  sines of a pose's heading and of a push's direction are reused while the batch repeats them;
- a ROTATION_ONLY step's turn is found as the turned normal itself (one square root, no trig
  call), its cosine and sine taken over |n|^2 so that the round-off in the norm of (cos, sin)
  does not grow from step to step; a ROTATION_ONLY segment (`rotation_segment`) works in the
  box's frame at its start, the turn's cosine and sine rational in the tip's place, and bisects
  as the reference does;
- numpy's error model: no zero-division checks (the divisions are guarded where it matters);
  the helpers are inlined into the loop;
- free motion ends touching the edge or vertex it met, which is then the boundary query; a start
  outside the outline's bounding circle by more than the tip needs no query;
- the steps a segment stands for are counted only when modes are recorded;
- a TRANSLATION_AND_ROTATION segment works from tan(psi/2), which the geometry gives
  without a trig call: its travel is one log, its turn's cosine and sine rational in
  the half-angle tangents;
- the boundary query made after a step (no-penetration rule) is carried into
  the next step, where it is the same query of the same configuration;
- with slip=False (`thesis-literal`) a TRANSLATION_ONLY step leaves the tip-object
  geometry unchanged, so the state would be re-decided the same way at every later
  step: the rest of the push is one exact segment (the reference does the same,
  recording one mode per step); with slip=True a slipping stretch on a convex outline is one
  exact segment (w(s), see `pushlab.models.thesis`), ended at a change of state found by
  regula falsi on w (`_slip_change`; the reference bisects, both to SLIP_TOL);
- a TRANSLATION_AND_ROTATION segment follows the exact tractrix to the first turn that flips
  a sign of the decision (`turn_to_line`, by half-angle tangents), and its rigid motion keeps
  the tip's place on the box, so the boundary query is carried over; so is it after a ROTATION_ONLY
  segment or step that leaves the tip on the contact edge's offset line within that edge, on a
  convex outline (that edge is then the nearest part of it).

Frames: the object's vertices are in the object frame (m); poses, tip positions
and directions are in the world frame (m, rad). Single-threaded and
deterministic; compiled once and cached on disk (`cache=True`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from pushlab.models.base import (
    NO_CONTACT,
    RESTING,
    ROTATION_ONLY,
    TRANSLATION_AND_ROTATION,
    TRANSLATION_ONLY,
)


@njit(cache=True, error_model="numpy", inline="always")
def count_steps(remaining, step):
    """The number of steps of at most `step` (m) the push loop makes over `remaining` (m)."""
    k = 0
    while remaining > 1e-12:
        remaining -= min(step, remaining)
        k += 1
    return k


@njit(cache=True, error_model="numpy", inline="always")
def _nearest(vx, vy, ex, ey, enx, eny, inv_ll, px, py):
    """Signed distance (m, negative inside) and outward unit normal of object-frame point (px, py); any simple
    polygon, convex or not (inside by the crossing number of a ray along +x)."""
    best_d2 = np.inf
    best_i = 0
    best_t = 0.0
    bdx = 0.0
    bdy = 0.0
    inside = False
    for i in range(vx.shape[0]):
        rx = px - vx[i]
        ry = py - vy[i]
        if (vy[i] > py) != (vy[i] + ey[i] > py) and vx[i] + ry * ex[i] / ey[i] > px:
            inside = not inside
        t = (rx * ex[i] + ry * ey[i]) * inv_ll[i]
        t = min(max(t, 0.0), 1.0)
        dx = rx - t * ex[i]
        dy = ry - t * ey[i]
        d2 = dx * dx + dy * dy
        if d2 < best_d2:
            best_d2, best_i, best_t, bdx, bdy = d2, i, t, dx, dy
    d = math.sqrt(best_d2)
    if inside or (0.0 < best_t < 1.0) or d <= 1e-12:
        nx, ny = enx[best_i], eny[best_i]
    else:
        nx, ny = bdx / d, bdy / d
    return (-d if inside else d), nx, ny


@njit(cache=True, error_model="numpy", inline="always")
def _first_touch(vx, vy, ex, ey, enx, eny, inv_ll, sx, sy, dx, dy, r):
    """Travel (m) of the tip centre from (sx, sy) along unit (dx, dy), object frame, until the disc of
    radius r touches the polygon (an offset edge or a vertex arc); inf if never. The start is clear. Also
    returns what it touches: edge i as i, vertex i as -1 - i."""
    best = np.inf
    feature = 0
    for i in range(vx.shape[0]):
        dn = dx * enx[i] + dy * eny[i]
        if dn < -1e-15:
            ax = vx[i] + r * enx[i]
            ay = vy[i] + r * eny[i]
            t = ((ax - sx) * enx[i] + (ay - sy) * eny[i]) / dn
            u = ((sx + dx * t - ax) * ex[i] + (sy + dy * t - ay) * ey[i]) * inv_ll[i]
            if t >= 0.0 and 0.0 <= u <= 1.0 and t < best:
                best, feature = t, i
        rx = sx - vx[i]
        ry = sy - vy[i]
        b = rx * dx + ry * dy
        disc = b * b - (rx * rx + ry * ry - r * r)
        if disc >= 0.0:
            root = -b - math.sqrt(disc)
            if 0.0 <= root < best:
                best, feature = root, -1 - i
    return best, feature


@njit(cache=True, error_model="numpy", inline="always")
def _tractrix_segment(tan0, length, remaining, tan_turn):
    """Tip travel (m) until the tractrix of rod `length` (m) has turned by the angle whose half-angle
    tangent is tan_turn from psi0 (tan0 = tan(psi0 / 2) > 0), at most `remaining` (m); the whole rest
    when psi0 plus that turn reaches pi (the tractrix's asymptote). Also returns the growth factor
    e^(travel / length) of tan(psi / 2). Same as `reference.tractrix_travel`."""
    denominator = 1.0 - tan0 * tan_turn
    if denominator <= 0.0:
        return remaining, math.exp(remaining / length)
    ratio = (tan0 + tan_turn) / (denominator * tan0)  # tan((psi0 + turn) / 2) / tan0
    travel = length * math.log(ratio)
    if travel >= remaining:
        return remaining, math.exp(remaining / length)
    return travel, ratio


@njit(cache=True, error_model="numpy", inline="always")
def turn_to_line(vx, vy, dx, dy, sense):
    """tan(delta / 2) of the turn delta in [0, pi] (rad) in `sense` (+1 counter-clockwise, -1 clockwise)
    that brings unit vector (vx, vy) onto the line along unit (dx, dy); 0 when v lies on it to round-off
    (its sign may flip at once). Same as `reference.turn_to_line`."""
    cr = sense * (vx * dy - vy * dx)  # sine and cosine of the turn from v to d
    dt = vx * dx + vy * dy
    if abs(cr) <= 1e-12:
        return 0.0
    if cr < 0.0:  # to -d instead, half a turn on
        cr, dt = -cr, -dt
    return cr / (1.0 + dt) if dt >= 0.0 else (1.0 - dt) / cr


@njit(cache=True, error_model="numpy", inline="always")
def _len(a, b):
    """|(a, b)|: sqrt(a^2 + b^2) (libm's hypot guards against overflow, at several times the cost)."""
    return math.sqrt(a * a + b * b)


@njit(cache=True, error_model="numpy")
def polygon_edges(verts):
    """A counter-clockwise polygon (V, 2), object frame (m), as the kernels use it: vertex x and y, edge
    vectors, outward unit normals and 1 / |edge|^2, each (V,)."""
    nv = verts.shape[0]
    vx = verts[:, 0].copy()
    vy = verts[:, 1].copy()
    ex = np.empty(nv)
    ey = np.empty(nv)
    enx = np.empty(nv)
    eny = np.empty(nv)
    inv_ll = np.empty(nv)
    for i in range(nv):
        j = (i + 1) % nv
        ex[i] = vx[j] - vx[i]
        ey[i] = vy[j] - vy[i]
        ln = _len(ex[i], ey[i])
        enx[i] = ey[i] / ln
        eny[i] = -ex[i] / ln
        inv_ll[i] = 1.0 / (ex[i] * ex[i] + ey[i] * ey[i])
    return vx, vy, ex, ey, enx, eny, inv_ll


@njit(cache=True, error_model="numpy", inline="always")
def _sign(v):
    return 1.0 if v > 0.0 else (-1.0 if v < 0.0 else 0.0)


@njit(cache=True, error_model="numpy", inline="always")
def _edge_force(fx, fy, e1x, e1y, e2x, e2y, ok1, ok2):
    """Alg 2.1's cone-edge force opposing (fx, fy): the smaller of the two admissible edge forces
    (e1 on a tie). ok1/ok2: the edge points within 90 deg of the tip's motion. Returns (exists, gx, gy)."""
    m = math.sqrt(fx * fx + fy * fy)
    sm = m if m > 0.0 else 1.0
    c1 = -(e1x * fx + e1y * fy) / sm
    c2 = -(e2x * fx + e2y * fy) / sm
    ok1 = ok1 and c1 > 1e-12
    ok2 = ok2 and c2 > 1e-12
    if ok1 and (not ok2 or m / c1 <= m / c2):
        return True, e1x * (m / c1), e1y * (m / c1)
    if ok2:
        return True, e2x * (m / c2), e2y * (m / c2)
    return False, 0.0, 0.0


@njit(cache=True, error_model="numpy", inline="always")
def _decide(ghx, ghy, l_gc, gcx, gcy, nx, ny, ccx, ccy, weight, torque, ch, sh):
    """Algorithm 2.1's state for a contact step (ccx, ccy) (world, m; only its direction counts) with
    outward normal (nx, ny), G to the contact point (gcx, gcy) (m), its unit vector and length l_gc (m);
    weight = mu_s m g (N), torque = tau mu_s m g R (N m), ch/sh the cosine/sine of atan(mu_p).

    Returns (state, margin): margin (N) is positive for TRANSLATION_ONLY and not for the others, and
    continuous where the state's tests are (the smallest of their slacks), for root finding."""
    fsx, fsy = ghx * weight, ghy * weight
    if fsx * ccx + fsy * ccy > 0.0:
        fsx, fsy = -fsx, -fsy
    fm = torque / l_gc
    frx, fry = ghy * fm, -ghx * fm
    turn = (gcx * fry - gcy * frx) * (gcx * ccy - gcy * ccx)
    sg = -_sign(turn)
    frx, fry = frx * sg, fry * sg
    nix, niy = -nx, -ny
    f0x, f0y = -(fsx + frx), -(fsy + fry)
    e1x, e1y = ch * nix - sh * niy, sh * nix + ch * niy
    e2x, e2y = ch * nix + sh * niy, -sh * nix + ch * niy
    outside = _len(f0x, f0y) * ch - (f0x * nix + f0y * niy)  # > 0: f0 outside the cone
    if outside <= 0.0:
        return TRANSLATION_AND_ROTATION, outside
    ok1 = e1x * ccx + e1y * ccy > 0.0
    ok2 = e2x * ccx + e2y * ccy > 0.0
    fr_norm = _len(frx, fry)
    fs_norm = _len(fsx, fsy)
    if fr_norm == 0.0:
        return ROTATION_ONLY, -weight
    ok, fx, fy = _edge_force(frx, fry, e1x, e1y, e2x, e2y, ok1, ok2)
    no_turn = _len(fx + frx, fy + fry) - fs_norm if ok else np.inf  # >= 0: not ROTATION_ONLY
    if no_turn < 0.0:
        return ROTATION_ONLY, no_turn
    ok, fx, fy = _edge_force(fsx, fsy, e1x, e1y, e2x, e2y, ok1, ok2)
    slide = fr_norm - _len(fx + fsx, fy + fsy) if ok else -np.inf  # > 0: TRANSLATION_ONLY
    if slide > 0.0:
        return TRANSLATION_ONLY, min(outside, no_turn, slide)
    return RESTING, slide


@njit(cache=True, error_model="numpy", inline="always")
def _slip_state(w, d, tx, ty, nx, ny, ux, uy, weight, torque, ch, sh):
    """The state and margin (`_decide`) with the contact at offset w (m) along unit tangent (tx, ty) from
    the foot of G on the contact edge's line, G at distance d (m) inside it (outward normal (nx, ny)),
    pushed along (ux, uy)."""
    gcx, gcy = w * tx + d * nx, w * ty + d * ny
    l_gc = _len(gcx, gcy)
    return _decide(gcx / l_gc, gcy / l_gc, l_gc, gcx, gcy, nx, ny, ux, uy, weight, torque, ch, sh)


@njit(cache=True, error_model="numpy")
def _slip_change(lo, hi, m_hi, tol, d, tx, ty, nx, ny, ux, uy, weight, torque, ch, sh):
    """The offset (m) past the change of state between lo (TRANSLATION_ONLY) and hi (not; margin m_hi) on a
    slipping contact (see `_slip_state` for the rest). The margin jumps where the friction forces flip, GC
    along or across the push (gc.u = 0, gc x u = 0, gc = w t + d n): those offsets are tried first, tol
    either side; then the Illinois variant of regula falsi on the margin, each trial at least tol inside
    the bracket, a bisection when four trials did not halve it, to a bracket of tol (m). The end goes tol
    beyond it, so that the next decision, made on the moved box, finds the new state whatever its
    round-off."""
    _, m_lo = _slip_state(lo, d, tx, ty, nx, ny, ux, uy, weight, torque, ch, sh)
    along, across = tx * ux + ty * uy, tx * uy - ty * ux
    flips = (-d * (nx * ux + ny * uy) / along if along != 0.0 else np.inf,
             -d * (nx * uy - ny * ux) / across if across != 0.0 else np.inf)
    ahead = 1.0 if hi > lo else -1.0
    for w_f in (min(flips), max(flips)) if ahead > 0.0 else (max(flips), min(flips)):
        for trial in (w_f - ahead * tol, w_f + ahead * tol):
            if min(lo, hi) < trial < max(lo, hi):
                state, m = _slip_state(trial, d, tx, ty, nx, ny, ux, uy, weight, torque, ch, sh)
                if state == TRANSLATION_ONLY:
                    lo, m_lo = trial, m
                else:
                    hi, m_hi = trial, m
    side = 0
    it = 0
    width = abs(hi - lo)
    while abs(hi - lo) > tol:
        trial = 0.5 * (lo + hi)
        if it % 4 == 3 and abs(hi - lo) > 0.5 * width:  # the bracket did not halve in four trials
            width = abs(hi - lo)
        elif m_lo > 0.0 and m_hi <= 0.0 and np.isfinite(m_lo) and np.isfinite(m_hi):
            if it % 4 == 3:
                width = abs(hi - lo)
            trial = hi - m_hi * (hi - lo) / (m_hi - m_lo)
            # At least tol inside either end: a change within tol of an end is then bracketed next.
            low, high = min(lo, hi), max(lo, hi)
            trial = min(max(trial, low + tol), high - tol) if high - low > 2.0 * tol else 0.5 * (lo + hi)
        it += 1
        state, m = _slip_state(trial, d, tx, ty, nx, ny, ux, uy, weight, torque, ch, sh)
        if state == TRANSLATION_ONLY:
            lo, m_lo = trial, m
            if side == -1:
                m_hi *= 0.5
            side = -1
        else:
            hi, m_hi = trial, m
            if side == 1:
                m_lo *= 0.5
            side = 1
    return hi + tol if hi > lo else hi - tol


@njit(cache=True, error_model="numpy", inline="always")
def _first_root(b, c):
    """The smallest positive root (m) of s^2 + 2 b s + c = 0, inf if none."""
    disc = b * b - c
    if disc < 0.0:
        return np.inf
    sq = math.sqrt(disc)
    if -b - sq > 0.0:
        return -b - sq
    return -b + sq if -b + sq > 0.0 else np.inf


@njit(cache=True, error_model="numpy", inline="always")
def _rotation_turn(s, q0x, q0y, ux, uy, tx, ty, nx, ny, h_line, side):
    """After tip travel s (m) of a ROTATION_ONLY segment (see `rotation_segment`): the tip's offset w (m)
    along the edge from G's foot, and the cosine and sine of the box's turn since the start, times |q|^2."""
    qx, qy = q0x + ux * s, q0y + uy * s
    w = side * math.sqrt(max(qx * qx + qy * qy - h_line * h_line, 0.0))
    vx, vy = w * tx + h_line * nx, w * ty + h_line * ny  # the tip in the start's box frame, |v| = |q|
    return w, vx * qx + vy * qy, vx * qy - vy * qx


@njit(cache=True, error_model="numpy", inline="always")
def _rotation_frame(s, q0x, q0y, ux, uy, tx, ty, nx, ny, h_line, side, r):
    """The box turned about G to keep the tip on its line after tip travel s (m), in the box's frame at the
    segment's start (see `rotation_segment`): G to the contact point (m) and the push's direction (times
    |q|^2, m^2: only its direction counts)."""
    w, ct, st = _rotation_turn(s, q0x, q0y, ux, uy, tx, ty, nx, ny, h_line, side)
    return w * tx + (h_line - r) * nx, w * ty + (h_line - r) * ny, ct * ux + st * uy, -st * ux + ct * uy


@njit(cache=True, error_model="numpy", inline="always")
def _push_signs(gx, gy, ux, uy, e1x, e1y, e2x, e2y):
    """The six signs through which Alg 2.1 and the vote see the push (ux, uy) with G-to-contact (gx, gy)
    and cone edges e1, e2: u.g, g x u, u.e1, u.e2, g x e1, g x e2 (in that order, as values)."""
    return (ux * gx + uy * gy, gx * uy - gy * ux, ux * e1x + uy * e1y, ux * e2x + uy * e2y, gx * e1y - gy * e1x,
            gx * e2y - gy * e2x)


@njit(cache=True, error_model="numpy", inline="always")
def _rotation_holds(s, signs, q0x, q0y, ux, uy, tx, ty, nx, ny, h_line, side, r, weight, torque, ch, sh, e1x, e1y,
                    e2x, e2y):
    """Whether ROTATION_ONLY holds at tip travel s (m) with the push's six signs as at the start (`signs`;
    the vote, made of three of them, then stays) and the tip pushing in (see `rotation_segment`)."""
    gcx, gcy, ubx, uby = _rotation_frame(s, q0x, q0y, ux, uy, tx, ty, nx, ny, h_line, side, r)
    now = _push_signs(gcx, gcy, ubx, uby, e1x, e1y, e2x, e2y)  # their signs: no need to normalise
    for i in range(6):
        if now[i] * signs[i] <= 0.0:
            return False
    if ubx * nx + uby * ny >= 0.0:
        return False
    l_gc = _len(gcx, gcy)
    state, _ = _decide(gcx / l_gc, gcy / l_gc, l_gc, gcx, gcy, nx, ny, ubx, uby, weight, torque, ch, sh)
    return state == ROTATION_ONLY


@njit(cache=True, error_model="numpy", inline="always")
def rotation_segment(px, py, gx, gy, nx, ny, ux, uy, w_a, w_b, rem, r, weight, torque, ch, sh, e1x, e1y, e2x, e2y,
                     margin, tol):
    """One exact ROTATION_ONLY segment: the box turns about G (gx, gy) keeping the tip (px, py) on its line
    (outward normal (nx, ny)) while the tip moves along (ux, uy), all world (m). The tip's offset w along
    t = (-ny, nx) from G's foot obeys w^2 = |p(s) - G|^2 - h^2; the segment runs to the first of the push's
    end (rem), the tip reaching an end of the edge (offsets w_a, w_b) or G's foot, its closest approach to G
    (where |w| turns back), and the change of state or of one of the push's signs (`_rotation_holds`, found
    by bisection to tol (m), ending past it). Returns (travel (m), cosine, sine of the box's turn); travel
    -1.0 when the tip starts within margin (m) of an edge end or of the foot, or the change is at hand,
    where the step-by-step rule acts. Same as `reference.rotation_segment`."""
    tx, ty = -ny, nx
    q0x, q0y = px - gx, py - gy
    h_line = q0x * nx + q0y * ny
    w0 = q0x * tx + q0y * ty
    side = 1.0 if w0 >= 0.0 else -1.0
    lo_end, hi_end = min(w_a, w_b), max(w_a, w_b)
    if abs(w0) <= margin or not (lo_end + margin < w0 < hi_end - margin):
        return -1.0, 1.0, 0.0
    d0 = q0x * q0x + q0y * q0y
    b = ux * q0x + uy * q0y
    travel = min(rem, _first_root(b, d0 - h_line * h_line))  # |p - G| = h: the tip at G's foot
    for w_e in (w_a, w_b):
        if w_e * side > 0.0:
            travel = min(travel, _first_root(b, d0 - h_line * h_line - w_e * w_e))
    if margin < -b < travel:  # |w| turns back at the tip's closest approach to G: one monotone stretch of w
        travel = -b
    gcx, gcy, ubx, uby = _rotation_frame(0.0, q0x, q0y, ux, uy, tx, ty, nx, ny, h_line, side, r)
    signs = _push_signs(gcx, gcy, ubx, uby, e1x, e1y, e2x, e2y)
    if not _rotation_holds(travel, signs, q0x, q0y, ux, uy, tx, ty, nx, ny, h_line, side, r,
                           weight, torque, ch, sh, e1x, e1y, e2x, e2y):
        # ROTATION_ONLY holds on one interval for one pattern of the signs (tests): bisection, the same as
        # the reference's, to the first travel where it fails.
        lo = 0.0
        while travel - lo > tol:
            mid = 0.5 * (lo + travel)
            if _rotation_holds(mid, signs, q0x, q0y, ux, uy, tx, ty, nx, ny, h_line, side, r,
                               weight, torque, ch, sh, e1x, e1y, e2x, e2y):
                lo = mid
            else:
                travel = mid
        if travel <= 2.0 * tol:  # the change is at hand (or round-off disagrees with the decision): a step
            return -1.0, 1.0, 0.0
    _, ct, st = _rotation_turn(travel, q0x, q0y, ux, uy, tx, ty, nx, ny, h_line, side)
    norm = _len(ct, st)
    return travel, ct / norm, st / norm


@njit(cache=True, error_model="numpy", inline="always")
def _rotation_step(px, py, gx, gy, nx, ny, ccx, ccy, h_line, s0, vote):
    """One ROTATION_ONLY step (Fig 2-6): the cosine and sine of the turn about G (gx, gy) that puts the tip,
    moved from (px, py) by (ccx, ccy), back on its line (outward normal (nx, ny), h_line (m) from G, on
    side s0 of G's foot), in the vote's sense; and whether the tip ends on the line. World frame (m)."""
    qx, qy = px + ccx - gx, py + ccy - gy
    # The turned normal n' makes angle s0 acos(h / |q|) with q (the reference's atan2 and acos):
    # n' = (h q + s0 sqrt(|q|^2 - h^2) (qy, -qx)) / |q|^2, the turn's cosine n.n' and sine n x n'.
    q2 = qx * qx + qy * qy
    reach = h_line / math.sqrt(q2)
    side = s0 * math.sqrt(q2 - h_line * h_line) if reach < 1.0 else 0.0
    if reach >= 1.0:
        h_line = math.sqrt(q2)  # no turn reaches the line: n' along q
    n2x, n2y = (h_line * qx + side * qy) / q2, (h_line * qy - side * qx) / q2
    # Over |n|^2: n carries the round-off in the norm of the box's (c, s), which would otherwise double
    # with every turn.
    nn = nx * nx + ny * ny
    ca, sa = (nx * n2x + ny * n2y) / nn, (nx * n2y - ny * n2x) / nn
    # The vote sets the sense: the turn keeps its size; the tip ends on the line unless no turn reaches it
    # or the vote turns the other way (then the no-penetration rule acts).
    same = vote == _sign(sa) or (sa == 0.0 and ca > 0.0)
    on_line = reach < 1.0 and same
    if vote == 0.0:
        ca, sa = 1.0, 0.0
    elif not same:
        sa = -sa
    return ca, sa, on_line


@njit(cache=True, error_model="numpy", inline="always")
def _edge_offsets(vx, vy, edge, x, y, c, s, gx, gy, tx, ty):
    """The offsets (m) of edge `edge`'s two ends along unit tangent (tx, ty) from G (gx, gy), the object at
    (x, y) with heading cosine c and sine s (world)."""
    j = edge + 1 if edge + 1 < vx.shape[0] else 0
    return ((x + c * vx[edge] - s * vy[edge] - gx) * tx + (y + s * vx[edge] + c * vy[edge] - gy) * ty,
            (x + c * vx[j] - s * vy[j] - gx) * tx + (y + s * vx[j] + c * vy[j] - gy) * ty)


@njit(cache=True, error_model="numpy", inline="always")
def _edge_with_normal(enx, eny, nlx, nly):
    """The index of the edge whose outward unit normal is exactly (nlx, nly) (object frame), else -1: the
    boundary query reports an edge's own normal when the nearest point lies on that edge."""
    for i in range(enx.shape[0]):
        if enx[i] == nlx and eny[i] == nly:
            return i
    return -1


@njit(cache=True, error_model="numpy", inline="always")
def slip_travel(dw, w0, a, b):
    """Tip travel (m) for a slipping contact's offset to go from w0 to w0 + dw (m) along
    dw/ds = a + b w (a = u.t, b = u.n_in / d > 0): s = log1p(b dw / (a + b w0)) / b; inf if never."""
    rate = a + b * w0
    q = b * dw / rate if rate != 0.0 else (0.0 if dw == 0.0 else -1.0)
    return math.log1p(q) / b if q > -1.0 else np.inf


@njit(cache=True, error_model="numpy", inline="always")
def slip_offset(s, w0, a, b):
    """The offset change (m) after tip travel s (m): w(s) - w0 = (a + b w0) expm1(b s) / b, the exact
    solution of dw/ds = a + b w (see `slip_travel`)."""
    return (a + b * w0) * math.expm1(b * s) / b


@njit(cache=True, nogil=True, error_model="numpy")
def rollout_batch(verts, poses, starts, directions, distances, mu_s, mu_p, tau, mass, cof_x, cof_y, first, r, step,
                  turn_tol, rot_tol, edge_margin, contact_tol, count_tol, gravity, slip, convex, slip_tol, inside_tol,
                  out_poses, out_slips, out_inside, modes, n_modes, record):
    """Push every start of the batch, B = len(starts), the batch's pushes first .. first + B - 1 of a whole
    whose poses (P, 3) and parameters (Q,) are blocks repeated: push i from pose i mod P with parameters
    i mod Q. Fills out_poses (B, 3), out_slips (B,), out_inside (B,) (the tip disc
    starts deeper in the object than inside_tol (m)) and, if record, modes (B, S) and n_modes (B,) (modes
    pre-filled with -1; steps beyond its S are counted in n_modes, not written; without record n_modes is
    not the step count: a segment's steps are counted only for the record).
    slip: TRANSLATION_ONLY slips along the edge (the `thesis` reading) instead of sticking (`thesis-literal`)."""
    nv = verts.shape[0]
    vx, vy, ex, ey, enx, eny, inv_ll = polygon_edges(verts)
    r_contact = r + contact_tol
    cap = modes.shape[1]
    # A planning batch repeats poses and directions (every candidate from one pose, every sample of a
    # candidate along one direction): their cosines and sines are reused while they repeat.
    th_prev = dir_prev = np.nan
    reach = 0.0  # the outline's bounding circle about the object frame's origin (m)
    for i in range(nv):
        reach = max(reach, _len(vx[i], vy[i]))
    clear2 = (reach + r_contact) * (reach + r_contact)
    c_start = s_start = ux = uy = 0.0
    # The start's boundary query and the free motion to the first touch depend on the pose, the start and
    # the direction only: a planning batch's samples of one candidate share them.
    x_prev = y_prev = px_prev = py_prev = np.nan
    sd0 = nl0x = nl0y = touch0 = 0.0
    feature0 = 0
    touch_known = False

    n_poses, n_params = poses.shape[0], mu_s.shape[0]
    # Per parameter set, at its first push (a planning step's 100 sets serve its 101 candidates): mu_s m g,
    # the torque tau mu_s m g R (R the largest distance from the centre of friction to a vertex) and the
    # cone's cos/sin.
    weights, torques = np.empty(n_params), np.empty(n_params)
    cones_c, cones_s = np.empty(n_params), np.empty(n_params)
    ready = np.zeros(n_params, dtype=np.bool_)
    for b in range(starts.shape[0]):
        ip, iq = (first + b) % n_poses, (first + b) % n_params
        x, y, th = poses[ip, 0], poses[ip, 1], poses[ip, 2]
        px, py = starts[b, 0], starts[b, 1]
        same_start = (x == x_prev and y == y_prev and th == th_prev and px == px_prev and py == py_prev
                      and directions[b] == dir_prev)
        x_prev, y_prev, px_prev, py_prev = x, y, px, py
        if th != th_prev:
            th_prev = th
            c_start, s_start = math.cos(th), math.sin(th)
        c, s = c_start, s_start
        if directions[b] != dir_prev:
            dir_prev = directions[b]
            ux, uy = math.cos(dir_prev), math.sin(dir_prev)
        rem = distances[b]
        cfx, cfy = cof_x[iq], cof_y[iq]
        if not ready[iq]:
            ready[iq] = True
            r2_max = 0.0  # one square root: sqrt is monotone and correctly rounded, so the same R
            for i in range(nv):
                r2_max = max(r2_max, (vx[i] - cfx) * (vx[i] - cfx) + (vy[i] - cfy) * (vy[i] - cfy))
            weights[iq] = mu_s[iq] * mass[iq] * gravity
            torques[iq] = tau[iq] * weights[iq] * math.sqrt(r2_max)
            cones_c[iq] = 1.0 / math.sqrt(1.0 + mu_p[iq] * mu_p[iq])  # cos and sin of the half-angle atan(mu_p)
            cones_s[iq] = mu_p[iq] * cones_c[iq]
        weight, torque, ch, sh = weights[iq], torques[iq], cones_c[iq], cones_s[iq]
        slips = 0
        k = 0
        # The boundary query (sd, nl, pl) of the current configuration is at hand (`known`); the start's
        # also tells whether the tip disc starts overlapping the object.
        wx, wy = px - x, py - y
        plx, ply = c * wx + s * wy, -s * wx + c * wy
        if not same_start:
            touch_known = False
            if plx * plx + ply * ply > clear2:  # beyond the outline's bounding circle by more than the tip
                sd0, nl0x, nl0y = np.inf, 1.0, 0.0
            else:
                sd0, nl0x, nl0y = _nearest(vx, vy, ex, ey, enx, eny, inv_ll, plx, ply)
        sd, nlx, nly = sd0, nl0x, nl0y
        out_inside[b] = sd < r - inside_tol
        known = True
        on_line = False
        while rem > 1e-12:
            if not known:
                wx, wy = px - x, py - y
                plx, ply = c * wx + s * wy, -s * wx + c * wy
                sd, nlx, nly = _nearest(vx, vy, ex, ey, enx, eny, inv_ll, plx, ply)
            known = False
            if sd > r_contact:  # free motion, to the exact moment of contact
                dlx, dly = c * ux + s * uy, -s * ux + c * uy
                if k == 0 and touch_known:
                    travel, feature = touch0, feature0
                else:
                    travel, feature = _first_touch(vx, vy, ex, ey, enx, eny, inv_ll, plx, ply, dlx, dly, r)
                    if k == 0:
                        touch0, feature0, touch_known = travel, feature, True
                travel = min(travel, rem)
                px += ux * travel
                py += uy * travel
                rem -= travel
                if record and k < cap:
                    modes[b, k] = NO_CONTACT
                k += 1
                # The tip now touches what it met, the nearest part of the outline (the rest is no nearer
                # than the radius, or the disc would have met it first): the boundary query is at hand.
                plx, ply = plx + dlx * travel, ply + dly * travel
                if feature >= 0:
                    nlx, nly = enx[feature], eny[feature]
                else:
                    nlx, nly = (plx - vx[-1 - feature]) / r, (ply - vy[-1 - feature]) / r
                sd = r
                known = True
                continue
            h = min(step, rem)
            nx, ny = c * nlx - s * nly, s * nlx + c * nly  # outward normal, world
            if ux * nx + uy * ny >= 0.0:  # the tip slides off or leaves: the box stays
                px += ux * h
                py += uy * h
                rem -= h
                if record and k < cap:
                    modes[b, k] = NO_CONTACT
                k += 1
                continue
            ccx, ccy = ux * h, uy * h
            gx, gy = x + c * cfx - s * cfy, y + s * cfx + c * cfy  # centre of friction, world
            gcx, gcy = px - r * nx - gx, py - r * ny - gy  # G to the contact point on the box
            l_gc = _len(gcx, gcy)
            if l_gc > 1e-12:
                ghx, ghy = gcx / l_gc, gcy / l_gc
            else:
                ghx, ghy, l_gc = nx, ny, 1e-12
            state, _ = _decide(ghx, ghy, l_gc, gcx, gcy, nx, ny, ccx, ccy, weight, torque, ch, sh)
            nix, niy = -nx, -ny
            e1x, e1y = ch * nix - sh * niy, sh * nix + ch * niy
            e2x, e2y = ch * nix + sh * niy, -sh * nix + ch * niy
            n_rec = 1
            same_query = False
            if state == TRANSLATION_ONLY and slip:
                # The contact slips (its force is outside the cone): the box translates along CG by
                # as much as keeps the tip on the edge (see thesis.py).
                along = -(ghx * nix + ghy * niy)  # CG . n_in
                edge = _edge_with_normal(enx, eny, nlx, nly) if convex else -1
                travel = tx = ty = dist_g = w0 = rate_a = rate_b = w_end = 0.0
                if along > 1e-9 and edge >= 0:
                    # In the limit of small steps the offset w of the contact along the edge from G's
                    # foot obeys dw/ds = a + b w: one exact segment to the end of the edge, the end of
                    # the push or the change of state, whichever comes first.
                    tx, ty = -ny, nx
                    dist_g = gcx * nx + gcy * ny  # G's depth inside the edge's line
                    if dist_g > slip_tol:
                        w0 = gcx * tx + gcy * ty
                        rate_a = ux * tx + uy * ty
                        rate_b = (ux * nix + uy * niy) / dist_g
                        w_i, w_j = _edge_offsets(vx, vy, edge, x, y, c, s, gx, gy, tx, ty)
                        w_end = max(w_i, w_j) if rate_a + rate_b * w0 > 0.0 else min(w_i, w_j)
                        travel = slip_travel(w_end - w0, w0, rate_a, rate_b)
                if travel > slip_tol:
                    if travel > rem:
                        travel = rem
                        w_end = w0 + slip_offset(rem, w0, rate_a, rate_b)
                    end_state, m_hi = _slip_state(w_end, dist_g, tx, ty, nx, ny, ux, uy, weight, torque, ch, sh)
                    if end_state != TRANSLATION_ONLY:
                        # The state changes once on the way (TRANSLATION_ONLY holds on one interval
                        # of w): find it to slip_tol, ending just past it.
                        w_end = _slip_change(w0, w_end, m_hi, slip_tol, dist_g, tx, ty, nx, ny, ux, uy, weight,
                                             torque, ch, sh)
                        travel = min(slip_travel(w_end - w0, w0, rate_a, rate_b), rem)
                    h = travel
                    n_rec = count_steps(h, step) if record else 1
                    x += ux * h - (w_end - w0) * tx
                    y += uy * h - (w_end - w0) * ty
                else:  # one step: off the edge's interior, at its end, or a non-convex outline
                    hn = ccx * nix + ccy * niy  # the tip's advance into the box
                    if along > 1e-9:
                        x -= ghx * (hn / along)
                        y -= ghy * (hn / along)
                    else:  # G on the contact's tangent: along the normal
                        x += nix * hn
                        y += niy * hn
            elif state == TRANSLATION_ONLY:  # geometry unchanged: the rest of the push in one segment
                n_rec = count_steps(rem, step) if record else 1
                h = rem
                x += ux * h
                y += uy * h
            elif state == TRANSLATION_AND_ROTATION or state == ROTATION_ONLY:
                vote = _sign(_sign(gcx * ccy - gcy * ccx) + _sign(gcx * e1y - gcy * e1x)
                             + _sign(gcx * e2y - gcy * e2x))
                if state == TRANSLATION_AND_ROTATION:  # Fig 2-9 in the limit: a tractrix (see reference)
                    cgx, cgy = gx - px, gy - py
                    l_cg = _len(cgx, cgy)
                    crs = ux * cgy - uy * cgx
                    # psi0, the angle from the push to tip->G, by its half-angle tangent (no trig call)
                    tan0 = abs(crs) / (l_cg + ux * cgx + uy * cgy) if crs != 0.0 else 0.0
                    if vote != 0.0 and vote == _sign(crs):
                        # In the box's frame only the push turns, so the state holds until the push meets
                        # a line where one of the decision's signs flips: GC along or across it, or the
                        # normal across it. One exact segment to the first of them, turn_tol past it.
                        tan_turn = min(turn_to_line(ghx, ghy, ux, uy, vote), turn_to_line(ghx, ghy, -uy, ux, vote),
                                       turn_to_line(nx, ny, -uy, ux, vote))
                        tan_turn += 0.5 * turn_tol * (1.0 + tan_turn * tan_turn)
                        h, growth = _tractrix_segment(tan0, l_cg, rem, tan_turn)
                        ccx, ccy = ux * h, uy * h
                    else:
                        growth = math.exp(h / l_cg)
                    # The turn psi1 - psi0 = 2 (atan(tan1) - atan(tan0)), tan1 = tan0 e^(h / L), by the
                    # tangent k of its half.
                    tan1 = tan0 * growth
                    kh = (tan1 - tan0) / (1.0 + tan1 * tan0)
                    ca, sa = (1.0 - kh * kh) / (1.0 + kh * kh), vote * 2.0 * kh / (1.0 + kh * kh)
                    # The rigid motion that carries the tip's point of the box along with the tip.
                    gnx, gny = px + ccx + ca * cgx - sa * cgy, py + ccy + sa * cgx + ca * cgy
                    same_query = True
                else:  # Fig 2-6: turn about G keeping the tip on the edge's offset line
                    gnx, gny = gx, gy
                    h_line = (px - gx) * nx + (py - gy) * ny
                    s0 = 1.0 if nx * (py - gy) - ny * (px - gx) >= 0.0 else -1.0
                    travel = -1.0
                    edge = _edge_with_normal(enx, eny, nlx, nly) if convex and vote == s0 else -1
                    if edge >= 0:
                        # The turn that keeps the tip on its line is exact for any travel: one segment
                        # to the change of state or the edge's end (see thesis.py).
                        w_i, w_j = _edge_offsets(vx, vy, edge, x, y, c, s, gx, gy, -ny, nx)
                        travel, ca, sa = rotation_segment(px, py, gx, gy, nx, ny, ux, uy, w_i, w_j, rem, r,
                                                          weight, torque, ch, sh, e1x, e1y, e2x, e2y, edge_margin,
                                                          rot_tol)
                    if travel > 0.0:
                        h = travel
                        ccx, ccy = ux * h, uy * h
                        n_rec = count_steps(h, step) if record else 1
                        same_query = True  # the tip stays on its line within the edge
                    else:
                        ca, sa, on_line = _rotation_step(px, py, gx, gy, nx, ny, ccx, ccy, h_line, s0, vote)
                        same_query = False
                ox, oy = x - gx, y - gy
                x, y = gnx + ca * ox - sa * oy, gny + sa * ox + ca * oy
                c, s = c * ca - s * sa, s * ca + c * sa
            px += ux * h
            py += uy * h
            rem -= h
            if record:
                for j in range(k, min(k + n_rec, cap)):
                    modes[b, j] = state
            k += n_rec
            known = True
            if same_query:
                # A TRANSLATION_AND_ROTATION segment maps the tip's point of the box onto the tip's new place,
                # a ROTATION_ONLY segment keeps the tip on its line within the edge: the boundary query is
                # unchanged (the reference's re-query finds a round-off depth, ~1e-17 m).
                continue
            wx, wy = px - x, py - y
            plx, ply = c * wx + s * wy, -s * wx + c * wy
            if convex and state == ROTATION_ONLY and on_line:
                # The turn put the tip on the contact edge's offset line: while it is still within the
                # edge, that edge is the nearest part of a convex outline (the reference's re-query finds
                # a round-off depth).
                edge = _edge_with_normal(enx, eny, nlx, nly)
                if edge >= 0 and 0.0 < ((plx - vx[edge]) * ex[edge] + (ply - vy[edge]) * ey[edge]) * inv_ll[edge] < 1.0:
                    sd = r
                    continue
            # No-penetration rule: the box gives way along the contact normal by the depth.
            sd, nlx, nly = _nearest(vx, vy, ex, ey, enx, eny, inv_ll, plx, ply)
            if sd < r:
                depth = r - sd
                x -= (c * nlx - s * nly) * depth
                y -= (s * nlx + c * nly) * depth
                plx += nlx * depth
                ply += nly * depth
                sd = r
                if depth > count_tol:
                    slips += 1
        out_poses[b, 0] = x
        out_poses[b, 1] = y
        # The turn from the start, from the carried cosine and sine (exactly 0 when the box did not turn).
        turned = math.atan2(s * c_start - c * s_start, c * c_start + s * s_start)
        out_poses[b, 2] = (th + turned + math.pi) % (2.0 * math.pi) - math.pi
        out_slips[b] = slips
        n_modes[b] = k
