"""Reference paths for continuous pushing: `line:L`, `circle:R`, `eight:R` and `goal:X,Y,DEG`, at a speed.

A path is the centre of friction's (COF's) path in the world, pushed with a sticking contact: a path of
curvature kappa at speed v turns the object at omega = v kappa, which the pusher-slider's
omega = (f_n r x n(s) + f_t r x t(s)) / c^2 gives with the push along the face's inward normal (f_t = 0) at the
place s where r x n(s) = c^2 kappa (on a straight edge r x n = -s: s = -c^2 kappa), while that place is on the
usable face. Where it is not (a torque ratio c too large for the face: corner feet), the contact stays at the
usable end and the push leans by the angle beta from the normal towards the turn, cos(beta) r x n + sin(beta)
r x t = c^2 kappa (f_n = v cos beta, f_t = v sin beta); the object's heading is the path's heading minus the
normal's angle at the contact (`PusherSlider.heading_at`; on a straight edge `heading_offset`) minus beta, the
lean kept within `CONE_SHARE` of the friction cone. On a curved face the normal turns as the contact moves, so a
change of curvature also turns the object against its path. Every path is a curvature profile kappa(sigma) over
arc length sigma (m), integrated in steps of `STEP`; where the curvature jumps (the eight's crossing, a Dubins
path's joints) it is smoothed by a moving average over `RAMP` of arc length, so the contact slides along the
face at a finite rate there. The path starts at the object's start pose.

- line:L -- straight ahead for L m; circle:R -- one lap turning left; eight:R -- a left lap then a right lap of
  radius R (two lobes), the curvature's sign change smoothed at the crossing;
- goal:X,Y,DEG -- the shortest curvature-bounded (Dubins, OMPL's `DubinsStateSpace`) path of the COF to the
  pose (X m, Y m, DEG degrees, world frame), its turning radius `GOAL_RADIUS` or, when larger, the least the
  face allows (c^2 / the largest usable moment arm) over `GOAL_REACH` (the feedback's share of the turn), then
  smoothed over `GOAL_RAMP`; the smoothing's small end error is spread linearly along the path so it still ends
  exactly at the goal. On a curved face the object's heading against its path depends on where the contact is
  (the normal turns along the face), so the Dubins path is that of a point ahead of the COF whose heading does
  not (`_turn_point`, `_curved_goal`).

Past the path's end the reference stands still at its end (zero input).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from pushlab.control.pusher_slider import PusherSlider
from pushlab.errors import PushlabError
from pushlab.geometry import Polygon, Pose, angle_difference, to_world_frames

STEP = 0.0005  # m of arc length between reference samples
RAMP = 0.15  # m of arc length over which a curvature jump is smoothed
EDGE_MARGIN = 0.1  # the fraction of the edge kept clear at each end for the reference contact
CONE_SHARE = 0.8  # the push's lean stays within this share of the friction cone (tan beta <= 0.8 mu)
GOAL_RADIUS = 0.08  # m, the least turning radius of a goal path (or the edge's own least / GOAL_REACH, when larger)
GOAL_REACH = 0.7  # a goal path turns at most this share of the edge's tightest: the rest is the controller's
GOAL_RAMP = 0.04  # m: a goal path's joints are smoothed over this (its arcs are short)
# m: and on a curved face over this: its contact slides further between a turn's place and the centre, and the slide
# (sliding, its force on the cone's edge) turns the object off its reference while it lasts: eased over twice as long
CURVED_RAMP = 0.08
MAX_LENGTH = 5.0  # m, the longest path accepted
PATH_KINDS = ("line", "circle", "eight", "goal")


@dataclass(frozen=True)
class Reference:
    """A sampled reference: arc length sigma (M,) m, the COF's world position cof (M, 2), heading phi (M,) rad,
    curvature kappa (M,) 1/m, contact place s (M,) m and its slope ds/dsigma (M,), the push's lean beta (M,)
    rad from the edge's normal; speed m/s; `goal` the pose to reach (world) for a goal path, else None."""

    text: str
    slider: PusherSlider
    speed: float
    sigma: np.ndarray
    cof: np.ndarray
    phi: np.ndarray
    kappa: np.ndarray
    s: np.ndarray
    s_slope: np.ndarray
    beta: np.ndarray
    goal: Pose | None = None

    @property
    def length(self) -> float:
        return float(self.sigma[-1])

    @property
    def duration(self) -> float:
        """Time (s) to run the path at the speed."""
        return self.length / self.speed

    def states(self, times) -> tuple[np.ndarray, np.ndarray]:
        """Reference states (K, 4) and inputs (K, 3) at times (K,) s from the path's start."""
        times = np.atleast_1d(np.asarray(times, float))
        sig = np.clip(self.speed * times, 0.0, self.length)
        moving = (times * self.speed < self.length)
        cof = np.stack([np.interp(sig, self.sigma, self.cof[:, k]) for k in range(2)], axis=1)
        phi = np.interp(sig, self.sigma, self.phi)
        s = np.interp(sig, self.sigma, self.s)
        beta = np.interp(sig, self.sigma, self.beta)
        theta = phi - self.slider.heading_at(s) - beta
        c, si = np.cos(theta), np.sin(theta)
        cx, cy = self.slider.cof
        origin = cof - np.stack([c * cx - si * cy, si * cx + c * cy], axis=1)
        z = np.column_stack([origin, theta, s])
        v = np.where(moving, self.speed, 0.0)
        # The slip that moves the contact as the path needs, less the tip's rolling (radius x turn rate); on a curved
        # face the tip's centre runs 1 + r k as far as its contact (`PusherSlider`'s module docstring).
        kappa = np.interp(sig, self.sigma, self.kappa)
        roll = 1.0 if self.slider.curve is None else 1.0 + self.slider.tip_radius * self.slider.frame(s)[3]
        slip = v * (np.interp(sig, self.sigma, self.s_slope) * roll - self.slider.tip_radius * kappa)
        u = np.column_stack([v * np.cos(beta), v * np.sin(beta), slip])
        return z, u

    def for_slider(self, slider: PusherSlider) -> Reference:
        """The same path for a slider with another torque ratio c: the contact places follow r x n(s) = c^2 kappa.
        On a straight edge the COF's heading is kept (the object's changes with the lean); on a curved face the
        object's heading is kept, and the COF's is the object's plus the normal's angle at the new places."""
        s, s_slope, beta = _places(slider, self.sigma, self.kappa)
        phi = self.phi
        if slider.curve is not None:
            phi = self.phi - self.slider.heading_at(self.s) - self.beta + slider.heading_at(s) + beta
        return replace(self, slider=slider, phi=phi, s=s, s_slope=s_slope, beta=beta)

    def within(self, shape: Polygon, table: tuple[float, float, float, float] | None) -> bool:
        """Whether the object (`shape`, object frame, m) stays wholly on `table` (x min, x max, y min, y max; world
        m) all along the path: its outline at every sample; True without a table."""
        if table is None:
            return True
        z, _ = self.states(self.sigma / self.speed)
        count = len(shape.vertices)
        outline = to_world_frames(np.repeat(z[:, :3], count, axis=0), np.tile(shape.vertices, (len(z), 1)))
        x0, x1, y0, y1 = table
        (xmin, ymin), (xmax, ymax) = outline.min(axis=0), outline.max(axis=0)
        return bool(xmin >= x0 and xmax <= x1 and ymin >= y0 and ymax <= y1)

    def pose_at(self, time: float) -> Pose:
        z, _ = self.states([time])
        return Pose(float(z[0, 0]), float(z[0, 1]), float(z[0, 2]))


def parse_path(text: str) -> tuple[str, tuple[float, ...]]:
    """`line:L`, `circle:R`, `eight:R` (m) or `goal:X,Y,DEG` -> (kind, numbers); PushlabError otherwise."""
    kind, _, rest = str(text).partition(":")
    want = 3 if kind == "goal" else 1
    try:
        values = tuple(float(v) for v in rest.split(","))
    except ValueError:
        values = ()
    if kind not in PATH_KINDS or len(values) != want or not all(math.isfinite(v) for v in values):
        raise PushlabError(f"--path {text!r}: allowed line:L, circle:R, eight:R (m) or goal:X,Y,DEG")
    if kind != "goal" and not 0.0 < values[0] <= 1.0:
        raise PushlabError(f"--path {text!r}: the length or radius must be in (0, 1] m")
    return kind, values


def usable_place(slider: PusherSlider) -> tuple[float, float]:
    """The contact places (m) the reference may use: the edge less EDGE_MARGIN of its length at each end."""
    lo, hi = slider.s_range
    margin = EDGE_MARGIN * (hi - lo)
    return lo + margin, hi - margin


def _arms(slider: PusherSlider, count: int = 201) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The usable places (count,) m and the moment arms r x n, r x t (m) there (`PusherSlider.moment_arms`)."""
    places = np.linspace(*usable_place(slider), count)
    arm_n, arm_t = slider.moment_arms(places)
    return places, arm_n, arm_t


def min_radius(slider: PusherSlider, lean: bool = False) -> float:
    """The least turning radius (m) a sticking push of this face can follow, both ways: c^2 / the largest moment
    arm r x n over the usable places each way (on a straight edge the usable end's |s|), or with `lean`, of
    cos(beta) r x n + sin(beta) r x t with the lean up to its largest (`_places`; on a straight edge
    d sin(beta) + |s| cos(beta) at the usable end)."""
    _, arm_n, arm_t = _arms(slider)
    cap = math.atan(CONE_SHARE * slider.mu) if lean else 0.0
    leans = np.linspace(-cap, cap, 9 if lean else 1)[:, None]
    turn = np.cos(leans) * arm_n + np.sin(leans) * arm_t
    reach = min(float(turn.max()), float(-turn.min()))
    if reach <= 0:
        raise PushlabError(f"edge {slider.edge} cannot turn the object both ways: its centre of friction's foot "
                           "is too near an end")
    return slider.c**2 / reach


def _smooth(kappa: np.ndarray, ramp: float) -> np.ndarray:
    width = max(1, int(round(ramp / STEP)))
    padded = np.concatenate([np.full(width, kappa[0]), kappa, np.full(width, kappa[-1])])
    return np.convolve(padded, np.ones(width) / width, mode="same")[width:-width]


def _profile(kind: str, values, slider: PusherSlider, start: tuple[np.ndarray, float]):
    """The raw curvature profile (M,) for a path kind, and for a goal path (goal pose, its COF position, the
    path's heading there, the path's length in m, the turn point: `_dubins_ends`)."""
    if kind == "line":
        return np.zeros(int(round(values[0] / STEP)) + 1), None
    if kind in ("circle", "eight"):
        radius = values[0]
        if radius < min_radius(slider, lean=True):
            raise PushlabError(f"radius {radius} m is below the {min_radius(slider, lean=True):.3f} m this edge "
                               "can follow")
        lap = int(round(2 * math.pi * radius / STEP))
        kappa = np.full(lap + 1, 1.0 / radius)
        return (kappa if kind == "circle" else np.concatenate([kappa, -kappa])), None
    return _dubins(values, slider, start)


def _goal_radius(slider: PusherSlider) -> float:
    """The turning radius (m) of the COF on a goal path (module docstring)."""
    return max(min_radius(slider) / GOAL_REACH, GOAL_RADIUS)


def _turn_point(slider: PusherSlider, r: float) -> tuple[float, float]:
    """A curved face's turn point for goal paths whose COF turns on radius r (m, `_goal_radius`): its offset e (m)
    from the COF along the path's heading and cos(delta), delta half the turn of the face's normal between the
    contact places of a goal path's left and right turns. On a turn of the COF's radius r the turn point goes
    round a circle of radius r cos(delta) at the object's heading plus the face's centre normal, as it does along
    a straight push: so a Dubins path of that point is one the object can follow turning and going straight, the
    contact moving between the places at the joints (the COF's heading jumps by the normal's turn there). 0 and 1
    for a straight edge."""
    if slider.curve is None:
        return 0.0, 1.0
    places = _places(slider, np.arange(2.0), np.array([1.0 / r, -1.0 / r]))[0]
    left, right = slider.heading_at(places)
    delta = 0.5 * float(left - right)
    return -r * math.sin(delta), math.cos(delta)


def _dubins_ends(values, slider: PusherSlider, start: tuple[np.ndarray, float]):
    """The Dubins space of a goal path (its radius: module docstring) and its two end states, from the COF's
    start (position, heading) to the goal (X m, Y m, DEG); on a curved face those of its turn point
    (`_turn_point`); with the goal pose, its COF and heading, the radius and the turn point (offset, cos(delta))."""
    from ompl import base as ob

    goal = Pose(values[0], values[1], math.radians(values[2]))
    goal_cof = goal.to_world(slider.cof)
    goal_phi = goal.theta + slider.heading_offset
    cof_radius = _goal_radius(slider)
    ahead, shrink = _turn_point(slider, cof_radius)
    r = cof_radius * shrink
    space = ob.DubinsStateSpace(r)
    a, b = space.allocState(), space.allocState()
    (ax, ay), aphi = start
    ax, ay = ax + ahead * math.cos(aphi), ay + ahead * math.sin(aphi)
    bx, by = goal_cof[0] + ahead * math.cos(goal_phi), goal_cof[1] + ahead * math.sin(goal_phi)
    a.setX(float(ax)), a.setY(float(ay)), a.setYaw(float(aphi))
    b.setX(float(bx)), b.setY(float(by)), b.setYaw(float(goal_phi))
    return space, a, b, goal, goal_cof, goal_phi, r, (ahead, shrink)


def goal_length(text: str, slider: PusherSlider, start: Pose) -> float:
    """The length (m) of the path `make_reference(text, slider, start, ...)` gives for a `goal:X,Y,DEG` text,
    without sampling it (a Dubins distance; on a curved face its turn point's, over cos(delta): the COF's on its
    turns)."""
    _, values = parse_path(text)
    space, a, b, *_, (_, shrink) = _dubins_ends(values, slider, (start.to_world(slider.cof),
                                                                  start.theta + slider.heading_offset))
    return float(space.distance(a, b)) / shrink


def _dubins(values, slider: PusherSlider, start: tuple[np.ndarray, float]):
    space, a, b, goal, goal_cof, goal_phi, r, turn_point = _dubins_ends(values, slider, start)
    mid = space.allocState()
    length = space.distance(a, b)
    if length > MAX_LENGTH:
        raise PushlabError(f"the path to the goal is {length:.2f} m long; at most {MAX_LENGTH} m")
    n = max(2, int(round(length / STEP)) + 1)
    yaw = np.empty(n)
    for i, frac in enumerate(np.linspace(0.0, 1.0, n)):
        space.interpolate(a, b, float(frac), mid)
        yaw[i] = mid.getYaw()
    kappa = np.gradient(np.unwrap(yaw), length / (n - 1)) if length > 0 else np.zeros(n)
    # A Dubins path's curvature is 0 or +-1/r: snap the differencing's noise at the joints to those values.
    kappa = np.where(np.abs(kappa) < 0.5 / r, 0.0, np.sign(kappa) / r)
    return kappa, (goal, goal_cof, goal_phi, length, turn_point)


def _curved_goal(text: str, values, slider: PusherSlider, start: Pose, speed: float) -> Reference:
    """A goal path on a curved face (`_turn_point`): its turn point's Dubins path, smoothed over `CURVED_RAMP`, gives
    the object's heading (the point's less the centre normal's angle) and the point's position along it; the
    COF is e behind the point, and the contact place is the COF's turn's (its curvature cos(delta) times the
    point's). The smoothing's end errors in heading and position are spread linearly along the path, and the
    samples are then taken along the COF's own arc length."""
    raw, goal = _dubins(values, slider, (start.to_world(slider.cof), start.theta + slider.heading_offset))
    ahead, shrink = goal[4]
    kappa_point = _smooth(raw, CURVED_RAMP)
    along = np.linspace(0.0, goal[3], len(kappa_point))
    share = along / max(along[-1], STEP)  # of the path run, over which the smoothing's end errors are spread
    theta = start.theta + np.concatenate([[0.0], np.cumsum(0.5 * (kappa_point[1:] + kappa_point[:-1]) *
                                                            np.diff(along))])
    # The smoothing's end error in heading, spread along the path as the position's is below.
    theta = theta + share * float(angle_difference(goal[0].theta - theta[-1]))
    heading = np.stack([np.cos(theta + slider.heading_offset), np.sin(theta + slider.heading_offset)], axis=1)
    first = start.to_world(slider.cof) + ahead * heading[0]
    point = first + np.concatenate([[[0.0, 0.0]], np.cumsum(0.5 * (heading[1:] + heading[:-1]) *
                                                            np.diff(along)[:, None], axis=0)])
    cof = point - ahead * heading
    cof = cof + share[:, None] * (goal[1] - cof[-1])
    sigma = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(cof, axis=0).T))])
    keep = np.concatenate([[True], np.diff(sigma) > 1e-12])
    sigma, cof, theta, kappa_point = sigma[keep], cof[keep], theta[keep], kappa_point[keep]
    kappa = shrink * kappa_point  # the COF's turn: its contact place's (`Reference.for_slider`'s too)
    s, _, beta = _places(slider, sigma, kappa)
    s_slope = np.gradient(s, sigma) if len(sigma) > 1 else np.zeros(1)
    phi = theta + slider.heading_at(s) + beta
    return Reference(text, slider, float(speed), sigma, cof, phi, kappa, s, s_slope, beta, goal[0])


def _places(slider: PusherSlider, sigma: np.ndarray,
            kappa: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The contact places s (m, within the usable face) where r x n(s) = c^2 kappa along the path (on a straight
    edge s = -c^2 kappa), ds/dsigma and the push's lean beta (rad): 0 where s alone gives the turn, else from
    cos(beta) r x n + sin(beta) r x t = c^2 kappa at the usable end (a turn beyond that is left to the controller:
    the lean within `CONE_SHARE` of the friction cone). r x n is monotonic along a face
    (`pushlab.control.contact_curves`)."""
    want = slider.c**2 * kappa
    places, arm_n, _ = _arms(slider)
    order = np.argsort(arm_n)
    s = np.interp(want, arm_n[order], places[order])
    inside = (want >= arm_n.min()) & (want <= arm_n.max())
    # The usable end, and its arms, where the turn is beyond the place alone.
    end = np.where(want > arm_n.max(), places[order][-1], places[order][0])
    s = np.where(inside, s, end)
    a, b = slider.moment_arms(s)
    reach = np.hypot(a, b)
    beta = np.arcsin(np.clip(-want / reach, -0.999, 0.999)) - np.arctan2(-a, -b)
    cap = math.atan(CONE_SHARE * slider.mu)
    beta = np.where(inside, 0.0, np.clip(beta, -cap, cap))
    return s, (np.gradient(s, sigma) if len(s) > 1 else np.zeros(1)), beta


def make_reference(text: str, slider: PusherSlider, start: Pose, speed: float) -> Reference:
    """The reference of path `text` (see the module docstring) for the object starting at `start` (world),
    pushed on `slider`'s edge at `speed` (m/s, in (0, 0.2])."""
    if not (math.isfinite(speed) and 0.0 < speed <= 0.2):
        raise PushlabError(f"--speed must be in (0, 0.2] m/s, got {speed}")
    kind, values = parse_path(text)
    if kind == "goal" and slider.curve is not None:
        return _curved_goal(text, values, slider, start, speed)
    cof0 = start.to_world(slider.cof)
    raw, goal = _profile(kind, values, slider, (cof0, start.theta + slider.heading_offset))
    kappa = _smooth(raw, RAMP if goal is None else GOAL_RAMP)
    length = (len(kappa) - 1) * STEP if goal is None else goal[3]
    sigma = np.linspace(0.0, length, len(kappa))
    s, s_slope, beta = _places(slider, sigma, kappa)
    # A path that starts with a lean, or on a curved face away from its centre, starts that far off the face's
    # centre normal, so its first heading is the object's.
    first = float(slider.heading_at(s[:1])[0])
    phi = start.theta + first + beta[0] + np.concatenate([[0.0], np.cumsum(0.5 * (kappa[1:] + kappa[:-1]) *
                                                                            np.diff(sigma))])
    heading = np.stack([np.cos(phi), np.sin(phi)], axis=1)
    steps = 0.5 * (heading[1:] + heading[:-1]) * np.diff(sigma)[:, None]
    cof = cof0 + np.concatenate([[[0.0, 0.0]], np.cumsum(steps, axis=0)])
    if goal is not None:
        goal_cof = goal[1]
        cof = cof + (sigma / max(sigma[-1], STEP))[:, None] * (goal_cof - cof[-1])
    return Reference(text, slider, float(speed), sigma, cof, phi, kappa, s, s_slope, beta,
                     None if goal is None else goal[0])
