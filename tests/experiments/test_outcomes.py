import math

import numpy as np

from pushlab.experiments import stats
from pushlab.experiments.outcomes import final_distances, push_errors, termination


def _push(before, predicted, perceived, fault=None):
    return {"before": before, "true_before": before, "push": {"start": [0, 0], "direction": 0.0, "distance": 0.05},
            "predicted": predicted, "perceived": perceived, "true": perceived, "states": [],
            "expected_cost": 0.1, "fault": fault}


def _record(pushes, reached, fault=None):
    return {"reached": reached, "fault": fault, "final_true_distance": 0.0, "final_perceived_distance": 0.0,
            "start_true": [0, 0, 0], "goal": [0.2, 0, 0], "pushes": pushes}


def test_faulted_push_is_left_out_and_final_pose_is_before_it():
    p1 = _push([0, 0, 0], [0.04, 0, 0], [0.05, 0.01, math.radians(2)])
    p2 = _push([0.05, 0.01, 0], [0.09, 0.01, 0], [0.3, 0.3, 1.0], fault="unwanted contact")
    rec = _record([p1, p2], reached=False, fault="unwanted contact")
    err = push_errors(rec)
    assert err.shape == (1, 3)
    np.testing.assert_allclose(err[0], [1.0, 1.0, 2.0], atol=1e-9)
    perceived, true = final_distances(rec)
    assert math.isclose(perceived, math.hypot(0.15, 0.01), rel_tol=1e-9)
    assert termination(rec) == "manual"
    trial = {"record": rec, "cell": {}}
    assert stats.length([trial])["trials"] == 0  # manual termination does not count for length
    assert stats.success([trial])["n_005"] == 0


def test_spread_is_standard_deviation_not_variance():
    s = stats.mean_sd([1.0, 3.0])
    assert s == {"mean": 2.0, "sd": math.sqrt(2.0)}
