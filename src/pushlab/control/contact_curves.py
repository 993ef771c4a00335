"""The curved faces a disc tip can push on a smooth outline (butter, the ellipses, a user's round outline).

A curved outline is stored as many short edges (butter: 636 of under a millimetre), none of which is a face to
push on its own. Its pushed faces are found here instead, in the outline's frame:

1. the outline is resampled every `STEP` of arc length and its points and tangent angle are smoothed over
   `SMOOTH` (a moving average round the closed outline; the digitised outlines' steps are 0.1-1 mm);
2. the curvature is the smoothed tangent angle's slope; a face may be concave (butter's waist) where its
   radius of curvature is at least 1 / `CONCAVE_SHARE` of the tip's radius: the disc then touches it at one
   point and rolls in it (a tighter hollow would hold the disc at two points);
3. each face is centred where the inward normal passes through the centre of friction (the moment arm r x n
   changes sign: a push there goes straight; centres closer than `MIN_SPACING` of arc length are one face), and
   runs from there both ways while the disc touches at one point, until the normal has turned `MAX_TURN` from
   the centre's (beyond, the push is mostly sideways to the face) and no further than the moment arm keeps
   growing away from the centre (`ARM_TOL`: so that a contact further out always turns the object tighter); a
   face whose arm stays under `MIN_ARM` either way cannot steer (a disc's normals all pass through its centre)
   and is left out;
4. its samples (`ContactCurve`) are its normal's angle smoothed again along it and the points integrated from
   the centre along arcs between them (`arc_displacement`), so that the face's geometry is exactly that of arcs
   joined at the samples; they run `EXTEND` further along the end tangents.

The place s increases along t = perp(n), clockwise round a counter-clockwise outline, from 0 at the centre.
The models of the faces are `pushlab.control.pusher_slider.PusherSlider.curved`'s, whose torque ratio starts at
`START_RATIO` times uniform pressure's (the continuous loop's estimator then learns it): a curved face's contact
places set the object's heading against its path, so a ratio learnt larger than assumed moves the places and
turns the whole reference, while one learnt smaller is held back easily; starting high, the goal path is planned
wider. `benchmarks/curved_faces.py` measures both starts on butter's turn task, and how tightly the MuJoCo
butter turns against the model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pushlab.geometry import Polygon, perpendicular
from pushlab.push import DEFAULT_TIP_RADIUS

STEP = 0.001  # m of arc length between samples
SMOOTH = 0.01  # m, the moving average's width
CONCAVE_SHARE = 0.5  # a hollow's curvature may be at most this share of 1 / the tip's radius
MAX_TURN = math.radians(75.0)  # the largest turn of the normal from a face's centre
MIN_SPACING = 0.02  # m of arc length between two faces' centres
MIN_FACE = 0.02  # m, the shortest face kept
EXTEND = 0.03  # m of straight samples past each end
ARM_TOL = 0.001  # m: a face ends where its moment arm falls back by more than this
MIN_ARM = 0.005  # m: the least moment arm a face must reach both ways
START_RATIO = 1.15  # a curved face's first torque ratio, times uniform pressure's (module docstring)
MIN_EDGE = 0.02  # m: a straight edge shorter than this is no pushed face (the steps of a curved outline)


def _circular_mean(values: np.ndarray, width: int) -> np.ndarray:
    """A centred moving average of `width` samples round a closed sequence (M,) or (M, D)."""
    half = width // 2
    padded = np.concatenate([values[-half:], values, values[:half]]) if half else values
    kernel = np.ones(2 * half + 1) / (2 * half + 1)
    if values.ndim == 1:
        return np.convolve(padded, kernel, mode="valid")
    return np.column_stack([np.convolve(padded[:, j], kernel, mode="valid") for j in range(values.shape[1])])


def smoothed_outline(shape: Polygon) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The outline resampled every `STEP` counter-clockwise and smoothed: points (M, 2) m, the outward tangent's
    angle (M,) rad unwrapped, the curvature (M,) 1/m (> 0 convex)."""
    v = shape.vertices
    if not shape.shapely.exterior.is_ccw:
        v = v[::-1]
    closed = np.vstack([v, v[:1]])
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(closed, axis=0).T))])
    count = max(16, int(round(arc[-1] / STEP)))
    at = np.linspace(0.0, arc[-1], count, endpoint=False)
    points = np.column_stack([np.interp(at, arc, closed[:, 0]), np.interp(at, arc, closed[:, 1])])
    width = max(1, int(round(SMOOTH / (arc[-1] / count))))
    points = _circular_mean(points, width)
    ahead = np.roll(points, -1, axis=0) - np.roll(points, 1, axis=0)
    angle = np.unwrap(np.arctan2(ahead[:, 1], ahead[:, 0]))
    spacing = arc[-1] / count
    # The curvature from the angle's central difference, wrapped (the angle gains 2 pi round the outline).
    turn = np.angle(np.exp(1j * (np.roll(angle, -1) - np.roll(angle, 1))))
    curvature = _circular_mean(turn / (2 * spacing), width)
    return points, angle, curvature


def _face_mean(values: np.ndarray, width: int) -> np.ndarray:
    """A centred moving average of `width` samples along an open sequence, its ends held."""
    half = width // 2
    padded = np.concatenate([np.full(half, values[0]), values, np.full(half, values[-1])])
    return np.convolve(padded, np.ones(2 * half + 1) / (2 * half + 1), mode="valid")


def _monotonic_arm(indices: list[int], centre: int, arm: np.ndarray) -> list[int]:
    """The stretch of `indices` round position `centre` over which the moment arm `arm` (m) keeps growing away from
    the centre, both ways (the further the contact from the centre, the tighter the turn): each way it ends at the
    arm's extreme before the arm falls back from it by more than `ARM_TOL` (the outline's digitising noise)."""
    values = arm[indices]
    ends = []
    for way in (-1, 1):
        sign = np.sign(values[centre + way] - values[centre]) if 0 <= centre + way < len(values) else 0.0
        best = i = centre
        while 0 <= i + way < len(values) and sign * (values[best] - values[i + way]) <= ARM_TOL:
            i += way
            if sign * (values[i] - values[best]) > 0:
                best = i
        ends.append(best)
    return indices[ends[0]:ends[1] + 1]


@dataclass(frozen=True)
class ContactCurve:
    """A curved pushed face sampled along its place s (object frame): s (M,) m increasing, the points p (M, 2) m
    and the inward normal's angle psi (M,) rad (unwrapped). Between two samples psi is linear, so the curvature
    k = -dpsi/ds is that segment's and the face an arc (`at`; the points must lie on those arcs:
    `arc_displacement`). The samples run a little past the face's ends along its end tangents,
    so a tip that slides off an end still has a place beyond the face's `PusherSlider.s_range`."""

    s: np.ndarray
    p: np.ndarray
    psi: np.ndarray

    def at(self, s: np.ndarray):
        """p (K, 2), n (K, 2), t (K, 2) and the curvature k (K,) at places s (K,): arcs between samples, so k is
        constant between them (dk/ds nil) and beyond the ends is the end segment's."""
        segment = np.clip(np.searchsorted(self.s, s) - 1, 0, len(self.s) - 2)
        k = -(self.psi[segment + 1] - self.psi[segment]) / (self.s[segment + 1] - self.s[segment])
        psi = self.psi[segment] - k * (s - self.s[segment])
        p = self.p[segment] + arc_displacement(self.psi[segment], psi, s - self.s[segment])
        n = np.column_stack([np.cos(psi), np.sin(psi)])
        return p, n, perpendicular(n), k


def arc_displacement(psi0, psi1, length) -> np.ndarray:
    """The displacement (K, 2) m along an arc of `length` (K,) m whose inward normal turns linearly from angle psi0
    to psi1 (K,) rad: the integral of the tangent (-sin psi, cos psi); a straight step where the turn is nil."""
    psi0, psi1, length = (np.atleast_1d(np.asarray(v, float)) for v in (psi0, psi1, length))
    turn = psi1 - psi0
    small = np.abs(turn) < 1e-9
    safe = np.where(small, 1.0, turn)
    arc = np.column_stack([np.cos(psi1) - np.cos(psi0), np.sin(psi1) - np.sin(psi0)]) * (length / safe)[:, None]
    middle = 0.5 * (psi0 + psi1)
    straight = np.column_stack([-np.sin(middle), np.cos(middle)]) * length[:, None]
    return np.where(small[:, None], straight, arc)


@dataclass(frozen=True)
class CurvedFace:
    """A curved face found on an outline (object frame): its samples, its centre's point `foot` and inward unit
    normal `n`, its places' range (m) and the outline's vertex nearest its centre (its name as an edge)."""

    curve: ContactCurve
    foot: np.ndarray
    n: np.ndarray
    s_range: tuple[float, float]
    vertex: int


def curved_faces(shape: Polygon, cof: np.ndarray, tip_radius: float = DEFAULT_TIP_RADIUS) -> list[CurvedFace]:
    """`shape`'s curved faces (module docstring) about the centre of friction `cof` (object frame, m); none for an
    outline without runs of short edges (`pushlab.control.pusher_slider.PusherSlider.curved` makes their models)."""
    if not np.any(shape.edge_lengths < MIN_EDGE / 4):
        return []
    points, angle, curvature = smoothed_outline(shape)
    count = len(points)
    inward = angle + 0.5 * math.pi
    normals = np.column_stack([np.cos(inward), np.sin(inward)])
    arm = (points[:, 0] - cof[0]) * normals[:, 1] - (points[:, 1] - cof[1]) * normals[:, 0]
    facing = np.einsum("ij,ij->i", cof - points, normals) > 0
    one_point = curvature > -CONCAVE_SHARE / tip_radius
    crossings = [i for i in range(count) if np.sign(arm[i]) != np.sign(arm[(i + 1) % count])
                 and one_point[i] and facing[i]]
    centres: list[int] = []
    for i in crossings:
        if all(min(abs(i - j), count - abs(i - j)) * STEP >= MIN_SPACING for j in centres):
            centres.append(i)
    faces = []
    for centre in centres:
        # Walk both ways (clockwise: s increasing, back along the counter-clockwise samples).
        ends = []
        for direction in (-1, 1):
            i = centre
            for _ in range(count // 2):
                j = (i + direction) % count
                turned = abs(np.angle(np.exp(1j * (inward[j] - inward[centre]))))
                if not (one_point[j] and facing[j]) or turned > MAX_TURN:
                    break
                i = j
            ends.append(i)
        clockwise = [(ends[1] - k) % count for k in range((ends[1] - ends[0]) % count + 1)]
        clockwise = _monotonic_arm(clockwise, clockwise.index(centre), arm)
        if len(clockwise) * STEP < MIN_FACE or min(abs(arm[clockwise[0]]), abs(arm[clockwise[-1]])) < MIN_ARM:
            continue
        idx = np.array(clockwise)
        unwrapped = np.unwrap(inward[idx])
        s = STEP * (np.arange(len(idx)) - clockwise.index(centre))
        psi = _face_mean(unwrapped, max(1, int(round(SMOOTH / STEP))))
        s_range = (float(s[0]), float(s[-1]))
        tangents = np.column_stack([-np.sin(psi), np.cos(psi)])
        # The points integrated from the centre along the tangents (the normal's angle smoothed again along the
        # face): so that dp/ds = t holds between the samples as the model assumes.
        steps_p = np.concatenate([[[0.0, 0.0]], np.cumsum(arc_displacement(psi[:-1], psi[1:], np.diff(s)), axis=0)])
        p = points[centre] + steps_p - steps_p[clockwise.index(centre)]
        steps = np.arange(1, int(round(EXTEND / STEP)) + 1) * STEP
        before = p[0] - steps[::-1, None] * tangents[0]
        after = p[-1] + steps[:, None] * tangents[-1]
        curve = ContactCurve(np.concatenate([s[0] - steps[::-1], s, s[-1] + steps]),
                             np.vstack([before, p, after]),
                             np.concatenate([np.full(len(steps), psi[0]), psi, np.full(len(steps), psi[-1])]))
        at_centre = clockwise.index(centre)
        foot = p[at_centre]
        faces.append(CurvedFace(curve, foot, np.array([math.cos(psi[at_centre]), math.sin(psi[at_centre])]),
                                s_range, int(np.argmin(np.hypot(*(shape.vertices - foot).T)))))
    return faces
