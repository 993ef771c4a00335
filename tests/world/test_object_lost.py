"""A box knocked out of the scanner's view: the tracker reports it lost and the loop stops with "object lost"."""

import numpy as np

from pushlab.control.stop_and_look import GOAL, OBJECT_LOST, run_experiment
from pushlab.geometry import Pose
from pushlab.params import ParamPrior
from pushlab.planning.planner import Planner, PlannerConfig
from pushlab.world import World

FAR = Pose(2.5, 2.5, 0.0)  # m, world: off the table and out of the laser's sweep


def test_the_world_sees_the_box_on_the_table_and_loses_it_off_the_table():
    world = World("paper", seed=1, actuation_noise=False)
    world.observe()
    assert not world.object_lost()
    world.sim.set_box_pose(FAR)
    world.sim.settle(max_time=0.3)
    before = world._estimate
    assert world.observe() == before  # nothing fitted to noise: the last estimate stands
    assert world.object_lost()


class _KnockedAway(World):
    """A world where the first push sends the box off the table."""

    def execute(self, push):
        fault = super().execute(push)
        self.sim.set_box_pose(FAR)
        self.sim.settle(max_time=0.3)
        return fault


def test_the_loop_ends_with_object_lost_instead_of_fitting_noise():
    world = _KnockedAway("paper", seed=2, actuation_noise=False)
    prior = ParamPrior.table_4_2(world.shape.width)
    planner = Planner(world.shape, prior, PlannerConfig(samples=5), rng=np.random.default_rng(0))
    record = run_experiment(world, planner, GOAL, mean_params=prior.mean())
    assert record.fault == OBJECT_LOST and not record.reached
    assert len(record.pushes) == 1 and record.pushes[0].fault == OBJECT_LOST
