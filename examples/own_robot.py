"""Your own robot and tracker behind the loop: any object with `shape`, `observe`, `execute` and
`true_pose` is a world (`pushlab.control.stop_and_look.World`, a typing.Protocol).

Here the "robot" is a stand-in you would replace with your driver: its truth is the limit-surface
model, its tracker a camera that sees the pose 4 mm too far along x (a calibration bias) with 2 mm
and 0.5 deg of noise, and it refuses pushes that start outside its reach (a fault ends the run).
"""

import math

import numpy as np

from pushlab.control import GOAL, run_experiment
from pushlab.control.stop_and_look import World
from pushlab.geometry import Polygon, Pose
from pushlab.models import get_model, predict
from pushlab.params import ParamPrior
from pushlab.planning import Planner, PlannerConfig
from pushlab.push import Push


class MyRobot:
    """A world: the object's outline, a tracker (observe), an arm (execute) and, where known, the truth."""

    REACH = 0.35  # m from the world origin

    def __init__(self, shape: Polygon, rng: np.random.Generator):
        self.shape = shape
        self.rng = rng
        self.params = ParamPrior.for_shape(shape).mean()
        self.pose = Pose(0.0, 0.0, 0.0)

    def observe(self) -> Pose:  # the tracker: world frame, m and rad
        noise = self.rng.normal(0.0, [0.002, 0.002, math.radians(0.5)])
        return Pose(self.pose.x + 0.004 + noise[0], self.pose.y + noise[1], self.pose.theta + noise[2])

    def execute(self, push: Push) -> str | None:  # the arm: a fault text stops the loop
        if math.hypot(*push.start) > self.REACH:
            return "out of reach"
        self.pose, _ = predict(get_model("limit-surface"), self.shape, self.pose, push, self.params)
        return None

    def true_pose(self) -> Pose:  # for evaluation only; a real robot may return its best estimate
        return self.pose


box = Polygon.box(0.10, 0.15)
robot = MyRobot(box, np.random.default_rng(0))
print("MyRobot is a World:", isinstance(robot, World))
prior = ParamPrior.for_shape(box)
planner = Planner(box, prior, PlannerConfig(method="sampling", cost="distance"), rng=np.random.default_rng(1))
record = run_experiment(robot, planner, GOAL, mean_params=prior.mean())
print(f"reached: {record.reached} after {len(record.pushes)} pushes; perceived distance "
      f"{record.final_perceived_distance:.3f}, true distance {record.final_true_distance:.3f}")
