"""Pushers: what moves along a `Push` in the MuJoCo world.

The interface (`Pusher`) every pusher implements -- the kinematic tip here, the
Panda arm in `pushlab.world.arm` -- so `World` can drive any of them:

1. ``attach(spec, config)`` adds the pusher's bodies/geoms/actuators to the
   uncompiled `mujoco.MjSpec` from `scene.build_scene` (before compiling).
   Geoms meant to touch the box use contype = conaffinity = `scene.PUSH_BITS`.
2. ``bind(sim)`` runs once after compiling: resolve ids in `sim.model`, park.
3. ``execute(sim, push, believed_box=None)`` performs one push (world frame, m, rad): approach,
   the straight stroke at the pusher's speed, back-off and retract out of the
   scanner's way. Step time only through ``sim.step``/``sim.settle`` (so video
   frames are recorded). Return None on success or a one-line fault text
   ("unwanted contact", "no motion plan", ...); after a fault the pusher must
   still be retracted. The world lets the box settle after `execute` returns.
   ``believed_box`` is the box pose the robot believes (its perception), which a
   pusher that plans (the arm) must plan against; None means the true pose.
4. ``park(sim)`` puts the pusher out of the way (used on reset).
5. ``contact_geoms`` is the set of pusher geom ids that may touch the box.

The kinematic `TipPusher` is a vertical cylinder (radius default 5 mm) on three
world-aligned slide joints whose positions and velocities are written every step
(a perfect position controller: the box's reaction cannot deflect it, while the
contact solver still sees the tip's true velocity, so tip-box friction is right).
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import mujoco
import numpy as np

from pushlab.errors import PushlabError
from pushlab.geometry import Pose
from pushlab.push import DEFAULT_TIP_RADIUS, DESCENT_BACK, Push
from pushlab.world.scene import PUSH_BITS, SceneConfig
from pushlab.world.sim import Sim

DEFAULT_SPEED = 0.05  # m/s along the push
PUSH_HEIGHT = 0.02  # m, height of the tip's centre above the table: low, so the box does not tip
APPROACH_SPEED = 0.25  # m/s for the descent and the retraction
HOVER = 0.05  # m above the box top for the approach
BACK_OFF = 0.005  # m backed off along the push before lifting, so the lift does not drag the box
PARK = (-0.45, -0.45, 0.30)  # m, out of the scanner's view


@runtime_checkable
class Pusher(Protocol):
    """What `World` needs from a pusher; see the module docstring."""

    name: str

    def attach(self, spec: mujoco.MjSpec, config: SceneConfig) -> None: ...

    def bind(self, sim: Sim) -> None: ...

    def park(self, sim: Sim) -> None: ...

    def execute(self, sim: Sim, push: Push, believed_box: Pose | None = None) -> str | None: ...

    @property
    def contact_geoms(self) -> set[int]: ...


class TipPusher:
    """A kinematic vertical-cylinder tip: radius (m), stroke speed (m/s)."""

    name = "tip"

    def __init__(self, radius: float = DEFAULT_TIP_RADIUS, speed: float = DEFAULT_SPEED):
        if not (0.001 <= radius <= 0.03):
            raise PushlabError(f"tip radius must be in [0.001, 0.03] m, got {radius}")
        if not (0.005 <= speed <= 0.5):
            raise PushlabError(f"push speed must be in [0.005, 0.5] m/s, got {speed}")
        self.radius, self.speed = float(radius), float(speed)
        self.box_height = 0.07
        self._target = np.array(PARK, float)
        self._geom: int | None = None  # set by bind()
        self._velocity = np.zeros(3)

    def attach(self, spec: mujoco.MjSpec, config: SceneConfig) -> None:
        self.box_height = config.box_size[2]
        body = spec.worldbody.add_body(name="tip", pos=[0, 0, 0])
        body.gravcomp = 1.0
        for axis, name in ((1, 0, 0), "tip_x"), ((0, 1, 0), "tip_y"), ((0, 0, 1), "tip_z"):
            body.add_joint(name=name, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=list(axis))
        geom = body.add_geom(name="tip_geom", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[self.radius, 0.015, 0],
                             rgba=[0.8, 0.1, 0.1, 1], mass=50.0)  # heavy: the contact barely moves it in a step
        geom.contype, geom.conaffinity = PUSH_BITS, PUSH_BITS
        geom.condim = 3
        # A visible rod up from the tip, no collisions.
        rod = body.add_geom(name="tip_rod", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.004, 0.1, 0],
                            pos=[0, 0, 0.115], rgba=[0.5, 0.5, 0.5, 1], mass=0.0)
        rod.contype, rod.conaffinity = 0, 0

    def bind(self, sim: Sim) -> None:
        m = sim.model
        self._qpos = np.array([m.joint(n).qposadr[0] for n in ("tip_x", "tip_y", "tip_z")])
        self._dof = np.array([m.joint(n).dofadr[0] for n in ("tip_x", "tip_y", "tip_z")])
        self._geom = m.geom("tip_geom").id
        self.park(sim)

    @property
    def contact_geoms(self) -> set[int]:
        return set() if self._geom is None else {self._geom}

    def position(self, sim: Sim) -> np.ndarray:
        """The tip centre's world position (m)."""
        return sim.data.qpos[self._qpos].copy()

    def _write(self, sim: Sim) -> None:
        sim.data.qpos[self._qpos] = self._target
        sim.data.qvel[self._dof] = self._velocity

    def park(self, sim: Sim) -> None:
        self._target, self._velocity = np.array(PARK, float), np.zeros(3)
        self._write(sim)
        mujoco.mj_forward(sim.model, sim.data)

    def _move(self, sim: Sim, goal, speed: float, stop_on_contact: bool = False) -> bool:
        """Move the tip in a straight line to `goal` at `speed`; True if it touched the box on the way."""
        start = self._target.copy()
        goal = np.asarray(goal, float)
        length = float(np.linalg.norm(goal - start))
        n = max(1, int(np.ceil(length / (speed * sim.dt))))
        velocity = (goal - start) / (n * sim.dt)
        touched = False
        for k in range(1, n + 1):
            self._target, self._velocity = start + (goal - start) * (k / n), velocity
            sim.step(lambda: self._write(sim))
            if stop_on_contact and sim.contacts_with_box(self.contact_geoms):
                touched = True
                break
        self._velocity = np.zeros(3)
        return touched

    def execute(self, sim: Sim, push: Push, believed_box: Pose | None = None) -> str | None:
        """Descend DESCENT_BACK behind the push start, stroke along the push to its end, back off, lift
        and park. The tip plans nothing, so `believed_box` is not used."""
        s = np.asarray(push.start, float) - DESCENT_BACK * push.unit
        top = self.box_height + HOVER
        self._target, self._velocity = np.array([s[0], s[1], top]), np.zeros(3)
        self._write(sim)
        fault = None
        if self._move(sim, [s[0], s[1], PUSH_HEIGHT], APPROACH_SPEED, stop_on_contact=True):
            fault = "unwanted contact: the tip met the box while descending to the push start"
        else:
            end = push.end
            self._move(sim, [end[0], end[1], PUSH_HEIGHT], self.speed)
            back = end - BACK_OFF * push.unit
            self._move(sim, [back[0], back[1], PUSH_HEIGHT], self.speed)
        here = self._target
        self._move(sim, [here[0], here[1], top], APPROACH_SPEED)
        self.park(sim)
        return fault
