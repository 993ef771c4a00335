"""Continuous pushing: a tip driven by a stream of velocity commands, in the MuJoCo world or a model world.

The tip is kinematic (as `pushlab.world.pusher.TipPusher`): each command is a world-frame velocity (m/s, x and
y; the tip stays at `PUSH_HEIGHT`) held for one control period, and the tip follows it within a speed limit
(`V_MAX`, 0.2 m/s) and an acceleration limit (`A_MAX`, 2 m/s^2) applied at every physics step. Both worlds
offer the same interface to the continuous loop (`pushlab.control.continuous`):

- ``time`` (s of simulated time), ``place_tip(xy)`` (the approach: the tip put down at rest at xy, world m),
  ``command(velocity, duration)``, ``tip_position()`` (world m), ``true_pose()``, ``table`` (the table top's
  x min, x max, y min, y max, world m, that plans keep the object within; None for the model world, which has no
  edge), ``on_table()`` (False once the object has been pushed off the edge and dropped `FALLEN` m), and
- ``shove(dx, dy, dtheta)``: the world moves the object by (dx, dy) m and turns it by dtheta rad about its
  frame's origin, as a disturbance; if the tip would then be inside the object, the object is moved on along
  the tip-to-contact normal until the tip only touches it.

`ContinuousWorld` wraps a `pushlab.world.World` built with a `StreamTip` (or the Panda following the same
stream, `pushlab.world.arm.stream_arm.StreamPanda`); `ContinuousModelWorld`'s truth is the
ellipsoidal limit-surface model (`pushlab.models.limit_surface`) with hidden true parameters, each physics
step one push of the model.
"""

from __future__ import annotations

import math
from typing import Protocol, runtime_checkable

import mujoco
import numpy as np

from pushlab.geometry import Polygon, Pose
from pushlab.models.limit_surface import LimitSurfaceModel
from pushlab.params import PhysicalParams
from pushlab.push import DEFAULT_TIP_RADIUS
from pushlab.world.pusher import PUSH_HEIGHT, TipPusher
from pushlab.world.scene import TABLE_TOP
from pushlab.world.sim import Sim

V_MAX = 0.2  # m/s
A_MAX = 2.0  # m/s^2
MODEL_STEP = 0.002  # s, the model world's physics step (the MuJoCo world's timestep)
FALLEN = 0.01  # m: an object this far below the table's top has gone over its edge


def limited(previous: np.ndarray, wanted: np.ndarray, dt: float, v_max: float = V_MAX,
            a_max: float = A_MAX) -> np.ndarray:
    """The velocity (2,) m/s reached from `previous` towards `wanted` in dt s within the speed and acceleration
    limits."""
    wanted = np.asarray(wanted, float)
    speed = float(np.hypot(*wanted))
    if speed > v_max:
        wanted = wanted * (v_max / speed)
    change = wanted - previous
    size = float(np.hypot(*change))
    if size > a_max * dt:
        change = change * (a_max * dt / size)
    return previous + change


def _clear_of_tip(shape: Polygon, pose: Pose, tip: np.ndarray, radius: float) -> Pose:
    """`pose` moved along the tip's contact normal until the tip (world m) is at least `radius` from the outline."""
    local = pose.to_object(tip)
    depth = radius - float(shape.signed_distance(local[None])[0])
    if depth <= 0:
        return pose
    from pushlab.models.contact import nearest_boundary

    closest, _, normal, _ = nearest_boundary(shape.vertices, local[None])
    away = -pose.rotation() @ normal[0]  # the object moves away from the tip: against the outward normal
    return Pose(pose.x + depth * away[0], pose.y + depth * away[1], pose.theta)


class StreamTip(TipPusher):
    """The kinematic tip of `TipPusher`, driven by velocity commands (see the module docstring)."""

    name = "stream-tip"

    def __init__(self, radius: float = DEFAULT_TIP_RADIUS):
        super().__init__(radius)
        self.velocity = np.zeros(2)

    def place(self, sim: Sim, xy) -> None:
        """Put the tip down at rest at world xy (m), push height."""
        self._target = np.array([float(xy[0]), float(xy[1]), PUSH_HEIGHT])
        self._velocity, self.velocity = np.zeros(3), np.zeros(2)
        self._write(sim)
        mujoco.mj_forward(sim.model, sim.data)

    def drive(self, sim: Sim, velocity, duration: float) -> None:
        """Follow the world velocity (2,) m/s for `duration` s within the limits, one physics step at a time."""
        for _ in range(max(1, int(round(duration / sim.dt)))):
            self.velocity = limited(self.velocity, velocity, sim.dt)
            self._velocity = np.array([self.velocity[0], self.velocity[1], 0.0])
            self._target = self._target + self._velocity * sim.dt
            sim.step(lambda: self._write(sim))


@runtime_checkable
class StreamPusher(Protocol):
    """What `ContinuousWorld` needs from its pusher: `StreamTip`, or the Panda's
    `pushlab.world.arm.stream_arm.StreamPanda`."""

    radius: float

    def place(self, sim: Sim, xy) -> None: ...

    def drive(self, sim: Sim, velocity, duration: float) -> None: ...

    def position(self, sim: Sim) -> np.ndarray: ...


class ContinuousWorld:
    """The MuJoCo world pushed by a velocity stream. `world`: a `pushlab.world.World` whose pusher is a
    `StreamPusher`; `sim`, `shape` and `config` are the world's."""

    def __init__(self, world):
        if not isinstance(world.pusher, StreamPusher):
            raise TypeError("ContinuousWorld needs a World built with pusher=StreamTip() or StreamPanda()")
        self.world, self.sim, self.shape, self.tip = world, world.sim, world.shape, world.pusher
        self.table = TABLE_TOP

    @property
    def time(self) -> float:
        return self.sim.time

    def place_tip(self, xy) -> None:
        self.tip.place(self.sim, xy)

    def tip_position(self) -> np.ndarray:
        return self.tip.position(self.sim)[:2]

    def command(self, velocity, duration: float) -> None:
        self.tip.drive(self.sim, velocity, duration)

    def true_pose(self) -> Pose:
        return self.sim.box_pose()

    def on_table(self) -> bool:
        return self.sim.box_height() > -FALLEN

    def shove(self, dx: float, dy: float, dtheta: float) -> None:
        pose = self.true_pose()
        moved = Pose(pose.x + dx, pose.y + dy, pose.theta + dtheta)
        self.sim.set_box_pose(_clear_of_tip(self.shape, moved, self.tip_position(), self.tip.radius))


class ContinuousModelWorld:
    """A world whose truth is the limit-surface model with true `params` (scalars), for tests and quick runs:
    `shape` at `start` (world), the tip of `tip_radius` m parked far away until `place_tip`, one push of the
    model every `step` s (the limits applied at each)."""

    def __init__(self, shape: Polygon, start: Pose, params: PhysicalParams, tip_radius: float = DEFAULT_TIP_RADIUS,
                 step: float = MODEL_STEP):
        self.shape, self.params, self.radius = shape, params.as_arrays(1), float(tip_radius)
        self.step = float(step)
        self.model = LimitSurfaceModel()
        self._pose, self._tip, self.velocity = start, np.array([-10.0, -10.0]), np.zeros(2)
        self.time = 0.0
        self.table = None  # the model's table has no edge

    def place_tip(self, xy) -> None:
        self._tip, self.velocity = np.array(xy, float), np.zeros(2)

    def tip_position(self) -> np.ndarray:
        return self._tip.copy()

    def true_pose(self) -> Pose:
        return self._pose

    def on_table(self) -> bool:
        return True

    def command(self, velocity, duration: float) -> None:
        for _ in range(max(1, int(round(duration / self.step)))):
            self.velocity = limited(self.velocity, velocity, self.step)
            distance = float(np.hypot(*self.velocity)) * self.step
            if distance > 0:
                out = self.model.rollout(self.shape, self._pose.as_array()[None], self._tip[None],
                                         np.array([math.atan2(self.velocity[1], self.velocity[0])]),
                                         np.array([distance]), self.params, self.radius)
                self._pose = Pose.from_array(out.poses[0])
            self._tip = self._tip + self.velocity * self.step
            self.time += self.step

    def shove(self, dx: float, dy: float, dtheta: float) -> None:
        moved = Pose(self._pose.x + dx, self._pose.y + dy, self._pose.theta + dtheta)
        self._pose = _clear_of_tip(self.shape, moved, self._tip, self.radius)
