"""Compiled (numba) kernel of the exact limit-surface model: the support's friction summed point by point.

The support is a set of points (sx, sy) of the object frame (m) with pressure weights sw (summing to
1); a body twist xi = (vx, vy, w) (velocity of the object frame's origin in the object frame, and the
turn rate) moves support point r at V(r) = (vx - w r_y, vy + w r_x). Coulomb friction at every point
dissipates D(xi) = sum sw |V(r_i)| (per unit mu_s m g, which drops out quasi-statically), and the
friction wrench the pusher must supply is its gradient W = (F, M) = sum sw (V^_i, r_i x V^_i): the exact
limit surface of the pressure distribution, of which the ellipsoid is an approximation.

A disc tip pushes at contact point p with unit inward normal n, tangent t = perp(n), pusher friction mu.
Per unit of tip travel u (object frame) the contact point of the object moves at u + sigma t
(sigma = 0: sticking; the tip keeps contact to first order), so xi(w, sigma) = (u + sigma t - w perp(p), w).
Two conditions fix (w, sigma):
- the wrench is a pure force through p: g1 = M - p x F = dD/dw = 0. D is convex in xi, so for fixed
  sigma g1 rises monotonically in w and has one root (Newton from the last root, else safeguarded
  Newton on a bracket);
- sticking (sigma = 0) if F lies in the friction cone, |F.t| <= mu F.n; else the contact slides and F
  lies on the cone edge it left, n + s mu t: g2 = F.(t - s mu n) = 0, solved in sigma (safeguarded
  Newton, its derivative through the implicit w(sigma)).
A tiny velocity floor (VEL_EPS) keeps |V_i| > 0 when the centre of rotation sits on a support point.

Frames: vertices and support in the object frame (m); poses, tips, directions in the world frame
(m, rad). Single-threaded, deterministic, cached on disk (`cache=True`).
"""

from __future__ import annotations

import math

from numba import njit

from pushlab.models.base import NO_CONTACT, SLIDING_LEFT, SLIDING_RIGHT, STICKING
from pushlab.models.limit_surface_kernel import _se2, retouch
from pushlab.models.thesis_kernel import _first_touch, _nearest, polygon_edges

VEL_EPS = 1e-9  # m per m of tip travel: floor of a support point's speed
ROOT_TOL = 1e-12  # relative tolerance of the root solves
MAX_ITER = 100  # iterations of each root solve (bracketing included)
NEWTON_FIRST = 8  # plain Newton iterations tried before bracketing
NEWTON_REACH = 0.5  # the longest plain Newton step, in units of the turn-rate scale


@njit(cache=True)
def _sums(sx, sy, sw, px, py, ax, ay, w, tx, ty):
    """For contact-point velocity (ax, ay) and turn rate w: F (2), g1 = M - p x F, dg1/dw, and the
    derivatives of F along w and along sliding direction (tx, ty): (fx, fy, g1, h11, fwx, fwy, ftx, fty, h1t).
    V_i = a + w perp(r_i - p); q_i = perp(r_i - p) = dV_i/dw."""
    fx = fy = g1 = h11 = fwx = fwy = ftx = fty = h1t = 0.0
    for i in range(sx.shape[0]):
        qx, qy = py - sy[i], sx[i] - px
        vx, vy = ax + w * qx, ay + w * qy
        nrm = math.sqrt(vx * vx + vy * vy + VEL_EPS * VEL_EPS)
        inv = 1.0 / nrm
        hx, hy = vx * inv, vy * inv
        wi = sw[i]
        fx += wi * hx
        fy += wi * hy
        qh = qx * hx + qy * hy
        th = tx * hx + ty * hy
        g1 += wi * qh
        # P = (I - h h^T) / |V|: dV^ = P dV.
        pqx, pqy = (qx - qh * hx) * inv, (qy - qh * hy) * inv
        ptx, pty = (tx - th * hx) * inv, (ty - th * hy) * inv
        h11 += wi * (qx * pqx + qy * pqy)
        h1t += wi * (qx * ptx + qy * pty)
        fwx += wi * pqx
        fwy += wi * pqy
        ftx += wi * ptx
        fty += wi * pty
    return fx, fy, g1, h11, fwx, fwy, ftx, fty, h1t


@njit(cache=True)
def _solve_w(sx, sy, sw, px, py, ax, ay, w0, scale, tx, ty):
    """The turn rate w (rad per m of tip travel) with g1 = 0 for contact-point velocity (ax, ay), from w0;
    scale (1/m) sizes the bracket search. Returns w and `_sums` there."""
    # Plain Newton from the warm start first: from the previous step's root it converges in a few
    # iterations; a step longer than NEWTON_REACH * scale or no convergence falls back to the bracket.
    w = w0
    for _ in range(NEWTON_FIRST):
        out = _sums(sx, sy, sw, px, py, ax, ay, w, tx, ty)
        if not out[3] > 0.0:
            break
        step = out[2] / out[3]
        if abs(step) > NEWTON_REACH * scale:
            break
        w -= step
        if abs(step) <= ROOT_TOL * (abs(w) + scale):
            return w, _sums(sx, sy, sw, px, py, ax, ay, w, tx, ty)
    w = w0
    out = _sums(sx, sy, sw, px, py, ax, ay, w, tx, ty)
    g = out[2]
    # Bracket the root: g rises with w.
    lo, hi = w, w
    glo, ghi = g, g
    d = scale
    k = 0
    while glo > 0.0 and k < MAX_ITER:
        hi, ghi = lo, glo
        lo = lo - d
        d *= 2.0
        glo = _sums(sx, sy, sw, px, py, ax, ay, lo, tx, ty)[2]
        k += 1
    while ghi < 0.0 and k < MAX_ITER:
        lo, glo = hi, ghi
        hi = hi + d
        d *= 2.0
        ghi = _sums(sx, sy, sw, px, py, ax, ay, hi, tx, ty)[2]
        k += 1
    if g == 0.0:
        return w, out
    w = lo if abs(glo) < abs(ghi) else hi
    for _ in range(MAX_ITER):
        out = _sums(sx, sy, sw, px, py, ax, ay, w, tx, ty)
        g, dg = out[2], out[3]
        if g > 0.0:
            hi = w
        else:
            lo = w
        step = g / dg if dg > 0.0 else 0.0
        nxt = w - step
        if not (lo < nxt < hi) or dg <= 0.0:
            nxt = 0.5 * (lo + hi)
        if abs(nxt - w) <= ROOT_TOL * (abs(w) + scale) or hi - lo <= ROOT_TOL * (abs(w) + scale):
            w = nxt
            break
        w = nxt
    return w, _sums(sx, sy, sw, px, py, ax, ay, w, tx, ty)


@njit(cache=True)
def contact_twist_exact(sx, sy, sw, px, py, nx, ny, ux, uy, mu, w0, sigma0, scale):
    """The object's twist per unit of tip travel under the exact limit surface of support (sx, sy, sw).

    (px, py): contact point, (nx, ny): unit inward normal, (ux, uy): the tip's unit direction, object
    frame (m); mu: pusher friction; w0, sigma0: warm starts; scale (1/m): about 1 / the support's size.
    Returns (vx, vy, w, sigma, mode, fx, fy): the origin's velocity (m/m) and turn rate (rad/m), the
    contact's slip rate along perp(n) (m/m), STICKING / SLIDING_LEFT / SLIDING_RIGHT (NO_CONTACT when the
    tip leaves), and the friction force F (direction of the contact force, per unit mu_s m g)."""
    tx, ty = -ny, nx
    if ux * nx + uy * ny <= 0.0:
        return 0.0, 0.0, 0.0, 0.0, NO_CONTACT, 0.0, 0.0
    w, out = _solve_w(sx, sy, sw, px, py, ux, uy, w0, scale, tx, ty)
    fx, fy = out[0], out[1]
    fn, ft = fx * nx + fy * ny, fx * tx + fy * ty
    sigma = 0.0
    mode = STICKING
    if abs(ft) > mu * fn:
        side = 1.0 if ft > 0.0 else -1.0
        mode = SLIDING_LEFT if side > 0.0 else SLIDING_RIGHT
        cx, cy = tx - side * mu * nx, ty - side * mu * ny  # F . c = 0 on the cone edge n + side mu t
        # g2(sigma) = F . c rises with sigma (F turns towards the contact's slip): bracket, then Newton.
        lo, hi = -math.inf, math.inf
        sigma = sigma0 if sigma0 * side < 0.0 else 0.0
        d = 1.0
        for _ in range(MAX_ITER):
            w, out = _solve_w(sx, sy, sw, px, py, ux + sigma * tx, uy + sigma * ty, w, scale, tx, ty)
            fx, fy = out[0], out[1]
            g2 = fx * cx + fy * cy
            # dg2/dsigma along the root w(sigma): dF/dsigma + dF/dw dw/dsigma, dw/dsigma = -h1t / h11.
            dw = -out[8] / out[3] if out[3] > 0.0 else 0.0
            dg2 = (out[6] + out[4] * dw) * cx + (out[7] + out[5] * dw) * cy
            if g2 > 0.0:
                hi = sigma
            else:
                lo = sigma
            nxt = sigma - g2 / dg2 if dg2 > 0.0 else math.nan
            if not (lo < nxt < hi):
                if math.isinf(lo):
                    nxt = sigma - d
                    d *= 2.0
                elif math.isinf(hi):
                    nxt = sigma + d
                    d *= 2.0
                else:
                    nxt = 0.5 * (lo + hi)
            if abs(nxt - sigma) <= ROOT_TOL * (1.0 + abs(sigma)):
                sigma = nxt
                break
            sigma = nxt
        w, out = _solve_w(sx, sy, sw, px, py, ux + sigma * tx, uy + sigma * ty, w, scale, tx, ty)
        fx, fy = out[0], out[1]
    ax, ay = ux + sigma * tx, uy + sigma * ty
    # The origin's velocity: the contact point's minus the turn's share, v = a - w perp(p).
    return ax + w * py, ay - w * px, w, sigma, mode, fx, fy


@njit(cache=True)
def rollout_batch(verts, sx, sy, sw, poses, starts, directions, distances, mu, r, step, contact_tol,
                  slip_fraction, out_poses, out_slips, modes, n_modes, record):
    """Push every object of the batch (midpoint rule in steps of `step` m of tip travel while in contact);
    fills out_poses (B, 3), out_slips (B,), n_modes (B,) and, if record, modes (B, S) (pre-filled with -1).
    verts: (V, 2) counter-clockwise outline (convex or not); sx, sy, sw: the support (object frame, m,
    weights summing to 1); mu: (B,) pusher friction. Returns the number of pushes cut by the guard."""
    vx, vy, ex, ey, enx, eny, inv_ll = polygon_edges(verts)
    size = 0.0
    for i in range(vx.shape[0]):
        size = max(size, math.sqrt(vx[i] * vx[i] + vy[i] * vy[i]))
    scale = 1.0 / max(size, 1e-6)
    cap = modes.shape[1]
    unfinished = 0
    for b in range(poses.shape[0]):
        x, y, th = poses[b, 0], poses[b, 1], poses[b, 2]
        tsx, tsy = starts[b, 0], starts[b, 1]
        ux, uy = math.cos(directions[b]), math.sin(directions[b])
        dist = distances[b]
        m = mu[b]
        slips = 0
        k = 0
        travelled = 0.0
        w_warm = sigma_warm = 0.0
        guard = int(math.ceil(dist / step)) * 3 + 10
        it = 0
        while travelled < dist - 1e-12:
            it += 1
            if it > guard:
                unfinished += 1
                break
            c, s = math.cos(th), math.sin(th)
            twx, twy = tsx + travelled * ux, tsy + travelled * uy
            wx, wy = twx - x, twy - y
            lx, ly = c * wx + s * wy, -s * wx + c * wy
            dlx, dly = c * ux + s * uy, -s * ux + c * uy
            sd, nlx, nly = _nearest(vx, vy, ex, ey, enx, eny, inv_ll, lx, ly)
            pushing = sd - r <= contact_tol and dlx * nlx + dly * nly < 0.0
            if not pushing:  # free: to the end of the push or the next contact, whichever is first
                adv = dist - travelled
                if sd > r + 1e-12:
                    adv = min(adv, _first_touch(vx, vy, ex, ey, enx, eny, inv_ll, lx, ly, dlx, dly, r)[0])
                else:  # touching but leaving: leave for one step
                    adv = min(step, adv)
                travelled += adv
                if record and k < cap:
                    modes[b, k] = NO_CONTACT
                k += 1
                continue
            h = min(step, dist - travelled)
            # The twist at the step's start, then at its middle (midpoint rule).
            ovx, ovy, ow, osg, mode, _, _ = contact_twist_exact(sx, sy, sw, lx - sd * nlx, ly - sd * nly, -nlx,
                                                                -nly, dlx, dly, m, w_warm, sigma_warm, scale)
            ddx, ddy = _se2(0.5 * h * ovx, 0.5 * h * ovy, 0.5 * h * ow)
            xm, ym = x + c * ddx - s * ddy, y + s * ddx + c * ddy
            tm = th + 0.5 * h * ow
            cm, sm = math.cos(tm), math.sin(tm)
            wx, wy = twx + 0.5 * h * ux - xm, twy + 0.5 * h * uy - ym
            mlx, mly = cm * wx + sm * wy, -sm * wx + cm * wy
            sdm, nmx, nmy = _nearest(vx, vy, ex, ey, enx, eny, inv_ll, mlx, mly)
            dmx, dmy = cm * ux + sm * uy, -sm * ux + cm * uy
            mvx, mvy, mw, msg, mmode, _, _ = contact_twist_exact(sx, sy, sw, mlx - r * nmx, mly - r * nmy, -nmx,
                                                                 -nmy, dmx, dmy, m, ow, osg, scale)
            if mmode != NO_CONTACT:
                ovx, ovy, ow, osg = mvx, mvy, mw, msg
            w_warm, sigma_warm = ow, osg
            ddx, ddy = _se2(h * ovx, h * ovy, h * ow)
            x += c * ddx - s * ddy
            y += s * ddx + c * ddy
            th += h * ow
            # Re-touch along the normal (removes the integration's second-order drift).
            c, s = math.cos(th), math.sin(th)
            x, y, err = retouch(x, y, c, s, twx + h * ux, twy + h * uy, vx, vy, ex, ey, enx, eny, inv_ll, r)
            if abs(err) > slip_fraction * h:
                slips += 1
            travelled += h
            if record and k < cap:
                modes[b, k] = mode
            k += 1
        out_poses[b, 0] = x
        out_poses[b, 1] = y
        out_poses[b, 2] = (th + math.pi) % (2.0 * math.pi) - math.pi
        out_slips[b] = slips
        n_modes[b] = k
    return unfinished
