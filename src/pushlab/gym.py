"""Gymnasium environments of the pushing task: `import pushlab.gym` registers three of them.

- ``pushlab/Push-v0``: the MuJoCo world (kinematic tip, laser scanner and tracker, actuation noise).
- ``pushlab/PushModel-v0``: the ModelWorld (the thesis model with hidden true parameters as the truth,
  Gaussian perception noise), fast.
- ``pushlab/PushStream-v0``: pushing without stopping, the tip's velocity every 20 ms; the options and
  spaces below, with the differences `PushStreamEnv`'s docstring lists.

    env = gymnasium.make("pushlab/PushModel-v0", shape="tri1", goal=(0.10, 0.10, math.pi / 2),
                         material="rubber", render_mode="rgb_array")

The first two are the feedback loop of thesis Chapter 4 with the planner replaced by the agent:

- options (keyword arguments of `gymnasium.make`): `shape`, a shape string as `--shape` takes it
  (`box:WxL`, `polygon:...`, an MIT name with `shapes_file`), a `Polygon`, or a sequence of them to draw
  one from per episode; `goal`, a pose (x m, y m, theta rad; world frame; a `Pose` or three numbers),
  None for the thesis's (0.20, 0, 0), or "random" for one drawn per episode in RANDOM_GOALS (any
  heading); `material`; `max_pushes`; `tolerance`; `render_mode` None or "rgb_array";
- `reset(seed=..., options={"shape": ..., "goal": ..., "start": ...})` overrides the shape, the goal
  or the start pose (x, y, theta rad) for that episode; otherwise the start is that of 4.1.1;
- observation: a Dict, as goal-conditioned environments have it: "achieved_goal" the perceived pose,
  "desired_goal" the goal, "observation" their difference (x - x_goal, y - y_goal, theta - theta_goal);
  world frame, m, m, rad; x and y within +-OBS_RANGE m (clipped), angles wrapped to [-pi, pi);
- action: one push, three numbers in [-1, 1] (a symmetric, normalised Box): the place on the
  outline (-1 ... 1 once round it counter-clockwise from vertex 0), the angle to the edge's inward
  normal (times MAX_ANGLE), and the distance pushed after contact (-1 ... 1 maps onto
  DISTANCE_RANGE m). The tip starts 1 cm clear of the contact, as the planner's pushes do
  (`pushlab.planning.planner.EdgePush`), placed on the perceived pose;
- reward: the decrease of the perceived pose distance to the goal (thesis 4.3.2, m; headings modulo
  the outline's symmetry);
- terminated: the perceived distance is below the goal tolerance (0.03), or the world reports a
  fault (unwanted contact, object lost; `info["fault"]`); truncated: after `max_pushes` pushes;
- `reset(seed=...)` draws the shape, goal and start pose and the world's seed from the environment's
  generator, so a seed gives the same episode;
- `render()` with render_mode "rgb_array": an (H, W, 3) uint8 image, the MuJoCo world's top view
  (needs an offscreen renderer, MUJOCO_GL=egl) or, for the ModelWorld, a matplotlib drawing of the
  true pose, the perceived pose, the goal and the last push.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import gymnasium
import numpy as np

from pushlab.control.stop_and_look import GOAL, GOAL_TOLERANCE, MAX_PUSHES, OBJECT_LOST, check_tolerance
from pushlab.errors import PushlabError
from pushlab.experiments.config import DEFAULT_SHAPE, MATERIALS, WORLDS, Cell, check_goal
from pushlab.experiments.trial import start_pose
from pushlab.experiments.worlds import make_world, true_params
from pushlab.geometry import Polygon, Pose, pose_distance, wrap_angle
from pushlab.limits import MAX_EPISODE_PUSHES, MAX_EPISODE_STEPS, check_count
from pushlab.perception.stream_sensors import MocapSensor, camera_noise
from pushlab.planning.planner import EdgePush
from pushlab.push import DEFAULT_TIP_RADIUS, Push
from pushlab.shapes import parse_shape
from pushlab.world.stream import V_MAX, ContinuousModelWorld

MAX_ANGLE = math.radians(36.0)  # rad: the planner's candidate angles (4.1.3)
DISTANCE_RANGE = (0.01, 0.10)  # m pushed after contact
OBS_RANGE = 1.0  # m: observed offsets are clipped to this
RANDOM_GOALS = ((0.05, 0.30), 0.15)  # m: x range and |y| bound of goal="random" (inside the workspace)
RENDER_SIZE = (240, 320)  # pixels (height, width) of render()
CONTROL_PERIOD = 0.02  # s: PushStream-v0's control step (50 Hz, the continuous loop's rate)
MAX_STREAM_STEPS = 1_500  # PushStream-v0's default max_steps: 30 s of simulated time
TIP_RANGE = 0.5  # m: PushStream-v0's observed tip position (object frame) is clipped to this
TIP_CLEARANCE = 0.01  # m between the tip and the outline at reset


def _pose_space() -> gymnasium.spaces.Box:
    return gymnasium.spaces.Box(np.array([-OBS_RANGE, -OBS_RANGE, -math.pi]),
                                np.array([OBS_RANGE, OBS_RANGE, math.pi]), dtype=np.float64)


class PushEnv(gymnasium.Env):
    """Push an object to a goal; `world` "mujoco" or "model", the other options in the module docstring."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 2}

    def __init__(self, world: str = "model", material: str = "paper", max_pushes: int = MAX_PUSHES,
                 tolerance: float = GOAL_TOLERANCE, shape=DEFAULT_SHAPE, goal=None, render_mode: str | None = None,
                 shapes_file=None):
        for what, value, allowed in (("material", material, MATERIALS), ("world", world, WORLDS)):
            if value not in allowed:
                raise PushlabError(f"unknown {what} {value!r}: allowed {', '.join(allowed)}")
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise PushlabError(f"render_mode {render_mode!r}: allowed None or 'rgb_array'")
        self.world_kind, self.material, self.shapes_file = world, material, shapes_file
        self.max_pushes = check_count(max_pushes, "max_pushes", 1, MAX_EPISODE_PUSHES)
        self.tolerance = check_tolerance(tolerance)
        self.render_mode = render_mode
        self.shapes = self._shapes(shape)
        self.goal_option = goal if isinstance(goal, str) and goal == "random" else self._goal(goal)
        self.action_space = gymnasium.spaces.Box(-1.0, 1.0, shape=(3,), dtype=np.float64)
        self.observation_space = gymnasium.spaces.Dict(
            {"observation": _pose_space(), "achieved_goal": _pose_space(), "desired_goal": _pose_space()})
        self.world = None
        self.shape: Polygon | None = None
        self.goal = GOAL
        self._perceived: Pose | None = None
        self._last_push: Push | None = None
        self._pushes = 0
        self._ended = self._closed = False

    def _shapes(self, shape) -> list[Polygon]:
        """The shape option as a list of outlines (one drawn per episode)."""
        many = isinstance(shape, Sequence) and not isinstance(shape, str)
        items = list(shape) if many else [shape]
        if not items:
            raise PushlabError("shape: an empty list; give a shape string, a Polygon, or a list of them")
        return [s if isinstance(s, Polygon) else parse_shape(str(s), self.shapes_file) for s in items]

    @staticmethod
    def _goal(goal) -> Pose:
        if goal is None:
            return GOAL
        pose = goal if isinstance(goal, Pose) else Pose(*(float(v) for v in goal))
        check_goal(pose.as_array())
        return pose

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        if self._closed:
            raise gymnasium.error.ClosedEnvironmentError("the environment is closed: make a new one")
        super().reset(seed=seed)
        self._ended = False
        options = options or {}
        rng = self.np_random
        shapes = self._shapes(options["shape"]) if "shape" in options else self.shapes
        self.shape = shapes[int(rng.integers(len(shapes)))]
        if "goal" in options:
            self.goal = self._goal(options["goal"])
        elif isinstance(self.goal_option, Pose):
            self.goal = self.goal_option
        else:
            (x_lo, x_hi), y_max = RANDOM_GOALS
            self.goal = Pose(rng.uniform(x_lo, x_hi), rng.uniform(-y_max, y_max), rng.uniform(-math.pi, math.pi))
        start = Pose(*(float(v) for v in options["start"])) if "start" in options else start_pose(rng)
        self._last_push = None
        self._pushes = 0
        self._perceived = self._start_world(start, int(rng.integers(2**31)))
        return self._observation(), self._info(None)

    def _cell(self) -> Cell:
        """The campaign cell of this episode's world (material, shape, world kind)."""
        return Cell(material=self.material, method="sampling", cost="distance", world=self.world_kind,
                    shape=self.shape.name or "polygon", outline=tuple(map(tuple, self.shape.vertices.tolist())))

    def _start_world(self, start: Pose, seed: int) -> Pose:
        """Build this episode's world with the object at `start`; the first perceived pose."""
        self.world, _ = make_world(self._cell(), start, seed)
        return self.world.observe()

    def step(self, action):
        self._check_can_step()
        push = self.edge_push(action).to_world(self.shape, self._perceived, DEFAULT_TIP_RADIUS)
        before = self._distance(self._perceived)
        fault = self.world.execute(push)
        if fault is None:
            self._perceived = self.world.observe()
            if getattr(self.world, "object_lost", bool)():
                fault = OBJECT_LOST
        self._last_push = push
        self._pushes += 1
        after = self._distance(self._perceived)
        terminated = fault is not None or after < self.tolerance
        truncated = not terminated and self._pushes >= self.max_pushes
        self._ended = terminated or truncated
        return self._observation(), before - after, terminated, truncated, self._info(fault)

    def _check_can_step(self) -> None:
        """gymnasium's errors for a step after close(), before reset() or after the episode's end."""
        if self._closed:
            raise gymnasium.error.ClosedEnvironmentError("step() after close(): make a new environment")
        if self.world is None:
            raise gymnasium.error.ResetNeeded("call reset() before step()")
        if self._ended:
            raise gymnasium.error.ResetNeeded("the episode has ended (terminated or truncated): call reset()")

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

    def close(self):
        self._closed, self.world = True, None
        super().close()

    @property
    def perceived(self) -> Pose:
        """The perceived pose (world frame, m, rad) the last observation holds."""
        return self._perceived

    def render(self):
        """The scene as an (H, W, 3) uint8 image with render_mode "rgb_array", else None."""
        if self.render_mode != "rgb_array" or self.world is None:
            return None
        if hasattr(self.world, "render_top"):
            return self.world.render_top()
        from pushlab.experiments.log_figure import draw_model_world  # matplotlib, only when drawing

        return draw_model_world(self.shape, self.world.true_pose(), self._perceived, self.goal, self._last_push,
                                RENDER_SIZE)

    def _distance(self, pose: Pose) -> float:
        return float(pose_distance(pose, self.goal, self.shape.symmetry_order))

    def _observation(self) -> dict:
        seen, goal = self._clipped(self._perceived.as_array()), self._clipped(self.goal.as_array())
        d = self._perceived.as_array() - self.goal.as_array()
        return {"observation": self._clipped(d), "achieved_goal": seen, "desired_goal": goal}

    @staticmethod
    def _clipped(pose: np.ndarray) -> np.ndarray:
        return np.array([np.clip(pose[0], -OBS_RANGE, OBS_RANGE), np.clip(pose[1], -OBS_RANGE, OBS_RANGE),
                         float(wrap_angle(pose[2]))])

    def _info(self, fault: str | None) -> dict:
        return {"pushes": self._pushes, "fault": fault, "perceived_distance": self._distance(self._perceived),
                "true_distance": self._distance(self.world.true_pose())}


class PushStreamEnv(PushEnv):
    """Push without stopping: the tip's velocity set every CONTROL_PERIOD s, the pose seen by a camera model.

    The world is `pushlab.world.stream.ContinuousModelWorld` (the limit-surface model with the material's true
    parameters, `pushlab.experiments.worlds.true_params`; the tip's speed and acceleration limited to V_MAX
    and A_MAX), perceived by `pushlab.perception.stream_sensors.MocapSensor` (the overhead camera's measured
    noise, 30 Hz, one frame late). Options as `PushEnv`'s, with `max_steps` for `max_pushes`; then:

    - action: the tip's velocity (2,), world frame, in [-1, 1] times V_MAX (m/s), held for one period;
    - observation: as `PushEnv`'s, "observation" with two more numbers: the tip's position in the
      perceived object's frame (m, within +-TIP_RANGE);
    - reward: the decrease of the perceived pose distance to the goal over the step (m);
    - terminated: the perceived distance is below the tolerance; truncated: after `max_steps` steps;
    - at reset the tip waits, at rest, 1 cm behind the object on the side away from the goal until the
      camera's first frame arrives.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": round(1 / CONTROL_PERIOD)}

    def __init__(self, material: str = "paper", max_steps: int = MAX_STREAM_STEPS, tolerance: float = GOAL_TOLERANCE,
                 shape=DEFAULT_SHAPE, goal=None, render_mode: str | None = None, shapes_file=None):
        super().__init__("model", material, MAX_PUSHES, tolerance, shape, goal, render_mode, shapes_file)
        self.max_steps = check_count(max_steps, "max_steps", 1, MAX_EPISODE_STEPS)
        self.action_space = gymnasium.spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float64)
        low, high = _pose_space().low, _pose_space().high
        self.observation_space = gymnasium.spaces.Dict(
            {"observation": gymnasium.spaces.Box(np.append(low, [-TIP_RANGE] * 2), np.append(high, [TIP_RANGE] * 2),
                                                 dtype=np.float64),
             "achieved_goal": _pose_space(), "desired_goal": _pose_space()})
        self.sensor = None

    def _start_world(self, start: Pose, seed: int) -> Pose:
        self.world = ContinuousModelWorld(self.shape, start, true_params(self._cell()))
        self.world.place_tip(self._tip_start(start))
        self.sensor = MocapSensor(np.random.default_rng(seed), camera_noise(self.shape))
        while (seen := self.sensor.poll(self.world)) is None:  # the first frame, one frame late
            self.world.command(np.zeros(2), CONTROL_PERIOD)
        return seen.pose

    def _tip_start(self, start: Pose) -> np.ndarray:
        """The tip's place at reset (world m): TIP_CLEARANCE behind the outline at `start`, on the line from
        the goal through the object's centroid."""
        centre = start.to_world(self.shape.centroid[None])[0]
        away = centre - self.goal.as_array()[:2]
        length = float(np.hypot(*away))
        away = away / length if length > 1e-9 else np.array([-1.0, 0.0])  # at the goal already: from -x
        reach = float(np.max((start.to_world(self.shape.vertices) - centre) @ away))
        return centre + away * (reach + DEFAULT_TIP_RADIUS + TIP_CLEARANCE)

    def step(self, action):
        self._check_can_step()
        a = np.asarray(action)
        if a.dtype.kind not in "iuf" or a.size != 2 or not np.all(np.isfinite(a)):
            raise ValueError(f"action must be 2 finite real numbers in [-1, 1], got {action!r}")
        before = self._distance(self._perceived)
        self.world.command(np.clip(a.astype(float).reshape(2), -1.0, 1.0) * V_MAX, CONTROL_PERIOD)
        self._perceived = self.sensor.poll(self.world).pose
        self._pushes += 1
        after = self._distance(self._perceived)
        terminated = after < self.tolerance
        truncated = not terminated and self._pushes >= self.max_steps
        self._ended = terminated or truncated
        return self._observation(), before - after, terminated, truncated, self._info(None)

    def render(self):
        """The scene as an (H, W, 3) uint8 image with render_mode "rgb_array" (the tip's last 0.2 s drawn as
        its push), else None."""
        if self.render_mode != "rgb_array" or self.world is None:
            return None
        from pushlab.experiments.log_figure import draw_model_world  # matplotlib, only when drawing

        tip, v = self.world.tip_position(), self.world.velocity
        trail = Push(tuple(tip - 0.2 * v), math.atan2(v[1], v[0]), 0.2 * float(np.hypot(*v)))
        return draw_model_world(self.shape, self.world.true_pose(), self._perceived, self.goal, trail, RENDER_SIZE)

    def _observation(self) -> dict:
        obs = super()._observation()
        tip = np.clip(self._perceived.to_object(self.world.tip_position()), -TIP_RANGE, TIP_RANGE)
        return {**obs, "observation": np.append(obs["observation"], tip)}

    def _info(self, fault: str | None) -> dict:
        return {**super()._info(fault), "time_s": self.world.time}


gymnasium.register(id="pushlab/Push-v0", entry_point="pushlab.gym:PushEnv", kwargs={"world": "mujoco"})
gymnasium.register(id="pushlab/PushModel-v0", entry_point="pushlab.gym:PushEnv", kwargs={"world": "model"})
gymnasium.register(id="pushlab/PushStream-v0", entry_point="pushlab.gym:PushStreamEnv")
