"""The pusher-slider: one point contact on one straight edge, the ellipsoidal limit surface, continuous time.

Hogan and Rodriguez's form (2016, "Feedback control of the pusher-slider system"), with the ellipsoid of
`pushlab.models.limit_surface` (twist = (f, r x f / c^2) about the centre of friction, c its torque ratio).

Frames and units. The object frame is the outline's; the pushed edge has inward unit normal n and tangent
t = perp(n) (n turned by +90 deg); s (m) is the contact's place along t measured from the foot of the centre of
friction (COF) on the edge's line, so the contact point is r = -d n + s t from the COF (d > 0, the COF's
distance to the edge's line).

- State z = (x, y, theta, s): the object frame's pose in the world (m, m, rad) and the contact place (m).
- Input u = (f_n, f_t, v_s): the contact force along n and t, scaled so that the COF's velocity in the object
  frame equals (f_n n + f_t t) (m/s; mu_s and the mass drop out quasi-statically), and the slip: the tip's
  surface's velocity along t relative to the object's contact point (m/s). The pusher tip's velocity follows
  from (z, u) (`tip_velocity`): that is what the world is sent. Pushing only: f_n >= 0; sticking:
  |f_t| <= mu f_n and v_s = 0; sliding left (the tip slides along +t on the object): f_t = mu f_n, v_s >= 0;
  sliding right: f_t = -mu f_n, v_s <= 0.

Dynamics: omega = (r x f) / c^2 = -(d f_t + s f_n) / c^2; the origin's velocity in the object frame is
v_o = f - omega perp(cof); (x, y)' = R(theta) v_o, theta' = omega, s' = v_s + tip_radius * omega. The last
term is the disc tip rolling on the edge: a tip that translates while its contact sticks still moves its
contact along the edge by its radius per radian the object turns (a point pusher has none).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pushlab.errors import PushlabError
from pushlab.geometry import Polygon, Pose
from pushlab.models.limit_surface import torque_ratio
from pushlab.params import PhysicalParams
from pushlab.push import DEFAULT_TIP_RADIUS

STICK, SLIDE_LEFT, SLIDE_RIGHT = "stick", "slide_left", "slide_right"
MODES = (STICK, SLIDE_LEFT, SLIDE_RIGHT)
STATE_SIZE, INPUT_SIZE = 4, 3


def _perp(v: np.ndarray) -> np.ndarray:
    return np.array([-v[1], v[0]])


def _rotation(theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


@dataclass(frozen=True)
class PusherSlider:
    """The model of one pushed edge (see the module docstring). Object frame, m.

    n, t: the edge's inward normal and tangent; foot: the COF's foot on the edge's line; cof: the centre of
    friction; d: the COF's distance to the line; c: the ellipsoid's torque ratio (m); mu: pusher friction;
    s_range: (low, high) of s on the edge (its ends); tip_radius (m)."""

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
        t = _perp(n)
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
        """The models of every edge of `shape` that faces the centre of friction (`for_edge`'s), in edge order."""
        out = []
        for edge in range(len(shape)):
            try:
                out.append(cls.for_edge(shape, edge, params, tip_radius))
            except PushlabError:
                continue
        return out

    @property
    def heading_offset(self) -> float:
        """The angle (rad) of n in the object frame: the path's heading is theta plus it when pushing along n."""
        return math.atan2(self.n[1], self.n[0])

    def contact_point(self, s: float) -> np.ndarray:
        """The contact point on the edge (object frame, m) at place s."""
        return self.foot + s * self.t

    def tip_local(self, s: float) -> np.ndarray:
        """The tip centre touching the edge at s (object frame, m): out along -n by the tip radius."""
        return self.contact_point(s) - self.tip_radius * self.n

    def tip_position(self, z) -> np.ndarray:
        """The tip centre in the world (m) for state z."""
        return Pose(float(z[0]), float(z[1]), float(z[2])).to_world(self.tip_local(float(z[3])))

    def place_of(self, pose: Pose, tip_world) -> tuple[float, float]:
        """The contact place s (m) of a tip at `tip_world` (world, m) on this edge of the object at `pose`, and
        the gap (m) between the tip's surface and the edge's line (negative when pressed in)."""
        local = pose.to_object(np.asarray(tip_world, float)) - self.foot
        return float(local @ self.t), float(-(local @ self.n) - self.tip_radius)

    def omega(self, z, u) -> float:
        """The object's turn rate (rad/s)."""
        return -(self.d * u[1] + z[3] * u[0]) / self.c**2

    def dynamics(self, z, u) -> np.ndarray:
        """z' (4,) for state z (4,) and input u (3,) (units in the module docstring)."""
        z, u = np.asarray(z, float), np.asarray(u, float)
        w = self.omega(z, u)
        v_o = u[0] * self.n + u[1] * self.t - w * _perp(self.cof)
        xy = _rotation(z[2]) @ v_o
        return np.array([xy[0], xy[1], w, u[2] + self.tip_radius * w])

    def jacobians(self, z, u) -> tuple[np.ndarray, np.ndarray]:
        """df/dz (4, 4) and df/du (4, 3) at (z, u), in closed form."""
        z, u = np.asarray(z, float), np.asarray(u, float)
        rot = _rotation(z[2])
        drot = np.array([[-math.sin(z[2]), -math.cos(z[2])], [math.cos(z[2]), -math.sin(z[2])]])
        pc = _perp(self.cof)
        w = self.omega(z, u)
        v_o = u[0] * self.n + u[1] * self.t - w * pc
        c2 = self.c**2
        a = np.zeros((STATE_SIZE, STATE_SIZE))
        a[:2, 2] = drot @ v_o
        dw_ds = -u[0] / c2
        a[:2, 3] = rot @ (-pc * dw_ds)
        a[2, 3] = dw_ds
        a[3, 3] = self.tip_radius * dw_ds
        b = np.zeros((STATE_SIZE, INPUT_SIZE))
        dw_dfn, dw_dft = -z[3] / c2, -self.d / c2
        b[:2, 0] = rot @ (self.n - pc * dw_dfn)
        b[:2, 1] = rot @ (self.t - pc * dw_dft)
        b[2, 0], b[2, 1] = dw_dfn, dw_dft
        b[3, 0], b[3, 1], b[3, 2] = self.tip_radius * dw_dfn, self.tip_radius * dw_dft, 1.0
        return a, b

    def linearised(self, z, u) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """`dynamics`, `jacobians` and `tip_velocity_map` at N points at once: z (N, 4), u (N, 3) give f (N, 4),
        df/dz (N, 4, 4), df/du (N, 4, 3) and G (N, 2, 3), the same values as the one-point methods."""
        z, u = np.asarray(z, float), np.asarray(u, float)
        k, c2, r = len(z), self.c**2, self.tip_radius
        cos, sin = np.cos(z[:, 2]), np.sin(z[:, 2])
        rot = np.stack([np.stack([cos, -sin], -1), np.stack([sin, cos], -1)], -2)
        drot = np.stack([np.stack([-sin, -cos], -1), np.stack([cos, -sin], -1)], -2)
        pc = _perp(self.cof)
        w = -(self.d * u[:, 1] + z[:, 3] * u[:, 0]) / c2
        v_o = u[:, :1] * self.n + u[:, 1:2] * self.t - w[:, None] * pc
        f = np.column_stack([np.einsum("kij,kj->ki", rot, v_o), w, u[:, 2] + r * w])
        a = np.zeros((k, STATE_SIZE, STATE_SIZE))
        a[:, :2, 2] = np.einsum("kij,kj->ki", drot, v_o)
        dw_ds = -u[:, 0] / c2
        a[:, :2, 3] = rot @ -pc * dw_ds[:, None]
        a[:, 2, 3], a[:, 3, 3] = dw_ds, r * dw_ds
        b = np.zeros((k, STATE_SIZE, INPUT_SIZE))
        dw_dfn, dw_dft = -z[:, 3] / c2, -self.d / c2
        b[:, :2, 0] = np.einsum("kij,kj->ki", rot, self.n - np.outer(dw_dfn, pc))
        b[:, :2, 1] = rot @ (self.t - pc * dw_dft)
        b[:, 2, 0], b[:, 2, 1] = dw_dfn, dw_dft
        b[:, 3, 0], b[:, 3, 1], b[:, 3, 2] = r * dw_dfn, r * dw_dft, 1.0
        arm = (self.foot - self.cof) + z[:, 3:4] * self.t  # contact point less the COF, then a quarter turn
        arm = np.column_stack([-arm[:, 1], arm[:, 0]])
        dw = np.column_stack([-z[:, 3], np.full(k, -self.d), np.zeros(k)]) / c2
        g = np.zeros((k, 2, INPUT_SIZE))
        g[:, :, 0], g[:, :, 1], g[:, :, 2] = self.n, self.t, self.t
        return f, a, b, g + arm[:, :, None] * dw[:, None, :]

    def tip_velocity_map(self, z) -> np.ndarray:
        """G (2, 3) with the tip's velocity in the object frame = G u at state z (m/s): the velocity of the object's
        contact point plus the slip along t (the disc translates, so its centre moves as its contact point)."""
        s = float(z[3])
        arm = _perp(self.contact_point(s) - self.cof)  # a point's velocity per unit turn about the COF
        dw = np.array([-s, -self.d, 0.0]) / self.c**2  # omega = dw . u
        g = np.zeros((2, INPUT_SIZE))
        g[:, 0], g[:, 1], g[:, 2] = self.n, self.t, self.t
        return g + np.outer(arm, dw)

    def tip_velocity(self, z, u) -> np.ndarray:
        """The tip's world velocity (m/s) that realises input u at state z."""
        return _rotation(float(z[2])) @ (self.tip_velocity_map(z) @ np.asarray(u, float))
