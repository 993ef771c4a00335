"""A compiled scene plus the few queries pushers and the world need.

`Sim` owns the MjModel/MjData, steps time, reads and sets the box's planar pose
(world frame, m and rad), reports contacts between geoms, and calls an optional
frame hook (for video) every few steps.
"""

from __future__ import annotations

from collections.abc import Callable

import mujoco
import numpy as np

from pushlab.geometry import Pose
from pushlab.world.scene import PUSH_BITS


class Sim:
    """MuJoCo model and data with box-pose helpers. Built by `pushlab.world.World`."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData):
        self.model, self.data = model, data
        self.box_body = model.body("box").id
        # The box's planar joints x, y, z (slides) and yaw (hinge) are consecutive.
        self.box_qpos = model.joint("box_x").qposadr[0]
        self.box_dof = model.joint("box_x").dofadr[0]
        self.box_geoms = {g for g in range(model.ngeom) if model.geom_bodyid[g] == self.box_body}
        # The outline's geoms (one box, or one prism per convex piece): those a pusher touches, not the supports.
        self.box_hulls = {g for g in self.box_geoms if model.geom_contype[g] & PUSH_BITS}
        self.frame_hook: Callable[[Sim], None] | None = None
        self.after_step: list[Callable[[Sim], None]] = []  # called after every step (the obstacle contact monitor)
        self.frame_every = 20  # steps between video frames (25 fps at 2 ms)
        self.steps = 0

    @property
    def dt(self) -> float:
        return float(self.model.opt.timestep)

    @property
    def time(self) -> float:
        return float(self.data.time)

    def step(self, before: Callable[[], None] | None = None) -> None:
        """One physics step; `before` runs first (a pusher writes its kinematic state there)."""
        if before is not None:
            before()
        mujoco.mj_step(self.model, self.data)
        self.steps += 1
        for hook in self.after_step:
            hook(self)
        if self.frame_hook is not None and self.steps % self.frame_every == 0:
            self.frame_hook(self)

    def box_pose(self) -> Pose:
        """The box's planar pose in the world frame (its footprint centre on the table)."""
        q = self.data.qpos[self.box_qpos:self.box_qpos + 4]
        return Pose(float(q[0]), float(q[1]), float(q[3]))

    def box_height(self) -> float:
        """Height (m) of the box frame's origin above the table (0 when resting)."""
        return float(self.data.qpos[self.box_qpos + 2])

    def set_box_pose(self, pose: Pose) -> None:
        """Put the box at rest at `pose`, resting on the table (support just touching)."""
        q = self.data.qpos
        a = self.box_qpos
        q[a:a + 4] = [pose.x, pose.y, 0.0, pose.theta]
        self.data.qvel[self.box_dof:self.box_dof + 4] = 0.0
        mujoco.mj_forward(self.model, self.data)

    def qpos_with_box(self, pose: Pose) -> np.ndarray:
        """A copy of the world's joint positions with the box moved to `pose` (for planning on a belief)."""
        q = self.data.qpos.copy()
        q[self.box_qpos:self.box_qpos + 4] = [pose.x, pose.y, 0.0, pose.theta]
        return q

    def box_speed(self) -> tuple[float, float]:
        """Linear (m/s) and angular (rad/s) speed of the box."""
        v = self.data.qvel[self.box_dof:self.box_dof + 4]
        return float(np.linalg.norm(v[:3])), float(abs(v[3]))

    def contacts_with_box(self, geoms) -> list[int]:
        """Indices of active contacts between any geom in `geoms` and the box's outline geoms."""
        geoms = set(geoms)
        out = []
        for i in range(self.data.ncon):
            c = self.data.contact[i]
            pair = (int(c.geom1), int(c.geom2))
            if (pair[0] in self.box_hulls and pair[1] in geoms) or (pair[1] in self.box_hulls and pair[0] in geoms):
                out.append(i)
        return out

    def contact_force_on_box(self, geoms) -> np.ndarray:
        """Total world-frame force (N, 3) that geoms in `geoms` exert on the box through contacts."""
        total = np.zeros(3)
        f6 = np.zeros(6)
        for i in self.contacts_with_box(geoms):
            c = self.data.contact[i]
            mujoco.mj_contactForce(self.model, self.data, i, f6)
            frame = c.frame.reshape(3, 3)
            world = frame.T @ f6[:3]  # force on geom2 from geom1, in world coordinates... sign fixed below
            total += world if int(c.geom2) in self.box_hulls else -world
        return total

    def settle(self, max_time: float = 1.5, lin_tol: float = 1e-4, ang_tol: float = 1e-3, before=None) -> float:
        """Step until the box is at rest (below the speed tolerances, m/s and rad/s) or max_time (s) passes."""
        start = self.time
        quiet = 0
        while self.time - start < max_time:
            self.step(before)
            lin, ang = self.box_speed()
            quiet = quiet + 1 if (lin < lin_tol and ang < ang_tol) else 0
            if quiet >= 10:
                break
        return self.time - start
