"""The Gymnasium environment of the fast ModelWorld: the planner as the policy, then random actions.

Observations are Dicts (achieved_goal: the perceived pose; desired_goal: the goal; observation: their
difference; world frame, m, m, rad); an action is one push, three numbers in [-1, 1].
"""

import math

import gymnasium
import numpy as np

import pushlab.gym  # noqa: F401  (registers pushlab/Push-v0 and pushlab/PushModel-v0)
from pushlab.geometry import Pose
from pushlab.params import ParamPrior
from pushlab.planning import Planner, PlannerConfig

env = gymnasium.make("pushlab/PushModel-v0", shape="box:0.10x0.15", goal=(0.10, 0.10, math.pi / 2),
                     render_mode="rgb_array")
print("observation space:", env.observation_space)
print("action space:", env.action_space)

obs, info = env.reset(seed=0)
shape, goal = env.unwrapped.shape, Pose(*obs["desired_goal"])
planner = Planner(shape, ParamPrior.for_shape(shape), PlannerConfig(), rng=np.random.default_rng(0))
done, total = False, 0.0
while not done:
    action = env.unwrapped.action_of(planner.plan(Pose(*obs["achieved_goal"]), goal).edge_push)
    obs, reward, terminated, truncated, info = env.step(action)
    total, done = total + reward, terminated or truncated
print(f"planner: {info['pushes']} pushes, reward {total:.3f} m, perceived distance {info['perceived_distance']:.3f}, "
      f"true {info['true_distance']:.3f}")
print("render():", env.render().shape, env.render().dtype)

env.action_space.seed(0)
obs, info = env.reset(seed=0)
done, total = False, 0.0
while not done:
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    total, done = total + reward, terminated or truncated
print(f"random:  {info['pushes']} pushes, reward {total:.3f} m, perceived distance {info['perceived_distance']:.3f}")
