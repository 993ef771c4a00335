"""The interface every push model implements, and the checks shared by all of them.

A model is a pure function of (shape, pose, push, params), batched over a
leading axis B: the planner evaluates every (candidate push, parameter sample)
pair in one call.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from pushlab.errors import PushlabError
from pushlab.geometry import Polygon, Pose, to_object_frames
from pushlab.limits import MAX_BATCH, real_array
from pushlab.params import PARAM_NAMES, PhysicalParams
from pushlab.push import DEFAULT_TIP_RADIUS, Push

# Mode codes recorded per integration step; names as `predict --json` prints them.
MODE_NAMES = (
    "NO_CONTACT",
    "TRANSLATION_AND_ROTATION",
    "ROTATION_ONLY",
    "TRANSLATION_ONLY",
    "RESTING",
    "STICKING",
    "SLIDING_LEFT",
    "SLIDING_RIGHT",
)
NO_CONTACT, TRANSLATION_AND_ROTATION, ROTATION_ONLY, TRANSLATION_ONLY, RESTING = range(5)
STICKING, SLIDING_LEFT, SLIDING_RIGHT = range(5, 8)

# Longest push a model accepts (m): a table-top push is centimetres; the bound keeps every compiled
# loop and every mode record finite whatever the input.
MAX_PUSH_DISTANCE = 1.0
# Positions (m) and angles (rad) beyond these are refused: far outside any table, and where float
# round-off would swamp millimetres (or, for angles, the wrap to one turn).
MAX_COORDINATE, MAX_ANGLE = 100.0, 1.0e4
# A tip centre this much (m) closer to the outline than the tip radius counts as starting inside.
START_INSIDE_TOL = 1e-9


@dataclass
class Rollout:
    """Result of B pushes.

    poses: (B, 3) final object poses (world frame; m, m, rad).
    slip_rule_steps: (B,) how many steps the no-penetration rule moved the box
        because the model's mode would have let the tip enter it.
    modes: (B, S) mode codes, one per integration step or exact segment (padded with -1), when
        recorded, else None; `mode_sequence` collapses repeats.
    starts_inside: (B,) bool, the pushes whose tip disc started overlapping the object (their
        result is the model's no-penetration rule shoving the box out, not a push), else None.
    """

    poses: np.ndarray
    slip_rule_steps: np.ndarray
    modes: np.ndarray | None = None
    starts_inside: np.ndarray | None = None

    def mode_sequence(self, i: int = 0) -> list[str]:
        """Mode names pushed through by push i, in order, repeats collapsed."""
        if self.modes is None:
            raise ValueError("modes were not recorded; pass record_modes=True")
        out: list[str] = []
        for code in self.modes[i]:
            if code < 0:
                break
            name = MODE_NAMES[code]
            if not out or out[-1] != name:
                out.append(name)
        return out


class PushModel(Protocol):
    """A batched push model."""

    name: str

    def rollout(
        self,
        shape: Polygon,
        poses: np.ndarray,
        starts: np.ndarray,
        directions: np.ndarray,
        distances: np.ndarray,
        params: PhysicalParams,
        tip_radius: float = DEFAULT_TIP_RADIUS,
        record_modes: bool = False,
    ) -> Rollout:
        """Push B objects: poses (B, 3), tip starts (B, 2) world m, directions (B,) rad,
        distances (B,) m, params arrays of shape (B,)."""
        ...


def check_batch(shape: Polygon, poses, starts, directions, distances, params: PhysicalParams, tip_radius: float):
    """Validated rollout inputs as float arrays poses (P, 3), starts (B, 2), directions (B,), distances (B,).

    B pushes, one per start. poses may be one block of P poses repeated (push b from pose b mod P, P
    dividing B: a planning step's samples once per candidate), params likewise any number of entries
    dividing B (1 for all); directions and distances may be one value for the whole batch. Checking a
    repeated block once is what makes a planning step's check cheap (`expand` gives the full arrays).
    Refuses params that are not PhysicalParams (TypeError) and (PushlabError) more than MAX_BATCH pushes,
    complex or non-numeric arrays, non-finite values, mismatched shapes, positions and angles beyond
    MAX_COORDINATE and MAX_ANGLE, negative distances or tip radius, pushes longer than MAX_PUSH_DISTANCE,
    and a centre of friction outside the shape.
    """
    if not isinstance(params, PhysicalParams):
        raise TypeError(f"params must be a PhysicalParams (e.g. prior.mean()), got {type(params).__name__}")
    poses = np.atleast_2d(real_array(poses, "poses"))  # no copy of a float batch: the models only read it
    starts = np.atleast_2d(real_array(starts, "starts"))
    n = max(len(poses), len(starts))
    if n > MAX_BATCH:
        raise PushlabError(f"a rollout of {n:,} pushes is beyond the limit of {MAX_BATCH:,} a call: split the batch")
    if starts.shape != (n, 2):
        raise PushlabError(f"starts must have shape ({n}, 2), got {starts.shape}")
    if poses.ndim != 2 or poses.shape[1] != 3 or not _divides(len(poses), n):
        raise PushlabError(f"poses must have shape ({n}, 3) (one per start, {n} starts) or be a block of P "
                           f"poses repeated (P dividing {n}), got {poses.shape}")
    directions, distances = real_array(directions, "directions"), real_array(distances, "distances")
    for label, arr in (("directions", directions), ("distances", distances)):
        if arr.size not in (1, n) or arr.ndim > 1:
            raise PushlabError(f"{label} must have shape ({n},) (one per start) or be one value, got {arr.shape}")
    directions = np.broadcast_to(directions.reshape(-1), (n,))
    distances = np.broadcast_to(distances.reshape(-1), (n,))
    if not _plainly_valid(poses, starts, directions, distances):
        _refuse_values(poses, starts, directions, distances)
    if not (np.isfinite(tip_radius) and tip_radius >= 0):
        raise PushlabError(f"tip radius must be a finite number >= 0 m, got {tip_radius}")
    if not _divides(len(params), n):
        raise PushlabError(f"params must hold {n} parameter sets (one per start), 1, or a block repeated (a "
                           f"number dividing {n}), got {len(params)}")
    params.check_cof_inside(shape)
    return poses, starts, directions, distances


def _divides(p: int, n: int) -> bool:
    """Whether a block of p entries repeats exactly to n (an empty batch takes an empty block)."""
    return p == n or (p >= 1 and n % p == 0)


def param_columns(params: PhysicalParams, n: int) -> list[np.ndarray]:
    """The parameters as contiguous float columns (mu_s, mu_p, tau, mass, cof_x, cof_y) of one common block
    size dividing n (a scalar field broadcast to it); PushlabError if the fields' sizes do not fit."""
    values = [np.asarray(getattr(params, name), float).reshape(-1) for name in PARAM_NAMES]
    size = max(v.size for v in values)
    if any(v.size not in (1, size) for v in values) or not _divides(size, n):
        raise PushlabError(f"parameter fields must hold 1 or the same number of values dividing {n}, got sizes "
                           f"{[v.size for v in values]}")
    return [np.ascontiguousarray(np.broadcast_to(v, (size,))) for v in values]


def expand(block: np.ndarray, n: int) -> np.ndarray:
    """A block of rows (P, ...) repeated to n rows (P dividing n, as `check_batch` allows)."""
    return block if len(block) == n else np.tile(block, (n // len(block),) + (1,) * (block.ndim - 1))


def _within(arr: np.ndarray, low: float, high: float) -> bool:
    """Every value of arr in [low, high], hence finite (a NaN fails both comparisons)."""
    return arr.size == 0 or bool(arr.min() >= low and arr.max() <= high)


def _plainly_valid(poses, starts, directions, distances) -> bool:
    """The usual case, in a few whole-array reductions (no temporaries; a column's is several times slower):
    every value finite and within its bounds, the poses' angles held to the positions' bound (smaller)."""
    bound = min(MAX_COORDINATE, MAX_ANGLE)
    return (_within(poses, -bound, bound) and _within(starts, -MAX_COORDINATE, MAX_COORDINATE)
            and _within(directions, -MAX_ANGLE, MAX_ANGLE) and _within(distances, 0.0, MAX_PUSH_DISTANCE))


def _refuse_values(poses, starts, directions, distances) -> None:
    """Raise PushlabError naming the first value that is not finite or beyond its bounds."""
    for label, arr in (("poses", poses), ("starts", starts), ("directions", directions), ("distances", distances)):
        if not np.all(np.isfinite(arr)):
            raise PushlabError(f"{label} must be finite, got {arr[~np.isfinite(arr)].reshape(-1)[0]}")
    for label, arr, bound, unit in (("pose positions", poses[:, :2], MAX_COORDINATE, "m"),
                                    ("starts", starts, MAX_COORDINATE, "m"),
                                    ("pose angles", poses[:, 2], MAX_ANGLE, "rad"),
                                    ("directions", directions, MAX_ANGLE, "rad")):
        if np.any(np.abs(arr) > bound):
            raise PushlabError(f"{label} must be within +-{bound:g} {unit}, got {arr[np.abs(arr) > bound][0]:g}")
    if np.any(distances < 0) or np.any(distances > MAX_PUSH_DISTANCE):
        bad = distances[(distances < 0) | (distances > MAX_PUSH_DISTANCE)][0]
        raise PushlabError(f"push distance {bad:g} m is outside the allowed [0, {MAX_PUSH_DISTANCE:g}] m")


def starts_inside(shape: Polygon, poses: np.ndarray, starts: np.ndarray, tip_radius: float) -> np.ndarray:
    """(B,) bool: which tip discs (centres `starts`, world m) start overlapping the object at `poses` (B, 3)."""
    local = to_object_frames(poses, starts)
    # The largest distance beyond an edge's line is the signed distance inside the convex outline and a
    # lower bound outside it: only the few starts within a tip radius of the outline need the exact one.
    # (Inside a non-convex outline a point can lie far beyond a concave edge's line: there every start
    # beyond some edge's line needs the exact distance.)
    beyond = np.max(local @ shape.normals.T - np.sum(shape.normals * shape.vertices, axis=1), axis=1)
    inside = beyond < tip_radius - START_INSIDE_TOL
    near = np.nonzero((inside | (not shape.is_convex)) & (beyond >= 0.0))[0]
    inside[near] = np.asarray(shape.signed_distance(local[near])) < tip_radius - START_INSIDE_TOL
    return inside


def check_start_outside(shape: Polygon, pose: Pose, push: Push, tip_radius: float) -> None:
    """Refuse a push whose tip disc starts overlapping the object."""
    local = pose.to_object(np.asarray(push.start, float))
    gap = float(shape.signed_distance(local)) - tip_radius
    if gap < -1e-9:
        raise PushlabError(
            f"push starts inside the object: tip centre {list(push.start)} is {-gap * 1000:.2f} mm "
            f"too deep (it must be at least the tip radius {tip_radius} m outside)"
        )


def predict(model: PushModel, shape: Polygon, pose: Pose, push: Push, params: PhysicalParams,
            tip_radius: float = DEFAULT_TIP_RADIUS) -> tuple[Pose, list[str]]:
    """One push through a batched model: the final pose and the modes pushed through; a push whose tip
    starts overlapping the object is refused."""
    out = model.rollout(
        shape, pose.as_array()[None], np.asarray(push.start, float)[None], np.array([push.direction]),
        np.array([push.distance]), params.as_arrays(1), tip_radius, record_modes=True,
    )
    if out.starts_inside[0]:  # the rollout has checked the inputs; this names the depth
        check_start_outside(shape, pose, push, tip_radius)
    return Pose.from_array(out.poses[0]), out.mode_sequence(0)
