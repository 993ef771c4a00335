"""The pusher-slider: one point contact on one pushed face, the ellipsoidal limit surface, continuous time.

Hogan and Rodriguez's form (2016, "Feedback control of the pusher-slider system"), with the ellipsoid of
`pushlab.models.limit_surface` (twist = (f, r x f / c^2) about the centre of friction, c its torque ratio).

Frames and units. The object frame is the outline's. The pushed face is a straight edge or a smooth convex
stretch of a curved outline (`pushlab.control.contact_curves`). At place s (m, arc length along the face) it has
the contact point p(s), the inward unit normal n(s), the tangent t(s) = perp(n(s)) (n turned by +90 deg) and the
curvature k(s) (1/m, 0 on a straight edge, > 0 convex): dp/ds = t, dn/ds = -k t, dt/ds = k n. On a straight
edge s is measured from the foot of the centre of friction (COF) on the edge's line, so the contact point is
p(s) = foot + s t, r = p - COF = -d n + s t (d > 0, the COF's distance to the edge's line).

- State z = (x, y, theta, s): the object frame's pose in the world (m, m, rad) and the contact place (m).
- Input u = (f_n, f_t, v_s): the contact force along n(s) and t(s), scaled so that the COF's velocity in the
  object frame equals (f_n n + f_t t) (m/s; mu_s and the mass drop out quasi-statically), and the slip: the tip's
  surface's velocity along t relative to the object's contact point (m/s). The pusher tip's velocity follows
  from (z, u) (`tip_velocity`): that is what the world is sent. Pushing only: f_n >= 0; sticking:
  |f_t| <= mu f_n and v_s = 0; sliding left (the tip slides along +t on the object): f_t = mu f_n, v_s >= 0;
  sliding right: f_t = -mu f_n, v_s <= 0.

Dynamics: omega = (r x f) / c^2 (on a straight edge -(d f_t + s f_n) / c^2); the origin's velocity in the object
frame is v_o = f - omega perp(cof); (x, y)' = R(theta) v_o, theta' = omega, s' = (v_s + tip_radius * omega) /
(1 + tip_radius * k). The tip_radius term is the disc tip rolling on the face: a tip that translates while its
contact sticks still moves its contact along the face by its radius per radian the object turns (a point pusher
has none); on a curve the disc's centre runs on the face's offset curve, longer than the face by 1 + r k.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pushlab.control.contact_curves import MIN_EDGE, START_RATIO, ContactCurve, curved_faces
from pushlab.errors import PushlabError
from pushlab.geometry import Polygon, Pose, cross, perpendicular
from pushlab.models.limit_surface import torque_ratio
from pushlab.params import PhysicalParams
from pushlab.push import DEFAULT_TIP_RADIUS

STICK, SLIDE_LEFT, SLIDE_RIGHT = "stick", "slide_left", "slide_right"
MODES = (STICK, SLIDE_LEFT, SLIDE_RIGHT)
STATE_SIZE, INPUT_SIZE = 4, 3


def _rotation(theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


@dataclass(frozen=True)
class PusherSlider:
    """The model of one pushed face (see the module docstring). Object frame, m.

    n, t: the face's inward normal and tangent at s = 0; foot: its point at s = 0 (on a straight edge the COF's foot
    on the edge's line); cof: the centre of friction; d: the COF's distance from the foot along n; c: the ellipsoid's
    torque ratio (m); mu: pusher friction; s_range: (low, high) of s on the face (its ends); tip_radius (m); edge:
    the edge's index (of a curved face: the outline's vertex at its start); curve: the curved face's samples, or None
    for a straight edge."""

    n: np.ndarray
    t: np.ndarray
    foot: np.ndarray
    cof: np.ndarray
    d: float
    c: float
    mu: float
    s_range: tuple[float, float]
    tip_radius: float = DEFAULT_TIP_RADIUS
    edge: int = 0
    curve: ContactCurve | None = None

    @classmethod
    def for_edge(cls, shape: Polygon, edge: int, params: PhysicalParams,
                 tip_radius: float = DEFAULT_TIP_RADIUS) -> PusherSlider:
        """The model of pushing `shape`'s edge `edge` (from vertex edge to edge+1) with scalar `params` (the COF,
        mu_p; c from uniform pressure over the outline about the COF, as the limit-surface model's default)."""
        if not 0 <= int(edge) < len(shape):
            raise PushlabError(f"edge must be in [0, {len(shape) - 1}] for this outline, got {edge}")
        edge = int(edge)
        cof = np.array([float(params.cof_x), float(params.cof_y)])
        n = -shape.normals[edge]
        t = perpendicular(n)
        a, b = shape.edge_starts[edge], shape.edge_ends[edge]
        d = float((cof - a) @ n)
        if d <= 0:
            raise PushlabError(f"edge {edge} does not face the centre of friction: push another edge")
        foot = cof - d * n
        ends = sorted((float((a - foot) @ t), float((b - foot) @ t)))
        c = float(torque_ratio(shape.vertices, cof[None])[0])
        return cls(n, t, foot, cof, d, c, float(params.mu_p), (ends[0], ends[1]), float(tip_radius), edge)

    @classmethod
    def facing_edges(cls, shape: Polygon, params: PhysicalParams,
                     tip_radius: float = DEFAULT_TIP_RADIUS) -> list[PusherSlider]:
        """The models of every face of `shape` that can be pushed towards the centre of friction: its straight
        edges of at least `MIN_EDGE` that face the COF (`for_edge`'s), in edge order, then its smooth convex
        stretches (`curved`)."""
        out = []
        for edge in np.nonzero(shape.edge_lengths >= MIN_EDGE)[0]:
            try:
                out.append(cls.for_edge(shape, int(edge), params, tip_radius))
            except PushlabError:
                continue
        return out + cls.curved(shape, params, tip_radius)

    @classmethod
    def curved(cls, shape: Polygon, params: PhysicalParams,
               tip_radius: float = DEFAULT_TIP_RADIUS) -> list[PusherSlider]:
        """The models of `shape`'s curved faces (`pushlab.control.contact_curves.curved_faces`) with scalar `params`
        (the COF, mu_p; c `START_RATIO` times uniform pressure's); none for an outline without runs of short edges."""
        cof = np.array([float(params.cof_x), float(params.cof_y)])
        faces = curved_faces(shape, cof, tip_radius)
        c = START_RATIO * float(torque_ratio(shape.vertices, cof[None])[0]) if faces else 0.0
        return [cls(face.n, perpendicular(face.n), face.foot, cof, float((cof - face.foot) @ face.n), c,
                    float(params.mu_p), face.s_range, float(tip_radius), face.vertex, face.curve) for face in faces]

    @property
    def heading_offset(self) -> float:
        """The angle (rad) of n at s = 0 in the object frame: the path's heading is theta plus it when pushing
        along n there (`heading_at` for another place)."""
        return math.atan2(self.n[1], self.n[0])

    def heading_at(self, s) -> np.ndarray:
        """The angle (rad) of the inward normal n(s) in the object frame at places s (array)."""
        s = np.asarray(s, float)
        if self.curve is None:
            return np.full(s.shape, self.heading_offset)
        return np.interp(s, self.curve.s, self.curve.psi)

    def frame(self, s) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The face at places s (K,): p (K, 2), n (K, 2), t (K, 2) and the curvature k (K,) (object frame, m; 1/m),
        constant between the curve's samples (`ContactCurve.at`), so k's own derivative never enters."""
        s = np.atleast_1d(np.asarray(s, float))
        if self.curve is not None:
            return self.curve.at(s)
        return (self.foot + s[:, None] * self.t, np.broadcast_to(self.n, (len(s), 2)),
                np.broadcast_to(self.t, (len(s), 2)), np.zeros(len(s)))

    def moment_arms(self, s) -> tuple[np.ndarray, np.ndarray]:
        """r x n(s) and r x t(s) (m) at places s, r the contact point less the COF: omega = (f_n r x n + f_t r x t)
        / c^2 (on a straight edge -s and -d)."""
        p, n, t, _ = self.frame(s)
        r = p - self.cof
        return cross(r, n), cross(r, t)

    def contact_point(self, s: float) -> np.ndarray:
        """The contact point on the face (object frame, m) at place s."""
        return self.frame(s)[0][0]

    def normal(self, s: float) -> np.ndarray:
        """The face's inward unit normal (object frame) at place s."""
        return self.frame(s)[1][0]

    def tangent(self, s: float) -> np.ndarray:
        """The face's tangent t = perp(n) (object frame) at place s."""
        return self.frame(s)[2][0]

    def tip_local(self, s: float) -> np.ndarray:
        """The tip centre touching the face at s (object frame, m): out along -n by the tip radius."""
        p, n, _, _ = self.frame(s)
        return p[0] - self.tip_radius * n[0]

    def tip_position(self, z) -> np.ndarray:
        """The tip centre in the world (m) for state z."""
        return Pose(float(z[0]), float(z[1]), float(z[2])).to_world(self.tip_local(float(z[3])))

    def place_of(self, pose: Pose, tip_world) -> tuple[float, float]:
        """The contact place s (m) of a tip at `tip_world` (world, m) on this face of the object at `pose`, and
        the gap (m) between the tip's surface and the face (its tangent line there; negative when pressed in)."""
        local = pose.to_object(np.asarray(tip_world, float))
        if self.curve is None:
            local = local - self.foot
            return float(local @ self.t), float(-(local @ self.n) - self.tip_radius)
        # The nearest point of the tip centre's path (the offset curve) on the sampled face.
        curve = self.curve
        centres = curve.p - self.tip_radius * np.column_stack([np.cos(curve.psi), np.sin(curve.psi)])
        seg = np.diff(centres, axis=0)
        frac = np.clip(np.einsum("ij,ij->i", local - centres[:-1], seg) / np.einsum("ij,ij->i", seg, seg), 0, 1)
        near = centres[:-1] + frac[:, None] * seg
        i = int(np.argmin(np.einsum("ij,ij->i", local - near, local - near)))
        s = float(curve.s[i] + frac[i] * (curve.s[i + 1] - curve.s[i]))
        p, n, _, _ = self.frame(s)
        return s, float(-((local - p[0]) @ n[0]) - self.tip_radius)

    def omega(self, z, u) -> float:
        """The object's turn rate (rad/s)."""
        arm_n, arm_t = self.moment_arms(float(z[3]))
        return float(arm_n[0] * u[0] + arm_t[0] * u[1]) / self.c**2

    def dynamics(self, z, u) -> np.ndarray:
        """z' (4,) for state z (4,) and input u (3,) (units in the module docstring): the plain one-point form."""
        z, u = np.asarray(z, float), np.asarray(u, float)
        p, n, t, k = (v[0] for v in self.frame(float(z[3])))
        force = u[0] * n + u[1] * t
        r = p - self.cof
        w = float(r[0] * force[1] - r[1] * force[0]) / self.c**2
        v_o = force - w * perpendicular(self.cof)
        xy = _rotation(z[2]) @ v_o
        return np.array([xy[0], xy[1], w, (u[2] + self.tip_radius * w) / (1.0 + self.tip_radius * k)])

    def jacobians(self, z, u) -> tuple[np.ndarray, np.ndarray]:
        """df/dz (4, 4) and df/du (4, 3) at (z, u), in closed form (`linearised` at one point)."""
        _, a, b, _ = self.linearised(np.asarray(z, float)[None], np.asarray(u, float)[None])
        return a[0], b[0]

    def linearised(self, z, u) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The dynamics, their Jacobians and the tip velocity map at N points at once, in closed form: z (N, 4),
        u (N, 3) give f (N, 4), df/dz (N, 4, 4), df/du (N, 4, 3) and G (N, 2, 3) (`tip_velocity_map`)."""
        z, u = np.asarray(z, float), np.asarray(u, float)
        count, c2, r_tip = len(z), self.c**2, self.tip_radius
        cos, sin = np.cos(z[:, 2]), np.sin(z[:, 2])
        rot = np.stack([np.stack([cos, -sin], -1), np.stack([sin, cos], -1)], -2)
        drot = np.stack([np.stack([-sin, -cos], -1), np.stack([cos, -sin], -1)], -2)
        pc = perpendicular(self.cof)
        p, n, t, k = self.frame(z[:, 3])
        r = p - self.cof
        fn, ft, slip = u[:, :1], u[:, 1:2], u[:, 2]
        force = fn * n + ft * t
        dforce_ds = k[:, None] * (ft * n - fn * t)  # dn/ds = -k t, dt/ds = k n
        arm_n, arm_t = cross(r, n), cross(r, t)
        w = cross(r, force) / c2
        dw_ds = (cross(t, force) + cross(r, dforce_ds)) / c2
        dw_dfn, dw_dft = arm_n / c2, arm_t / c2
        v_o = force - w[:, None] * pc
        roll = 1.0 + r_tip * k  # the tip centre's path is this much longer than the face's
        s_dot = (slip + r_tip * w) / roll
        f = np.column_stack([np.einsum("kij,kj->ki", rot, v_o), w, s_dot])
        a = np.zeros((count, STATE_SIZE, STATE_SIZE))
        a[:, :2, 2] = np.einsum("kij,kj->ki", drot, v_o)
        a[:, :2, 3] = np.einsum("kij,kj->ki", rot, dforce_ds - dw_ds[:, None] * pc)
        a[:, 2, 3] = dw_ds
        a[:, 3, 3] = r_tip * dw_ds / roll
        b = np.zeros((count, STATE_SIZE, INPUT_SIZE))
        b[:, :2, 0] = np.einsum("kij,kj->ki", rot, n - dw_dfn[:, None] * pc)
        b[:, :2, 1] = np.einsum("kij,kj->ki", rot, t - dw_dft[:, None] * pc)
        b[:, 2, 0], b[:, 2, 1] = dw_dfn, dw_dft
        b[:, 3, 0], b[:, 3, 1], b[:, 3, 2] = r_tip * dw_dfn / roll, r_tip * dw_dft / roll, 1.0 / roll
        # The tip's velocity: the object's contact point (its velocity per unit turn about the COF: perp(r)) plus
        # the slip along t.
        dw = np.column_stack([arm_n, arm_t, np.zeros(count)]) / c2
        g = np.stack([n, t, t], axis=-1)
        return f, a, b, g + perpendicular(r)[:, :, None] * dw[:, None, :]

    def tip_velocity_map(self, z) -> np.ndarray:
        """G (2, 3) with the tip's velocity in the object frame = G u at state z (m/s): the velocity of the object's
        contact point plus the slip along t (the disc translates, so its centre moves as its contact point)."""
        p, n, t, _ = (v[0] for v in self.frame(float(z[3])))
        r = p - self.cof
        dw = np.array([cross(r, n), cross(r, t), 0.0]) / self.c**2  # omega = dw . u (the moment arms over c^2)
        g = np.column_stack([n, t, t])
        return g + np.outer(perpendicular(r), dw)

    def tip_velocity(self, z, u) -> np.ndarray:
        """The tip's world velocity (m/s) that realises input u at state z."""
        return _rotation(float(z[2])) @ (self.tip_velocity_map(z) @ np.asarray(u, float))
