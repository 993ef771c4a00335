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
from pushlab.geometry import Polygon, Pose
from pushlab.params import PhysicalParams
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


@dataclass
class Rollout:
    """Result of B pushes.

    poses: (B, 3) final object poses (world frame; m, m, rad).
    slip_rule_steps: (B,) how many steps the no-penetration rule moved the box
        because the model's mode would have let the tip enter it.
    modes: (B, S) mode codes, one per integration step or exact segment (padded with -1), when
        recorded, else None; `mode_sequence` collapses repeats.
    """

    poses: np.ndarray
    slip_rule_steps: np.ndarray
    modes: np.ndarray | None = None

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
    """One push through a batched model: the final pose and the modes pushed through."""
    check_start_outside(shape, pose, push, tip_radius)
    out = model.rollout(
        shape, pose.as_array()[None], np.asarray(push.start, float)[None], np.array([push.direction]),
        np.array([push.distance]), params.as_arrays(1), tip_radius, record_modes=True,
    )
    return Pose.from_array(out.poses[0]), out.mode_sequence(0)
