"""One straight push of the pusher tip, and the thesis's planned push mapped onto it."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pushlab.errors import PushlabError

# The tip starts this far clear of the contact (m), as the thesis's planned push does.
APPROACH_CLEARANCE = 0.01
DEFAULT_TIP_RADIUS = 0.005
# m: the pushers descend this far behind the push start, on the push line, so that a box perceived 1-2 cm
# off its true place is not landed on; the extra stroke is free motion up to the planned start.
DESCENT_BACK = 0.03
# Actuation noise of a real pusher (the world's, and what the belief filter expects): standard deviation
# of the push start per axis (m) and of its direction (rad), the order of a PR2 arm's repeatability.
START_NOISE = 0.002
DIRECTION_NOISE = math.radians(1.0)
MAX_CALIBRATION_OFFSET = 0.05  # m per axis: beyond this the robot would miss the object altogether


def check_calibration_offset(offset) -> tuple[float, float]:
    """A calibration offset (dx, dy): m, world frame, where the tip went minus where it was commanded;
    each axis finite and within +-MAX_CALIBRATION_OFFSET."""
    try:
        dx, dy = (float(v) for v in offset)
    except (TypeError, ValueError):
        raise PushlabError(f"malformed calibration offset {offset!r}: expected DX,DY in m") from None
    if not all(math.isfinite(v) and abs(v) <= MAX_CALIBRATION_OFFSET for v in (dx, dy)):
        raise PushlabError(f"calibration offset {[dx, dy]} m: allowed |dx|, |dy| <= {MAX_CALIBRATION_OFFSET} m")
    return dx, dy


@dataclass(frozen=True)
class Push:
    """The tip centre starts at `start` (world, m), moves along `direction` (rad) for `distance` (m)."""

    start: tuple[float, float]
    direction: float
    distance: float

    def __post_init__(self):
        if not (self.distance >= 0 and math.isfinite(self.distance)):
            raise PushlabError(f"push distance must be a finite number >= 0 m, got {self.distance}")
        if not (math.isfinite(self.direction) and all(math.isfinite(v) for v in self.start)):
            raise PushlabError(f"push start and direction must be finite, got {self.start}, {self.direction}")

    @property
    def unit(self) -> np.ndarray:
        return np.array([math.cos(self.direction), math.sin(self.direction)])

    @property
    def end(self) -> np.ndarray:
        return np.asarray(self.start, float) + self.distance * self.unit

    @classmethod
    def from_points(cls, start, end) -> Push:
        start, end = np.asarray(start, float), np.asarray(end, float)
        delta = end - start
        return cls((float(start[0]), float(start[1])), math.atan2(delta[1], delta[0]), float(np.hypot(*delta)))

    @classmethod
    def planned(cls, contact, direction: float, push_distance: float, tip_radius: float = DEFAULT_TIP_RADIUS) -> Push:
        """The thesis's (pushPos, pushDir, pushDist): the tip's surface starts 1 cm clear of `contact`
        (its centre r + 1 cm back along the push line) and pushes `push_distance` after contact, so the
        stroke is push_distance + 1 cm (the first centimetre is free motion)."""
        c = np.asarray(contact, float)
        start = c - (tip_radius + APPROACH_CLEARANCE) * np.array([math.cos(direction), math.sin(direction)])
        return cls((float(start[0]), float(start[1])), float(direction), float(push_distance + APPROACH_CLEARANCE))

    def to_dict(self) -> dict:
        return {"start": [float(self.start[0]), float(self.start[1])], "direction": float(self.direction),
                "distance": float(self.distance)}

    @classmethod
    def from_dict(cls, d: dict) -> Push:
        return cls(tuple(d["start"]), float(d["direction"]), float(d["distance"]))
