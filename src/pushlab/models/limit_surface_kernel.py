"""Compiled (numba) kernel of the ellipsoidal limit-surface model: one loop over the batch, scalar code.

The model is the one documented in `pushlab.models.limit_surface`; its numpy
implementation (`LimitSurfaceModel.rollout_numpy`, fixed steps) is the oracle this
kernel is tested against (to 1e-9 with `exact=False`). The arithmetic is the same,
rearranged for speed:
- all vectors are pairs of float locals (no arrays inside the loop);
- the boundary queries reuse the thesis kernel's `_nearest` and `_first_touch`;
- free motion is one exact jump to the moment of contact (or the push's end);
- with `exact=True`, a contact on one edge, sticking or sliding, is integrated in (place
  along the edge, object angle), the only state it has (below), by classical Runge-Kutta
  segments under error control; where that does not apply (at a vertex, a point tip, the
  step after a segment stopped short of the end of its mode) a STICKING contact is one
  closed-form segment (below) until the push ends, the object has turned MAX_STICK_TURN or
  the tip's motion leaves the motion cone, and a SLIDING one takes a midpoint-rule step of
  `slide_step` m (the twist of the half-way configuration, second order); the mode is
  re-decided after every segment or step. Against a 0.05 mm fixed-step integration of one
  planning step's 10100 pushes: 0.005 mm / 0.002 deg mean, 0.014 mm / 0.015 deg max (0.5 mm
  fixed steps: 0.028 mm / 0.013 deg mean, 0.064 mm / 0.036 deg max).

On one edge. The contact stays on the edge's line, so the object's twist per metre of tip
travel is a function of the contact's place t on the edge and the object's angle theta
alone (`_edge_rates`: sticking, the contact point moves with the tip; sliding, the force on
one edge of the friction cone, scaled so the contact's normal velocity is the tip's), and
the pose follows from (t, theta) and the tip's place: the tip centre is r out from the
contact along the normal, so there is no drift to re-touch. A segment (at most EDGE_SEGMENT)
is shortened while its error estimate (`edge_segment`) exceeds EDGE_TOL along the edge or
EDGE_TOL_TURN of turn, which also keeps it stable where the turn is stiff (a small ratio c);
it must end as it began, on the edge, in the same mode and still pushing (`_edge_margin` > 0),
else it is shortened to just short of the secant estimate of where the mode ends, and the
step after it crosses that end by the closed form or the midpoint rule.

Sticking in closed form. While the contact sticks, the contact point and the tip
centre are fixed in the object frame, and the object's turn rate per metre of tip
travel is omega = (q . u_local) / (c^2 + |p|^2), with p the contact point from the
centre of friction (object frame), q = perp(p) and u_local the tip's unit direction
in the object frame. (The centre of rotation is therefore *not* fixed in the body:
u_local turns with the object.) With psi the angle from the tip's world direction to
R(theta) q this is d psi / ds = K cos psi, K = |p| / (c^2 + |p|^2), whose solution is
gd^-1(psi(s)) = gd^-1(psi0) + K s (gd the Gudermannian): the object turns towards
the push line through the centre of friction. The contact point is not quite fixed: the disc
tip (radius r) rolls on the object as it turns, its centre moving by -r dtheta perp(n_out)
in the object frame (n_out the outward normal), so a segment is at most MAX_STICK_TURN and is
solved twice, the second time with the contact point of the segment's middle (second order in
the turn); the pose then follows from theta and the tip's new place in the object frame
(origin = tip_world - R(theta) tip_local), re-touched along the normal as after a fixed step. The
segment also ends where u_local reaches the edge of the motion cone (the contact velocities of the two cone-edge
forces, fixed in the object frame for a fixed contact), found exactly.

Frames: vertices in the object frame (m); poses, tips, directions in the world frame
(m, rad); c is the ellipsoid ratio m_max / f_max (m). Deterministic, compiled once and
cached on disk (`cache=True`); `rollout_batch` releases the GIL, so chunks of a batch run on
several threads (`pushlab.models.threads`).
"""

from __future__ import annotations

import math

from numba import njit

from pushlab.models.base import NO_CONTACT, SLIDING_LEFT, SLIDING_RIGHT, STICKING
from pushlab.models.thesis_kernel import _first_touch, _nearest, polygon_edges

MAX_STICK_TURN = math.radians(2.0)  # rad: the most a closed-form sticking segment turns the object
EDGE_SEGMENT = 0.05  # m of tip travel: the longest Runge-Kutta segment of a contact on one edge
# Contacts closer than this to the end of their mode (`_edge_margin`, unitless) take the closed form or the
# midpoint rule: a margin at round-off must not decide the method (mirror-image pushes take the same steps).
EDGE_MARGIN = 1e-9
EVENT_UNDERSHOOT = 0.98  # a segment shortened to the end of its mode stops this fraction of the way there
# A segment's error estimate (`edge_segment`) must stay within these: m along the edge and rad of turn; a
# longer one is shortened (at most EDGE_ATTEMPTS tries, then the closed form or a midpoint step).
EDGE_TOL = 3e-5
EDGE_TOL_TURN = 3e-4
EDGE_ATTEMPTS = 4



@njit(cache=True, error_model="numpy")
def _motion_cone(px, py, nx, ny, mu, c2):
    """Edges of the motion cone at contact (px, py) from the COF with unit inward normal (nx, ny), object
    frame (m), pusher friction mu, c2 = c^2 (m^2): the contact point's velocities (left, then right) under
    the two friction-cone edge forces: (flx, fly, frx, fry) the edge forces, (vlx, vly, vrx, vry) the velocities."""
    qx, qy = -py, px
    tx, ty = -ny, nx
    flx, fly = nx + mu * tx, ny + mu * ty
    frx, fry = nx - mu * tx, ny - mu * ty
    wl = (px * fly - py * flx) / c2
    wr = (px * fry - py * frx) / c2
    return flx, fly, frx, fry, flx + wl * qx, fly + wl * qy, frx + wr * qx, fry + wr * qy


@njit(cache=True, error_model="numpy")
def retouch(x, y, c, s, tx, ty, vx, vy, ex, ey, enx, eny, inv_ll, r):
    """The object at (x, y) (world, m; heading cosine c, sine s) moved along the contact normal until the
    tip centre (tx, ty) is r (m) from its outline again (edges as `thesis_kernel.polygon_edges` gives
    them): removes an integration step's drift. Returns the new x, y and the correction (m)."""
    wx, wy = tx - x, ty - y
    lx, ly = c * wx + s * wy, -s * wx + c * wy
    sd2, n2x, n2y = _nearest(vx, vy, ex, ey, enx, eny, inv_ll, lx, ly)
    err = sd2 - r
    return x + err * (c * n2x - s * n2y), y + err * (s * n2x + c * n2y), err


@njit(cache=True, error_model="numpy")
def contact_twist_scalar(px, py, nx, ny, ux, uy, mu, c2):
    """Scalar `limit_surface.contact_twist`: contact point (px, py) from the COF, unit inward normal
    (nx, ny), pusher displacement (ux, uy), all object frame (m); pusher friction mu; c2 = c^2 (m^2).
    Returns (dx, dy, dtheta, mode): the object's displacement (m, rad) and the mode code."""
    qx, qy = -py, px
    flx, fly, frx, fry, vlx, vly, vrx, vry = _motion_cone(px, py, nx, ny, mu, c2)
    un = ux * nx + uy * ny
    if not un > 0.0:
        return 0.0, 0.0, 0.0, NO_CONTACT
    beyond_left = vlx * uy - vly * ux > 0.0
    beyond_right = ux * vry - uy * vrx > 0.0
    if beyond_left and beyond_right:  # behind both edges (the cone opens past a half-turn): the slip decides
        beyond_left = ux * -ny + uy * nx > 0.0
        beyond_right = not beyond_left
    if beyond_left:
        vn = vlx * nx + vly * ny
        ex, ey = flx, fly
    else:
        vn = vrx * nx + vry * ny
        ex, ey = frx, fry
    if (beyond_left or beyond_right) and vn > 1e-12:
        scale = un / vn
        fx, fy = ex * scale, ey * scale
        mode = SLIDING_LEFT if beyond_left else SLIDING_RIGHT
    else:
        k = (qx * ux + qy * uy) / (c2 + px * px + py * py)
        fx, fy = ux - qx * k, uy - qy * k
        mode = STICKING
    return fx, fy, (px * fy - py * fx) / c2, mode


@njit(cache=True, error_model="numpy")
def _tan_half_plus(sin_psi, cos_psi):
    """tan(pi/4 + psi/2) = exp(gd^-1(psi)) from sin and cos of psi, |psi| < pi/2 (the form without
    cancellation on each side)."""
    return (1.0 + sin_psi) / cos_psi if sin_psi >= 0.0 else cos_psi / (1.0 - sin_psi)


@njit(cache=True, error_model="numpy")
def sticking_segment(px, py, nx, ny, ulx, uly, mu, c2, rem, max_turn):
    """Closed-form sticking (module docstring) from the current contact, for at most rem m of tip travel.

    (px, py): contact point from the COF, (nx, ny) unit inward normal, (ulx, uly) the tip's unit direction,
    all object frame (psi, the angle from the tip's direction to q, is the same in the world frame).
    Returns (travel, dtheta): the travel (m) until the tip's motion leaves the motion cone, the object
    has turned max_turn (rad) or rem, and the object's turn over it (rad); travel = -1.0 when the
    closed form does not apply (a cone that is not a proper wedge in front of the contact), so the
    caller takes a fixed step. With e = tan(pi/4 + psi/2), the solution is e(s) = e0 exp(K s): no
    angle is formed but the turn, 2 (atan e(s) - atan e0) in one atan."""
    qx, qy = -py, px
    flx, fly, frx, fry, vlx, vly, vrx, vry = _motion_cone(px, py, nx, ny, mu, c2)
    if not (vlx * nx + vly * ny > 1e-12 and vrx * nx + vry * ny > 1e-12 and vrx * vly - vry * vlx > 0.0):
        return -1.0, 0.0
    r2 = px * px + py * py
    lp = math.sqrt(r2)
    if lp <= 1e-12:
        return rem, 0.0
    kk = lp / (c2 + r2)
    sin_p, cos_p = (ulx * qy - uly * qx) / lp, (ulx * qx + uly * qy) / lp
    if cos_p < 0.0:  # the other half-line: psi' = psi -+ pi turns the other way
        kk, sin_p, cos_p = -kk, -sin_p, -cos_p
    if cos_p <= 1e-12:  # at a fixed point: the push line is through the COF
        return rem, 0.0
    # The turn that brings u_local onto the cone edge it turns towards (u_local turns by -dtheta), at most
    # max_turn: its sine and cosine (v_right to u_local, or u_local to v_left, counter-clockwise).
    if kk > 0.0:
        cr, dt = vrx * uly - vry * ulx, vrx * ulx + vry * uly
    else:
        cr, dt = ulx * vly - uly * vlx, ulx * vlx + uly * vly
    cap_c, cap_s = math.cos(max_turn), math.sin(max_turn)
    if cr * cap_c - dt * cap_s > 0.0:  # beyond max_turn
        sin_n, cos_n = cap_s, cap_c
    else:
        ln = math.sqrt(cr * cr + dt * dt)
        sin_n, cos_n = cr / ln, dt / ln
    if kk < 0.0:
        sin_n = -sin_n
    e0 = _tan_half_plus(sin_p, cos_p)
    travel = rem
    grow_m1 = 0.0  # e(travel) / e0 - 1
    cos_1 = cos_p * cos_n - sin_p * sin_n
    if cos_1 > 0.0:  # the cone's edge (or max_turn) comes before psi reaches the fixed point
        grow = _tan_half_plus(sin_p * cos_n + cos_p * sin_n, cos_1) / e0
        travel = math.log(grow) / kk
        grow_m1 = grow - 1.0
    if travel >= rem:
        travel = rem
        grow_m1 = math.expm1(kk * rem)
    return travel, 2.0 * math.atan(e0 * grow_m1 / (1.0 + (1.0 + grow_m1) * e0 * e0))


@njit(cache=True, error_model="numpy")
def _edge_rates(vxi, vyi, exi, eyi, nix, niy, inv_lli, t, th, phi, side, mu, c2, cfx, cfy, r):
    """Rates per metre of tip travel (dt, dtheta) of a contact on one edge, sticking or sliding.

    The edge runs from (vxi, vyi) by (exi, eyi) (object frame, m; inv_lli = 1 / its length^2) with unit
    inward normal (nix, niy); t is the contact's place along it (0..1), th the object's angle and phi the
    tip's direction (world, rad); side: 0 sticking, +1 sliding left, -1 sliding right; mu the pusher
    friction, c2 = c^2 (m^2), (cfx, cfy) the COF and r the tip radius (m). The object's twist is
    `contact_twist_scalar`'s for that mode (sticking: the contact point moves with the tip; sliding: the
    force on its cone edge, scaled so the contact's normal velocity is the tip's); t moves with the tip's
    motion relative to the object's body at the tip centre (sticking: the disc rolling, r dtheta)."""
    px, py = vxi + t * exi - cfx, vyi + t * eyi - cfy  # contact point from the COF
    ulx, uly = math.cos(phi - th), math.sin(phi - th)
    if side == 0:
        k = (ulx * -py + uly * px) / (c2 + px * px + py * py)
        fx, fy = ulx + py * k, uly - px * k
        w = (px * fy - py * fx) / c2
    else:
        fx, fy = nix - side * mu * niy, niy + side * mu * nix
        w = (px * fy - py * fx) / c2
        lam = (ulx * nix + uly * niy) / ((fx - w * py) * nix + (fy + w * px) * niy)
        fx, fy, w = lam * fx, lam * fy, lam * w
    tx, ty = px - r * nix, py - r * niy  # tip centre from the COF
    rel_x, rel_y = ulx - (fx - w * ty), uly - (fy + w * tx)
    return (rel_x * exi + rel_y * eyi) * inv_lli, w


@njit(cache=True, error_model="numpy")
def _edge_margin(vxi, vyi, exi, eyi, nix, niy, t, th, ux, uy, side, mu, c2, cfx, cfy):
    """How far (> 0) a contact on one edge (as in `_edge_rates`; (ux, uy) the tip's unit direction, world)
    is from leaving its mode: the least of its place from either end of the edge (0..1), the tip's inward
    motion and, sliding, its motion beyond the motion cone's edge it slides along, sticking, its motion
    inside both edges of the motion cone (unitless)."""
    c, s = math.cos(th), math.sin(th)
    ulx, uly = c * ux + s * uy, -s * ux + c * uy
    flx, fly, frx, fry, vlx, vly, vrx, vry = _motion_cone(vxi + t * exi - cfx, vyi + t * eyi - cfy, nix, niy,
                                                          mu, c2)
    beyond_left, beyond_right = vlx * uly - vly * ulx, ulx * vry - uly * vrx
    if side > 0:
        inside = beyond_left
    elif side < 0:
        inside = beyond_right
    else:
        inside = min(-beyond_left, -beyond_right)
    return min(t, 1.0 - t, ulx * nix + uly * niy, inside)


@njit(cache=True, error_model="numpy")
def edge_segment(vxi, vyi, exi, eyi, nix, niy, inv_lli, t, th, phi, side, mu, c2, cfx, cfy, r, h):
    """One classical Runge-Kutta step of `_edge_rates` over h m of tip travel: (t, theta) at its end and
    the estimate of its error (in t and in theta) against the embedded third-order solution with
    weights (1/6, 1/3, 1/3, 0, 1/6), whose fifth stage is the rate at the end: h (k4 - k5) / 6."""
    a_t, a_w = _edge_rates(vxi, vyi, exi, eyi, nix, niy, inv_lli, t, th, phi, side, mu, c2, cfx, cfy, r)
    b_t, b_w = _edge_rates(vxi, vyi, exi, eyi, nix, niy, inv_lli, t + 0.5 * h * a_t, th + 0.5 * h * a_w, phi,
                            side, mu, c2, cfx, cfy, r)
    c_t, c_w = _edge_rates(vxi, vyi, exi, eyi, nix, niy, inv_lli, t + 0.5 * h * b_t, th + 0.5 * h * b_w, phi,
                            side, mu, c2, cfx, cfy, r)
    d_t, d_w = _edge_rates(vxi, vyi, exi, eyi, nix, niy, inv_lli, t + h * c_t, th + h * c_w, phi,
                            side, mu, c2, cfx, cfy, r)
    t1 = t + h * (a_t + 2.0 * (b_t + c_t) + d_t) / 6.0
    th1 = th + h * (a_w + 2.0 * (b_w + c_w) + d_w) / 6.0
    e_t, e_w = _edge_rates(vxi, vyi, exi, eyi, nix, niy, inv_lli, t1, th1, phi, side, mu, c2, cfx, cfy, r)
    return t1, th1, h * (d_t - e_t) / 6.0, h * (d_w - e_w) / 6.0


@njit(cache=True, error_model="numpy")
def _se2(vx, vy, w):
    """Exact displacement (in the frame at the step's start) of a constant body twist (m, m, rad)."""
    if abs(w) < 1e-9:
        sw, cw = 1.0 - w * w / 6.0, w / 2.0
    else:
        sw, cw = math.sin(w) / w, (1.0 - math.cos(w)) / w
    return sw * vx - cw * vy, cw * vx + sw * vy


@njit(cache=True, nogil=True, error_model="numpy")
def rollout_batch(verts, poses, starts, directions, distances, mu, ratio, cof_x, cof_y, r, step, slide_step, exact,
                  contact_tol, slip_fraction, inside_tol, out_poses, out_slips, out_inside, modes, n_modes, record):
    """Push every object of the batch: fills out_poses (B, 3), out_slips (B,), n_modes (B,), out_inside (B,)
    (the tip disc starts overlapping the object by more than inside_tol m: a convex polygon's signed
    distance) and, if record, modes (B, S) (pre-filled with -1; entries beyond S are counted in n_modes,
    not written).
    mu, ratio (c, m), cof_x, cof_y (object frame, m): (B,). Returns the number of pushes that did not finish
    within the iteration guard (0 normally)."""
    vx, vy, ex, ey, enx, eny, inv_ll = polygon_edges(verts)
    cap = modes.shape[1]
    unfinished = 0
    for b in range(poses.shape[0]):
        x, y, th = poses[b, 0], poses[b, 1], poses[b, 2]
        sx, sy = starts[b, 0], starts[b, 1]
        phi = directions[b]  # rad, world
        ux, uy = math.cos(phi), math.sin(phi)
        dist = distances[b]
        cfx, cfy = cof_x[b], cof_y[b]
        c2 = ratio[b] * ratio[b]
        m = mu[b]
        slips = 0
        k = 0
        travelled = 0.0
        guard = int(math.ceil(dist / min(step, slide_step))) * 3 + 10
        # Free motion up to the first contact (the object is still).
        c, s = math.cos(th), math.sin(th)
        wx, wy = sx - x, sy - y
        lx, ly = c * wx + s * wy, -s * wx + c * wy
        sd, _, _ = _nearest(vx, vy, ex, ey, enx, eny, inv_ll, lx, ly)
        out_inside[b] = sd < r - inside_tol
        if sd > r + 1e-12:
            hit, _ = _first_touch(vx, vy, ex, ey, enx, eny, inv_ll, lx, ly, c * ux + s * uy, -s * ux + c * uy, r)
            travelled = hit if hit <= dist else dist
        if record and k < cap:
            modes[b, k] = NO_CONTACT
        k += 1
        it = 0
        near_end = False  # the last segment stopped just short of the end of a slide
        while travelled < dist - 1e-12:
            short_of_end, near_end = near_end, False
            it += 1
            if it > guard:
                unfinished += 1
                break
            h = min(slide_step if exact else step, dist - travelled)
            c, s = math.cos(th), math.sin(th)
            twx, twy = sx + travelled * ux, sy + travelled * uy
            wx, wy = twx - x, twy - y
            lx, ly = c * wx + s * wy, -s * wx + c * wy
            dlx, dly = c * ux + s * uy, -s * ux + c * uy
            sd, nlx, nly = _nearest(vx, vy, ex, ey, enx, eny, inv_ll, lx, ly)
            pcx, pcy = lx - sd * nlx - cfx, ly - sd * nly - cfy  # contact point from the COF
            dx, dy, dth, mode = contact_twist_scalar(pcx, pcy, -nlx, -nly, dlx * h, dly * h, m, c2)
            if not (sd - r <= contact_tol and mode != NO_CONTACT):
                # Free: to the end of the push or the next contact, whichever is first.
                adv = dist - travelled
                if sd > r + 1e-12:
                    adv = min(adv, _first_touch(vx, vy, ex, ey, enx, eny, inv_ll, lx, ly, dlx, dly, r)[0])
                else:  # touching but leaving: leave for the whole step
                    adv = h
                travelled += adv
                if record and k < cap:
                    modes[b, k] = NO_CONTACT
                k += 1
                continue
            if exact:
                # On one edge, sticking or sliding: Runge-Kutta segments in (t, theta) under error control, of
                # up to EDGE_SEGMENT; if the mode would end within one (a change of mode, the tip leaving, a
                # corner), a shorter one to just short of where it ends (secant estimate), and the step after
                # it the closed form (sticking) or the midpoint rule (sliding).
                edge = -1
                for i in range(vx.shape[0]):
                    if enx[i] == nlx and eny[i] == nly:  # an edge contact carries that edge's own normal
                        edge = i
                te = 0.0
                if edge >= 0:
                    te = ((pcx + cfx - vx[edge]) * ex[edge] + (pcy + cfy - vy[edge]) * ey[edge]) * inv_ll[edge]
                seg = min(EDGE_SEGMENT, dist - travelled)
                side = 0 if mode == STICKING else (1 if mode == SLIDING_LEFT else -1)
                g0 = 0.0
                # (A point tip sticks at a fixed contact point, where the closed form is exact.)
                if not short_of_end and edge >= 0 and 0.0 < te < 1.0 and seg > h and (side != 0 or r > 0.0):
                    g0 = _edge_margin(vx[edge], vy[edge], ex[edge], ey[edge], -enx[edge], -eny[edge], te, th, ux,
                                      uy, side, m, c2, cfx, cfy)
                if g0 > EDGE_MARGIN:
                    elen = math.sqrt(ex[edge] * ex[edge] + ey[edge] * ey[edge])
                    g1 = 0.0
                    shortened = False
                    for _attempt in range(EDGE_ATTEMPTS):
                        t1, th1, err_t, err_w = edge_segment(vx[edge], vy[edge], ex[edge], ey[edge], -enx[edge],
                                                             -eny[edge], inv_ll[edge], te, th, phi, side, m, c2, cfx,
                                                             cfy, r, seg)
                        worst = max(abs(err_t) * elen / EDGE_TOL, abs(err_w) / EDGE_TOL_TURN)
                        g1 = 0.0
                        if worst > 1.0:  # too long for its accuracy (or stability): the usual step-size rule
                            seg *= max(0.2, 0.9 * worst ** -0.25)
                        else:
                            g1 = _edge_margin(vx[edge], vy[edge], ex[edge], ey[edge], -enx[edge], -eny[edge], t1,
                                              th1, ux, uy, side, m, c2, cfx, cfy)
                            if g1 > EDGE_MARGIN:
                                near_end = shortened
                                break
                            seg *= EVENT_UNDERSHOOT * g0 / (g0 - g1)
                            shortened = True
                        if seg <= h:
                            break
                    if g1 > EDGE_MARGIN:
                        travelled += seg
                        th = th1
                        c, s = math.cos(th), math.sin(th)
                        # The tip stays on the edge's offset line: the pose follows from t and theta.
                        lx = vx[edge] + t1 * ex[edge] + r * enx[edge]
                        ly = vy[edge] + t1 * ey[edge] + r * eny[edge]
                        tex, tey = sx + travelled * ux, sy + travelled * uy
                        x, y = tex - (c * lx - s * ly), tey - (s * lx + c * ly)
                        if record and k < cap:
                            modes[b, k] = mode
                        k += 1
                        continue
            if exact and mode == STICKING:
                rem = dist - travelled
                seg, turn = sticking_segment(pcx, pcy, -nlx, -nly, dlx, dly, m, c2, rem, MAX_STICK_TURN)
                if seg >= h:
                    # Again with the contact point of the segment's middle (the disc rolls by r turn).
                    rx, ry = -nly * r, nlx * r  # r perp(n_out)
                    seg, turn = sticking_segment(pcx - 0.5 * turn * rx, pcy - 0.5 * turn * ry, -nlx, -nly, dlx,
                                                 dly, m, c2, rem, MAX_STICK_TURN)
                if seg >= h:
                    th += turn
                    travelled += seg
                    c, s = math.cos(th), math.sin(th)
                    lx, ly = lx - turn * rx, ly - turn * ry
                    tex, tey = sx + travelled * ux, sy + travelled * uy
                    x, y = tex - (c * lx - s * ly), tey - (s * lx + c * ly)
                    sd2, n2x, n2y = _nearest(vx, vy, ex, ey, enx, eny, inv_ll, lx, ly)
                    err = sd2 - r
                    x += err * (c * n2x - s * n2y)
                    y += err * (s * n2x + c * n2y)
                    if abs(err) > slip_fraction * seg:
                        slips += 1
                    if record and k < cap:
                        modes[b, k] = STICKING
                    k += 1
                    continue
            if exact and mode != STICKING:
                # The midpoint rule: the twist of the half-way configuration.
                gx, gy = x + c * cfx - s * cfy, y + s * cfx + c * cfy
                ddx, ddy = _se2(0.5 * dx, 0.5 * dy, 0.5 * dth)
                gx += c * ddx - s * ddy
                gy += s * ddx + c * ddy
                tm = th + 0.5 * dth
                cm, sm = math.cos(tm), math.sin(tm)
                xm, ym = gx - (cm * cfx - sm * cfy), gy - (sm * cfx + cm * cfy)
                wx, wy = twx + 0.5 * h * ux - xm, twy + 0.5 * h * uy - ym
                mlx, mly = cm * wx + sm * wy, -sm * wx + cm * wy
                _, nmx, nmy = _nearest(vx, vy, ex, ey, enx, eny, inv_ll, mlx, mly)
                dmx, dmy = cm * ux + sm * uy, -sm * ux + cm * uy
                mx, my, mth, mmode = contact_twist_scalar(mlx - r * nmx - cfx, mly - r * nmy - cfy, -nmx, -nmy,
                                                          dmx * h, dmy * h, m, c2)
                if mmode != NO_CONTACT:
                    dx, dy, dth = mx, my, mth
            # One fixed step: the twist's exact SE(2) motion about the COF, then re-touch along the normal.
            gx, gy = x + c * cfx - s * cfy, y + s * cfx + c * cfy
            ddx, ddy = _se2(dx, dy, dth)
            gx += c * ddx - s * ddy
            gy += s * ddx + c * ddy
            th += dth
            c, s = math.cos(th), math.sin(th)
            x, y = gx - (c * cfx - s * cfy), gy - (s * cfx + c * cfy)
            x, y, err = retouch(x, y, c, s, twx + h * ux, twy + h * uy, vx, vy, ex, ey, enx, eny, inv_ll, r)
            if abs(err) > slip_fraction * h:
                slips += 1
            travelled += h
            if record and k < cap:
                modes[b, k] = mode
            k += 1
        out_poses[b, 0] = x
        out_poses[b, 1] = y
        out_poses[b, 2] = th
        out_slips[b] = slips
        n_modes[b] = k
    return unfinished
