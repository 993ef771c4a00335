"""Inverse kinematics of the push point with mink: a pose of the push-point frame to joint angles.

Target: the push-point site (see arm.model) at a world position (m) with its frame at
Rz(yaw) (rad): x horizontal along the push, z up. Roll and pitch are held tightly,
yaw only loosely (thesis Fig 3-8: the hand may turn about the vertical), so the
solver trades a little yaw for reach.
"""

from __future__ import annotations

from dataclasses import dataclass

import mink
import mujoco
import numpy as np

from pushlab.world.arm.model import PUSH_SITE, ArmIndex


def yaw_rotation(yaw: float) -> np.ndarray:
    """Rotation matrix (3, 3) of a turn by yaw (rad) about world z."""
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@dataclass
class IKResult:
    """q: joint1..7 (rad); pos_err (m), tilt_err and yaw_err (rad) of the reached pose."""

    q: np.ndarray
    pos_err: float
    tilt_err: float
    yaw_err: float
    ok: bool


class PushPointIK:
    """Solve for the arm's joint angles that put the push point at a pose (mink, QP solver daqp)."""

    def __init__(self, model: mujoco.MjModel, yaw_cost: float = 0.05, pos_tol: float = 1e-3,
                 tilt_tol: float = 0.02, yaw_tol: float = 0.35):
        self.index = ArmIndex.of(model)
        self.model = model
        self.config = mink.Configuration(model)
        self.task = mink.FrameTask(PUSH_SITE, "site", position_cost=1.0,
                                   orientation_cost=[1.0, 1.0, yaw_cost], lm_damping=1e-4)
        self.posture = mink.PostureTask(model, cost=1e-3)
        self.limits = [mink.ConfigurationLimit(model, gain=0.5, min_distance_from_limits=0.02)]
        self.pos_tol, self.tilt_tol, self.yaw_tol = pos_tol, tilt_tol, yaw_tol
        self._q = model.qpos0.copy()

    def _set(self, q) -> None:
        full = self._q.copy()
        full[self.index.qpos] = q
        full[self.index.finger_qpos] = 0.0
        self.config.update(full)

    def _errors(self) -> tuple[float, float, float]:
        d = self.config.data
        pos = d.site_xpos[self.index.site]
        rot = d.site_xmat[self.index.site].reshape(3, 3)
        pos_err = float(np.linalg.norm(pos - self._target_pos))
        tilt_err = float(np.arccos(np.clip(rot[2, 2], -1.0, 1.0)))
        x_axis = rot[:, 0]
        yaw = np.arctan2(x_axis[1], x_axis[0])
        yaw_err = float(abs((yaw - self._target_yaw + np.pi) % (2 * np.pi) - np.pi))
        return pos_err, tilt_err, yaw_err

    def solve(self, q_start, position, yaw: float, max_iters: int = 300, dt: float = 0.05,
              posture=None) -> IKResult:
        """Iterate differential IK from q_start (rad) to the push point at `position` (m), Rz(yaw)."""
        self._aim(position, yaw)
        self._set(q_start)
        post = self.config.q.copy()
        if posture is not None:
            post[self.index.qpos] = posture
        self.posture.set_target(post)
        errs = self._errors()
        for _ in range(max_iters):
            if self._converged(errs):
                break
            self._integrate(dt)
            errs = self._errors()
        q = self.config.q[self.index.qpos].copy()
        return IKResult(q, *errs, ok=self._converged(errs))

    def _aim(self, position, yaw: float) -> None:
        self._target_pos = np.asarray(position, float)
        self._target_yaw = float(yaw)
        self.task.set_target(mink.SE3.from_rotation_and_translation(
            mink.SO3.from_matrix(yaw_rotation(yaw)), self._target_pos))

    def _integrate(self, dt: float) -> None:
        """One step of differential IK (the task, the posture, the joint limits): arm joints only, over dt s."""
        vel = mink.solve_ik(self.config, [self.task, self.posture], dt, "daqp", damping=1e-3, limits=self.limits)
        vel[np.setdiff1d(np.arange(self.model.nv), self.index.dof)] = 0.0
        self.config.integrate_inplace(vel, dt)

    def step(self, q, position, yaw: float, dt: float, posture) -> np.ndarray:
        """One differential-IK step over dt s from q (rad) towards the push point at `position` (world m), Rz(yaw)
        (roll and pitch held, yaw loose), the posture task pulling towards `posture` (rad): the new joint angles."""
        self._aim(position, yaw)
        self._set(q)
        post = self.config.q.copy()
        post[self.index.qpos] = posture
        self.posture.set_target(post)
        self._integrate(dt)
        return self.config.q[self.index.qpos].copy()

    def _converged(self, errs) -> bool:
        return errs[0] < self.pos_tol and errs[1] < self.tilt_tol and errs[2] < self.yaw_tol

    def site_pose(self, q) -> tuple[np.ndarray, np.ndarray]:
        """Push-point position (3,) in m and rotation (3, 3) in the world at q."""
        self._set(q)
        d = self.config.data
        return d.site_xpos[self.index.site].copy(), d.site_xmat[self.index.site].reshape(3, 3).copy()
