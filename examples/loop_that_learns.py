"""The loop that learns: a particle filter over the pose, the six parameters and the pusher's
calibration offset, and a planner that plans on samples of that belief (`method="belief"`).

The world's pusher lands 1 cm further along x than commanded (unknown to the planner); the
filter's prior on that offset is N(0, 1 cm) per axis. The loop stops when the posterior says
P(distance < 0.03) >= 0.85.
"""

import numpy as np

from pushlab.control import GOAL, run_experiment
from pushlab.estimation import ParticleFilter
from pushlab.geometry import Polygon
from pushlab.models import get_model
from pushlab.params import ParamPrior
from pushlab.planning import Planner, PlannerConfig
from pushlab.world import ModelWorld

box = Polygon.box(0.10, 0.15)
prior = ParamPrior.for_shape(box)
world = ModelWorld.sample(box, prior, np.random.default_rng(0), sigma_xy=0.008, sigma_theta=np.radians(3),
                          calibration_offset=(0.01, 0.0))
planner = Planner(box, prior, PlannerConfig(method="belief"), rng=np.random.default_rng(1))
belief = ParticleFilter(box, prior, get_model("thesis"), rng=np.random.default_rng(2))
record = run_experiment(world, planner, GOAL, mean_params=prior.mean(), estimator=belief)
summary = belief.summary()
print(f"reached: {record.reached} after {len(record.pushes)} pushes ({record.termination_rule}); "
      f"true distance {record.final_true_distance:.3f}")
print(f"calibration offset x: believed {1000 * summary['params']['offset_x']:.1f} mm "
      f"(sd {1000 * summary['params_sd']['offset_x']:.1f}), true 10.0 mm")
