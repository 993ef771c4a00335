"""The feedback loop in a model world: the issue's acceptance figure and the termination rules."""

import math

import numpy as np

from pushlab.control.stop_and_look import GOAL, run_experiment, without_timings
from pushlab.geometry import Polygon, Pose
from pushlab.params import ParamPrior
from pushlab.planning.planner import Planner, PlannerConfig
from pushlab.world.model_world import ModelWorld

BOX = Polygon.box(0.10, 0.15)
PRIOR = ParamPrior.table_4_2(0.10)


def _trial(seed):
    rng = np.random.default_rng(seed)
    world = ModelWorld.sample(BOX, PRIOR, rng, sigma_xy=0.005, sigma_theta=math.radians(1))
    planner = Planner(BOX, PRIOR, PlannerConfig(), rng=np.random.default_rng([seed, 1]))
    return run_experiment(world, planner, GOAL, mean_params=PRIOR.mean())


def test_default_planner_reaches_the_goal_in_19_of_20_noisy_trials():
    records = [_trial(seed) for seed in range(20)]
    good = [r.reached and r.final_true_distance < 0.05 and len(r.pushes) <= 15 for r in records]
    assert sum(good) >= 19, [(r.reached, r.final_true_distance, len(r.pushes)) for r in records]


def test_same_seed_same_experiment():
    a, b = _trial(5).to_dict(), _trial(5).to_dict()
    assert without_timings(a) == without_timings(b)
    assert all(p["plan_cpu_s"] > 0.0 for p in a["pushes"])


class _FaultyWorld(ModelWorld):
    def execute(self, push):
        super().execute(push)
        return "unwanted contact"


def test_a_fault_ends_the_experiment_after_that_push():
    rng = np.random.default_rng(0)
    world = _FaultyWorld(BOX, Pose(0, 0, 0), PRIOR.mean(), rng)
    rec = run_experiment(world, Planner(BOX, PRIOR, PlannerConfig(samples=5), rng=rng), GOAL,
                         mean_params=PRIOR.mean())
    assert len(rec.pushes) == 1 and rec.fault == "unwanted contact" and not rec.reached
    assert rec.pushes[0].fault == "unwanted contact"


def test_the_loop_stops_after_max_pushes():
    rng = np.random.default_rng(0)
    world = ModelWorld(BOX, Pose(0, 0, 0), PRIOR.mean(), rng)
    rec = run_experiment(world, Planner(BOX, PRIOR, PlannerConfig(samples=5), rng=rng), Pose(2.0, 0, 0),
                         mean_params=PRIOR.mean(), max_pushes=3)
    assert len(rec.pushes) == 3 and not rec.reached and rec.fault is None
    # Each record carries the states of the prediction and the perceived pose after the push.
    assert rec.pushes[0].states[0] == "NO_CONTACT" and rec.pushes[1].before == rec.pushes[0].perceived
