"""Your own outline and a goal that turns it: an L-shaped block pushed to (0.10 m, 0.10 m, 90 deg).

An outline is any simple polygon, counter-clockwise, in the object frame (m); convex or not. The
prior's centre of friction sits at the outline's area centroid (within +-W/20, W its x-extent).
With a goal that turns the object the planner tries pushes on every edge the tip can reach.
"""

import math

import numpy as np

from pushlab.control import run_experiment
from pushlab.geometry import Polygon, Pose
from pushlab.params import ParamPrior
from pushlab.planning import Planner, PlannerConfig
from pushlab.world import ModelWorld

ell = Polygon([[-0.05, -0.06], [0.05, -0.06], [0.05, -0.01], [0.0, -0.01], [0.0, 0.06], [-0.05, 0.06]], name="ell")
print(f"{ell.name}: area {ell.area * 1e4:.1f} cm^2, centroid ({ell.centroid[0]:.4f}, {ell.centroid[1]:.4f}) m, "
      f"convex {ell.is_convex}, symmetry order {ell.symmetry_order}")
prior = ParamPrior.for_shape(ell)
goal = Pose(0.10, 0.10, math.radians(90))
world = ModelWorld.sample(ell, prior, np.random.default_rng(3), sigma_xy=0.003, sigma_theta=np.radians(1))
planner = Planner(ell, prior, PlannerConfig(method="sampling", cost="distance"), rng=np.random.default_rng(4))
record = run_experiment(world, planner, goal, mean_params=prior.mean())
x, y, theta = record.pushes[-1].true
print(f"reached: {record.reached} after {len(record.pushes)} pushes; true pose x {x:.3f} m, y {y:.3f} m, "
      f"theta {np.degrees(theta):.1f} deg; true distance {record.final_true_distance:.3f}")
