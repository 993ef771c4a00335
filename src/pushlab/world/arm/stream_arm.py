"""The Panda driven by a stream of push-point velocity commands, for `pushlab.world.stream.ContinuousWorld`.

`StreamPanda` offers the stream pusher's interface (as `pushlab.world.stream.StreamTip`): ``place(sim, xy)``,
``drive(sim, velocity, duration)``, ``position(sim)`` and ``radius``. Frames: world, m, s, rad.

- ``place``: the push point is brought to world xy at the box's mid height (PandaPusher's push height: hand and
  fingers stay above the box) with its frame at Rz(0), its x axis along world +x (the first push direction of
  line, circle and eight, whose pushed edge faces +x). The machinery is PandaPusher's: a collision-free IK
  solution (`PushPointIK`) and an OMPL joint path to it from where the arm is, executed by the position actuators
  (then held `PLACE_SETTLE` s) and watched for any arm geom (the stylus included) touching the box.
- ``drive``: at every physics step the commanded velocity, within `pushlab.world.stream.limited` (the tip's V_MAX,
  A_MAX), moves the push point's target; one step of mink's differential IK (`PushPointIK.step`: a frame task on
  the push-point site, roll and pitch held, yaw loose, a posture task towards the placed configuration, the joint
  limits) from the last joint target gives the next joint target, held by the arm's position actuators. The
  actuators are servos kp (q_ctrl - q) - kv qdot against the joint damping d, which at a steady joint speed
  qdot lag (kv + d) / kp * qdot behind their target (0.1 s: 5 mm at 0.05 m/s); the target sent leads by that
  much (velocity feed-forward from the IK's joint velocity). The distance from the push point to its target after
  each step is recorded (`lag`, m).
- Unwanted contacts: any arm geom but the stylus touching the box, or any but the stylus and the base touching the
  table, is reported as PandaPusher reports it, a one-line fault in `faults` (once per geom); the stream goes on.
"""

from __future__ import annotations

import numpy as np

from pushlab.errors import PushlabError
from pushlab.world.arm.motion import plan_joint_path
from pushlab.world.arm.panda import JOINT_SPEED, PandaPusher
from pushlab.world.sim import Sim
from pushlab.world.stream import limited

PLACE_YAW = 0.0  # rad, the push-point frame's yaw in the world while streaming (its x along world +x)
PLACE_PLAN_S = 10.0  # s, the planning time allowed for the approach
PLACE_SETTLE = 0.5  # s held at the start after the approach, for the servos to settle (to < 0.5 mm)


class StreamPanda(PandaPusher):
    """The Panda as a velocity-stream pusher (module docstring); the arguments are PandaPusher's."""

    name = "stream-panda"

    def __init__(self, settings=None, seed: int = 0, tip_radius: float | None = None):
        super().__init__(settings, seed, tip_radius)
        self.velocity = np.zeros(2)  # m/s, the push point target's velocity now
        self.lag: list[float] = []  # m, push point to its target after each streamed physics step
        self.faults: list[str] = []  # one-line unwanted-contact faults, once per geom
        self._target = np.zeros(3)
        self._q = self._posture = None

    @property
    def radius(self) -> float:
        """The stylus radius (m)."""
        return float(self.settings.mount.stylus_radius)

    def bind(self, sim: Sim) -> None:
        super().bind(sim)
        m, ix = sim.model, self.index
        self._lead = (-m.actuator_biasprm[ix.actuators, 2] + m.dof_damping[ix.dof]) / ix.kp  # s, per joint

    def position(self, sim: Sim) -> np.ndarray:
        """The push point's world position (m)."""
        return self.push_point(sim)

    def place(self, sim: Sim, xy) -> None:
        """Bring the push point to world xy (m) at the box's mid height, at rest (module docstring); a start the
        arm cannot reach or plan to is one PushlabError."""
        target = np.array([float(xy[0]), float(xy[1]), self.box_height / 2])
        self.checker.set_world(sim.data.qpos)
        q_now = self.arm_q(sim)
        q_goal = self._pre_push_q(q_now, target, PLACE_YAW)
        path = None if q_goal is None else plan_joint_path(self.checker, q_now, q_goal, self.rng,
                                                           time_limit=PLACE_PLAN_S)
        if path is None:
            raise PushlabError(f"the Panda cannot reach or plan to the push start ({target[0]:.3f}, "
                               f"{target[1]:.3f}, {target[2]:.3f}) m from its base at {self.settings.mount.base_pos}")
        fault = self._follow(sim, path, JOINT_SPEED, "on the approach", stylus_too=True) or \
            self._run(sim, [0.0, PLACE_SETTLE], np.stack([q_goal, q_goal]), "settling", stylus_too=True)
        if fault is not None:
            self.faults.append(fault)
        self._target, self._q, self._posture = target, q_goal, q_goal
        self.velocity = np.zeros(2)

    def drive(self, sim: Sim, velocity, duration: float) -> None:
        """Follow the world velocity (2,) m/s for `duration` s within the limits, one IK step per physics step."""
        if self._q is None:
            raise PushlabError("StreamPanda.drive before place: put the push point down first")
        for _ in range(max(1, int(round(duration / sim.dt)))):
            self.velocity = limited(self.velocity, velocity, sim.dt)
            self._target = self._target + np.array([self.velocity[0], self.velocity[1], 0.0]) * sim.dt
            q = self.ik.step(self._q, self._target, PLACE_YAW, sim.dt, self._posture)
            ahead = q + self._lead * (q - self._q) / sim.dt
            self._q = q
            sim.step(lambda ahead=ahead: self._hold(sim, ahead))
            self.lag.append(float(np.linalg.norm(self.push_point(sim) - self._target)))
            geom = self._unwanted(sim, table=True)
            if geom is not None and not any(f" {geom.removesuffix(' (table)')} touched" in f for f in self.faults):
                name, what = (geom[:-8], "table") if geom.endswith(" (table)") else (geom, "box")
                self.faults.append(f"unwanted contact: arm geom {name} touched the {what} while streaming "
                                   f"(t={sim.time:.2f} s)")
