"""The thesis's stop-and-look loop (Alg 3.1) against a ModelWorld: perceive, plan one push, execute, look.

A ModelWorld's truth is the thesis model with parameters drawn from the prior and hidden from the
planner; its observations add Gaussian noise (5 mm, 1 deg). The planner samples 100 parameter sets
from the prior for every one of its candidate pushes (Alg 3.2-3.3) and picks the push whose
predicted outcome is closest to the goal (0.20 m, 0, 0) on average.
"""

import numpy as np

from pushlab.control import GOAL, run_experiment
from pushlab.geometry import Polygon
from pushlab.params import ParamPrior
from pushlab.planning import Planner, PlannerConfig
from pushlab.world import ModelWorld

box = Polygon.box(0.10, 0.15)
prior = ParamPrior.for_shape(box)
world = ModelWorld.sample(box, prior, np.random.default_rng(0), sigma_xy=0.005, sigma_theta=np.radians(1))
planner = Planner(box, prior, PlannerConfig(method="sampling", cost="distance"), rng=np.random.default_rng(1))
record = run_experiment(world, planner, GOAL, mean_params=prior.mean())
for i, push in enumerate(record.pushes, 1):
    x, y, theta = push.true
    print(f"push {i}: true pose after x {x:.3f} m, y {y:.3f} m, theta {np.degrees(theta):5.1f} deg")
print(f"reached: {record.reached} after {len(record.pushes)} pushes; true distance to the goal "
      f"{record.final_true_distance:.3f} ({record.termination_rule})")
