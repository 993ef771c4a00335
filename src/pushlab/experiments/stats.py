"""The measures of thesis 4.2 over a group of stored trials: accuracy, success, length, cost, time outside.

Spread is the sample standard deviation (ddof=1; 0 for a single value), not a
variance. Accuracy is over the counted pushes (a faulted push is left out);
errors in cm and degrees, observed minus predicted.
"""

from __future__ import annotations

import numpy as np

from pushlab.control.stop_and_look import GOAL_TOLERANCE
from pushlab.experiments.outcomes import (
    counted_pushes,
    final_distances,
    observations_outside,
    push_costs,
    push_errors,
    termination,
)
from pushlab.geometry import pose_distance
from pushlab.planning.costs import SAFE_BAND_HALF_WIDTH, safety_cost


def mean_sd(values) -> dict:
    """{"mean", "sd"} of the values (sd with ddof=1, 0 for one value); None entries for none."""
    v = np.asarray(values, float).ravel()
    if v.size == 0:
        return {"mean": None, "sd": None}
    return {"mean": float(v.mean()), "sd": float(v.std(ddof=1)) if v.size > 1 else 0.0}


def errors(trials: list[dict], against: str = "perceived") -> np.ndarray:
    """(N, 3) push errors (cm, cm, deg) of all counted pushes of the trials."""
    rows = [push_errors(t["record"], against) for t in trials]
    return np.concatenate(rows) if rows else np.zeros((0, 3))


def accuracy(trials: list[dict], against: str = "perceived") -> dict:
    """trials, pushes, abs_x/abs_y/abs_theta and mean_x/mean_y/mean_theta as {"mean", "sd"}."""
    e = errors(trials, against)
    out = {"trials": len(trials), "pushes": int(len(e))}
    for i, axis in enumerate(("x", "y", "theta")):
        out[f"abs_{axis}"] = mean_sd(np.abs(e[:, i]))
        out[f"mean_{axis}"] = mean_sd(e[:, i])
    return out


def success(trials: list[dict], against: str = "perceived") -> dict:
    """trials and, for 0.03 and 0.05, the count and fraction with final distance <= tolerance."""
    k = 0 if against == "perceived" else 1
    d = np.array([final_distances(t["record"])[k] for t in trials])
    n = len(trials)
    out = {"trials": n}
    for tol, name in ((0.03, "003"), (0.05, "005")):
        hits = int(np.sum(d <= tol))
        out[f"n_{name}"] = hits
        out[f"rate_{name}"] = hits / n if n else None
    return out


def pushes_until_true_goal(record: dict, tolerance: float = GOAL_TOLERANCE) -> int | None:
    """How many pushes until the true pose first came within `tolerance` of the goal; None if never."""
    goal = np.array(record["goal"])
    for i, p in enumerate(counted_pushes(record)):
        if float(pose_distance(np.array(p["true"]), goal, record.get("symmetry_order", 1))) < tolerance:
            return i + 1
    return None


def length(trials: list[dict], against: str = "perceived") -> dict:
    """Experiment length (pushes): over machine-terminated trials ("perceived", as the thesis), or
    ("true") the pushes until the true pose was first within 0.03, over trials where it was."""
    if against == "perceived":
        values = [len(t["record"]["pushes"]) for t in trials if termination(t["record"]) == "machine"]
    else:
        values = [n for n in (pushes_until_true_goal(t["record"]) for t in trials) if n is not None]
    return {"trials": len(values), "length": mean_sd(values)}


def push_cost(trials: list[dict], against: str = "perceived") -> dict:
    """Mean safety cost (4.3.2) per counted push, of the pose after it (perceived or true)."""
    costs = []
    for t in trials:
        if against == "perceived":
            costs.append(push_costs(t["record"]))
        else:
            ps = counted_pushes(t["record"])
            if ps:
                costs.append(safety_cost(np.array([p["true"] for p in ps]), np.array(t["record"]["goal"])))
    c = np.concatenate(costs) if costs else np.zeros(0)
    return {"trials": len(trials), "pushes": int(c.size), "cost": mean_sd(c)}


def _true_outside(record: dict) -> int:
    pushes = record["pushes"]
    if not pushes:
        return 0
    ys = [pushes[0]["true_before"][1]] + [p["true"][1] for p in counted_pushes(record)]
    return int(sum(abs(y) > SAFE_BAND_HALF_WIDTH for y in ys))


def time_outside(trials: list[dict], against: str = "perceived") -> dict:
    """Trials, trials with an observation outside |y| <= 0.02 m, and their mean count of such observations."""
    fn = observations_outside if against == "perceived" else _true_outside
    counts = [fn(t["record"]) for t in trials]
    outside = [c for c in counts if c > 0]
    return {"trials": len(trials), "outside": len(outside), "length": mean_sd(outside)}


def terminations(trials: list[dict]) -> dict:
    """How many trials ended by machine termination, manual termination (fault), and the push limit."""
    kinds = [termination(t["record"]) for t in trials]
    return {k: kinds.count(k) for k in ("machine", "manual", "limit")}
