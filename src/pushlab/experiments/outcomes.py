"""What one stored trial says: its final poses, success, length, per-push errors and costs.

Frames and units: poses [x, y, theta] in the world frame (m, rad); errors are
observed minus predicted, x and y in cm and theta in degrees (wrapped). As in
thesis 4.1.2, a push that ended in a fault (manual termination) is left out of
the accuracy figures and the final pose is the one before it.
"""

from __future__ import annotations

import math

import numpy as np

from pushlab.geometry import angle_difference, pose_distance
from pushlab.planning.costs import SAFE_BAND_HALF_WIDTH, safety_cost


def final_poses(record: dict) -> tuple[list, list]:
    """(perceived, true) final poses; before the faulted push when the trial was manually terminated."""
    pushes = record["pushes"]
    if not pushes:  # pushed without stopping (the continuous controller), or never pushed
        if record.get("final_true") is not None:
            return record["final_perceived"], record["final_true"]
        return record["start_true"], record["start_true"]
    last = pushes[-1]
    if last.get("fault"):
        return last["before"], last["true_before"]
    return last["perceived"], last["true"]


def final_distances(record: dict) -> tuple[float, float]:
    """(perceived, true) pose distance (4.3.2) of the final poses to the goal."""
    perceived, true = final_poses(record)
    order = record.get("symmetry_order", 1)
    return float(pose_distance(np.array(perceived), np.array(record["goal"]), order)), \
        float(pose_distance(np.array(true), np.array(record["goal"]), order))


def termination(record: dict) -> str:
    """"machine" (perceived distance < 0.03), "manual" (a fault), or "limit" (max pushes reached)."""
    if record.get("fault"):
        return "manual"
    return "machine" if record["reached"] else "limit"


def counted_pushes(record: dict) -> list[dict]:
    """The pushes that count for accuracy and cost: all but a faulted one."""
    return [p for p in record["pushes"] if not p.get("fault")]


def push_errors(record: dict, against: str = "perceived") -> np.ndarray:
    """(N, 3) errors of the counted pushes: observed ("perceived" or "true") minus predicted; cm, cm, deg
    (the angle modulo the object's symmetry)."""
    rows = []
    for p in counted_pushes(record):
        obs, pred = np.asarray(p[against], float), np.asarray(p["predicted"], float)
        d = obs - pred
        angle = angle_difference(d[2], record.get("symmetry_order", 1))
        rows.append([100.0 * d[0], 100.0 * d[1], math.degrees(float(angle))])
    return np.asarray(rows, float).reshape(-1, 3)


def push_costs(record: dict) -> np.ndarray:
    """Safety cost (4.3.2) of the perceived pose after each counted push."""
    pushes = counted_pushes(record)
    if not pushes:
        return np.zeros(0)
    return safety_cost(np.array([p["perceived"] for p in pushes]), np.array(record["goal"]),
                       record.get("symmetry_order", 1))


def observations_outside(record: dict) -> int:
    """How many perceived poses (before the first push and after each counted push) lie outside |y| <= 0.02 m."""
    pushes = record["pushes"]
    if not pushes:
        return 0
    ys = [pushes[0]["before"][1]] + [p["perceived"][1] for p in counted_pushes(record)]
    return int(sum(abs(y) > SAFE_BAND_HALF_WIDTH for y in ys))
