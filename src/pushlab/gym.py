"""Gymnasium environments of the pushing task: `import pushlab.gym` registers two of them.

- ``pushlab/Push-v0``: the MuJoCo world (kinematic tip, laser scanner and tracker, actuation noise).
- ``pushlab/PushModel-v0``: the ModelWorld (the thesis model with hidden true parameters as the truth,
  Gaussian perception noise), fast.

Both are the feedback loop of thesis Chapter 4 with the planner replaced by the agent:

- observation: the perceived pose relative to the goal, (x - x_goal, y - y_goal, theta - theta_goal)
  in the world frame (m, m, rad; the angle wrapped to [-pi, pi), x and y clipped to +-OBS_RANGE m);
- action: one push, three numbers in [-1, 1] (a symmetric, normalised Box): the place on the
  outline (-1 ... 1 once round it counter-clockwise from vertex 0), the angle to the edge's inward
  normal (times MAX_ANGLE), and the distance pushed after contact (-1 ... 1 maps onto
  DISTANCE_RANGE m). The tip starts 1 cm clear of the contact, as the planner's pushes do
  (`pushlab.planning.planner.EdgePush`), placed on the perceived pose;
- reward: the decrease of the perceived pose distance to the goal (thesis 4.3.2, m);
- terminated: the perceived distance is below the goal tolerance (0.03), or the world reports a
  fault (unwanted contact, object lost; `info["fault"]`); truncated: after `max_pushes` pushes;
- `reset(seed=...)` draws the start pose of 4.1.1 and the world's seed from the environment's
  generator, so a seed gives the same episode.
"""

from __future__ import annotations

import math

import gymnasium
import numpy as np

from pushlab.control.stop_and_look import GOAL, GOAL_TOLERANCE, MAX_PUSHES, OBJECT_LOST, check_tolerance
from pushlab.errors import PushlabError
from pushlab.experiments.config import MATERIALS, WORLDS, Cell
from pushlab.experiments.trial import start_pose
from pushlab.experiments.worlds import make_world
from pushlab.geometry import Pose, pose_distance, wrap_angle
from pushlab.limits import MAX_EPISODE_PUSHES, check_count
from pushlab.planning.planner import EdgePush
from pushlab.push import DEFAULT_TIP_RADIUS

MAX_ANGLE = math.radians(36.0)  # rad: the planner's candidate angles (4.1.3)
DISTANCE_RANGE = (0.01, 0.10)  # m pushed after contact
OBS_RANGE = 1.0  # m: observed offsets are clipped to this


class PushEnv(gymnasium.Env):
    """Push a box to GOAL; `world` "mujoco" or "model", `material` as in `pushlab.world.materials`."""

    metadata = {"render_modes": []}

    def __init__(self, world: str = "model", material: str = "paper", max_pushes: int = MAX_PUSHES,
                 tolerance: float = GOAL_TOLERANCE):
        for what, value, allowed in (("material", material, MATERIALS), ("world", world, WORLDS)):
            if value not in allowed:
                raise PushlabError(f"unknown {what} {value!r}: allowed {', '.join(allowed)}")
        self.cell = Cell(material=material, method="sampling", cost="distance", world=world)
        self.max_pushes = check_count(max_pushes, "max_pushes", 1, MAX_EPISODE_PUSHES)
        self.tolerance = check_tolerance(tolerance)
        self.goal = GOAL
        self.action_space = gymnasium.spaces.Box(-1.0, 1.0, shape=(3,), dtype=np.float64)
        self.observation_space = gymnasium.spaces.Box(np.array([-OBS_RANGE, -OBS_RANGE, -math.pi]),
                                                      np.array([OBS_RANGE, OBS_RANGE, math.pi]), dtype=np.float64)
        self.world = None
        self.shape = None
        self._perceived: Pose | None = None
        self._pushes = 0
        self._ended = self._closed = False

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        if self._closed:
            raise gymnasium.error.ClosedEnvironmentError("the environment is closed: make a new one")
        super().reset(seed=seed)
        self._ended = False
        start = start_pose(self.np_random)
        self.world, self.shape = make_world(self.cell, start, int(self.np_random.integers(2**31)))
        self._perceived = self.world.observe()
        self._pushes = 0
        return self._observation(), self._info(None)

    def step(self, action):
        if self._closed:
            raise gymnasium.error.ClosedEnvironmentError("step() after close(): make a new environment")
        if self.world is None:
            raise gymnasium.error.ResetNeeded("call reset() before step()")
        if self._ended:
            raise gymnasium.error.ResetNeeded("the episode has ended (terminated or truncated): call reset()")
        push = self.edge_push(action).to_world(self.shape, self._perceived, DEFAULT_TIP_RADIUS)
        before = float(pose_distance(self._perceived, self.goal))
        fault = self.world.execute(push)
        if fault is None:
            self._perceived = self.world.observe()
            if getattr(self.world, "object_lost", bool)():
                fault = OBJECT_LOST
        self._pushes += 1
        after = float(pose_distance(self._perceived, self.goal))
        terminated = fault is not None or after < self.tolerance
        truncated = not terminated and self._pushes >= self.max_pushes
        self._ended = terminated or truncated
        return self._observation(), before - after, terminated, truncated, self._info(fault)

    def edge_push(self, action) -> EdgePush:
        """The push an action names, in the object frame (see the module docstring)."""
        a = np.asarray(action)
        if a.dtype.kind not in "iuf" or a.size != 3 or not np.all(np.isfinite(a)):
            raise ValueError(f"action must be 3 finite real numbers in [-1, 1], got {action!r}")
        a = np.clip(a.astype(float).reshape(3), -1.0, 1.0)
        around = 0.5 * (a[0] + 1.0) * len(self.shape)
        edge = min(int(around), len(self.shape) - 1)
        low, high = DISTANCE_RANGE
        distance = low + 0.5 * (a[2] + 1.0) * (high - low)
        return EdgePush(edge, float(around - edge), float(a[1] * MAX_ANGLE), float(distance))

    def action_of(self, push: EdgePush) -> np.ndarray:
        """The action naming `push` (for example a `pushlab.planning.Plan.edge_push`): the inverse of edge_push."""
        low, high = DISTANCE_RANGE
        return np.clip(np.array([2.0 * (push.edge + push.place) / len(self.shape) - 1.0, push.angle / MAX_ANGLE,
                                 2.0 * (push.distance - low) / (high - low) - 1.0]), -1.0, 1.0)

    def render(self):
        raise NotImplementedError("pushlab environments have no render mode (metadata['render_modes'] is empty); "
                                  "Push-v0's MuJoCo top view is env.unwrapped.world.render_top()")

    def close(self):
        self._closed, self.world = True, None
        super().close()

    @property
    def perceived(self) -> Pose:
        """The perceived pose (world frame, m, rad) the last observation holds."""
        return self._perceived

    def _observation(self) -> np.ndarray:
        d = self._perceived.as_array() - self.goal.as_array()
        return np.array([np.clip(d[0], -OBS_RANGE, OBS_RANGE), np.clip(d[1], -OBS_RANGE, OBS_RANGE),
                         float(wrap_angle(d[2]))])

    def _info(self, fault: str | None) -> dict:
        return {"pushes": self._pushes, "fault": fault,
                "perceived_distance": float(pose_distance(self._perceived, self.goal)),
                "true_distance": float(pose_distance(self.world.true_pose(), self.goal))}


gymnasium.register(id="pushlab/Push-v0", entry_point="pushlab.gym:PushEnv", kwargs={"world": "mujoco"})
gymnasium.register(id="pushlab/PushModel-v0", entry_point="pushlab.gym:PushEnv", kwargs={"world": "model"})
