"""The Panda arm as a pusher of the MuJoCo world (thesis 3.3, Algorithms 3.5 and 3.6).

One push (`pushlab.push.Push`, world frame, m, rad) is carried out as the PR2 did:

1. Plan (Alg 3.5): IK (mink) for the pre-push pose -- the push point at the push's
   start, at the box's mid height, its frame at Rz(direction); a joint path to it with
   OMPL's RRTConnect, collision-checked in MuJoCo against the table and the box. Where
   none is found, the start is backed off along the reverse push direction (moveAway,
   `backoff_step` per try) up to `max_tries`; as a last resort the approach is planned
   with box collisions off. The straight stroke is planned by Alg 3.6 (arm.push). All of
   it within `time_limit` s, else the push is a planning failure.
2. Execute the joint trajectory through the model's position actuators, watching every
   step for unwanted contacts (any arm geom but the stylus touching the box) and the
   push point's distance from the line.
3. Back off, lift and retract to a folded pose beside the arm's base, out of the
   scanner's view.

Faults (one-line strings, returned by `execute`) end the experiment: "planning
failure: ...", "unwanted contact: ...", "push left the line: ...".

The arm plans against the box pose the simulation holds (the world's truth); the
thesis's robot planned against its perceived box.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import mujoco
import numpy as np

from pushlab.errors import PushlabError
from pushlab.geometry import Pose
from pushlab.push import DESCENT_BACK, Push
from pushlab.world.arm.collision import ArmCollision
from pushlab.world.arm.ik import PushPointIK
from pushlab.world.arm.model import RETRACT_Q, ArmIndex, PandaMount, add_panda
from pushlab.world.arm.motion import plan_joint_path
from pushlab.world.arm.push import StraightPushPlanner, point_line_distance
from pushlab.world.scene import SceneConfig
from pushlab.world.sim import Sim

MAX_NUM_TRIES = 5  # Alg 3.5
PLAN_TIME_LIMIT = 30.0  # s per push plan
BACKOFF_STEP = 0.02  # m, moveAway's step back along the reverse push direction
JOINT_SPEED = 1.0  # rad/s, the fastest joint on the approach and retract paths
LIFT = 0.08  # m, lift of the push point after the stroke, before retracting
EXEC_LINE_TOL = 0.01  # m, the executed push point may stray this far from the line


@dataclass
class PushPlan:
    """A planned push: approach path (N, 7) rad, stroke waypoints (M, 7) rad, and what it took."""

    approach: np.ndarray
    stroke: np.ndarray
    start: np.ndarray  # (3,) m, where the stroke starts (the push start, perhaps backed off)
    end: np.ndarray  # (3,) m
    tries: int
    box_collisions_off: bool
    plan_time: float  # s
    notes: list[str] = field(default_factory=list)


class PlanningFailure(Exception):
    """No plan for this push; the message is the fault text."""


@dataclass
class PandaSettings:
    """Options of the arm pusher; units m, s, rad."""

    mount: PandaMount = field(default_factory=PandaMount)
    speed: float = 0.05  # m/s along the push
    max_tries: int = MAX_NUM_TRIES
    time_limit: float = PLAN_TIME_LIMIT
    backoff_step: float = BACKOFF_STEP
    clearance: float = 0.005  # m, planning margin to the table and the box
    line_tol: float = 0.003  # m, planned stroke deviation (Alg 3.6 splits beyond it)
    exec_line_tol: float = EXEC_LINE_TOL
    min_segment: float = 0.004  # m, Alg 3.6 stops splitting here

    def __post_init__(self):
        if not 0.005 <= self.speed <= 0.5:
            raise PushlabError(f"panda push speed must be in [0.005, 0.5] m/s, got {self.speed}")
        if int(self.max_tries) != self.max_tries or not 1 <= self.max_tries <= 20:
            raise PushlabError(f"max_tries must be an integer in [1, 20], got {self.max_tries}")
        if not 0.1 <= self.time_limit <= 600:
            raise PushlabError(f"plan time_limit must be in [0.1, 600] s, got {self.time_limit}")
        if not 0.0 < self.backoff_step <= 0.1:
            raise PushlabError(f"backoff_step must be in (0, 0.1] m, got {self.backoff_step}")


class PandaPusher:
    """The world's Pusher (see pusher.py) made of the menagerie's Panda.

    settings: PandaSettings; seed: for the numpy Generator handed to the planners;
    tip_radius (m): when given, the stylus radius (else the mount's).
    """

    name = "panda"

    def __init__(self, settings: PandaSettings | None = None, seed: int = 0, tip_radius: float | None = None):
        self.settings = settings or PandaSettings()
        if tip_radius is not None:
            self.settings = replace(self.settings, mount=replace(self.settings.mount, stylus_radius=float(tip_radius)))
        self.rng = np.random.default_rng(seed)
        self.box_height = 0.07
        self.log: list[dict] = []  # one record per executed push
        self.index: ArmIndex | None = None  # set by bind()

    # -- the Pusher interface ------------------------------------------------------
    def attach(self, spec: mujoco.MjSpec, config: SceneConfig) -> None:
        self.box_height = float(config.box_size[2])
        add_panda(spec, self.settings.mount)

    def bind(self, sim: Sim) -> None:
        self.index = ArmIndex.of(sim.model)
        self.checker = ArmCollision(sim.model, sim.box_geoms, self.settings.clearance)
        self.ik = PushPointIK(sim.model)
        self.stroke_planner = StraightPushPlanner(self.ik, self.checker, line_tol=self.settings.line_tol,
                                                  min_segment=self.settings.min_segment)
        self._arm_only = {int(g) for g in self.index.geoms} - {int(self.index.stylus)}
        self.park(sim)

    @property
    def contact_geoms(self) -> set[int]:
        return set() if self.index is None else {int(self.index.stylus)}

    def park(self, sim: Sim) -> None:
        """Put the arm in its folded pose, out of the scanner's view, at rest."""
        d = sim.data
        d.qpos[self.index.qpos] = RETRACT_Q
        d.qpos[self.index.finger_qpos] = 0.0
        d.qvel[self.index.dof] = 0.0
        self._hold(sim, RETRACT_Q)
        mujoco.mj_forward(sim.model, d)

    def arm_q(self, sim: Sim) -> np.ndarray:
        """The arm's joint angles joint1..7 (rad) now."""
        return sim.data.qpos[self.index.qpos].copy()

    def push_point(self, sim: Sim) -> np.ndarray:
        """World position (m) of the push point now."""
        return sim.data.site_xpos[self.index.site].copy()

    def execute(self, sim: Sim, push: Push, believed_box: Pose | None = None) -> str | None:
        """Plan (against `believed_box`, the perceived pose, or the true one when None) and carry out
        one push; None on success, else a one-line fault. The arm ends retracted."""
        record = {"push": push.to_dict()}
        self.log.append(record)
        try:
            plan = self.plan(sim, push, believed_box)
        except PlanningFailure as err:
            record["fault"] = str(err)
            self._retract(sim)
            return str(err)
        record.update(plan_time=plan.plan_time, tries=plan.tries, box_collisions_off=plan.box_collisions_off)
        # Before the stroke nothing may touch the box, the stylus included.
        fault = self._follow(sim, plan.approach, JOINT_SPEED, "on the approach", stylus_too=True)
        if fault is None:
            fault = self._stroke(sim, plan, record)
        self._retract(sim, fault is None)
        record["fault"] = fault
        return fault

    # -- planning (Alg 3.5) ------------------------------------------------------------
    def plan(self, sim: Sim, push: Push, believed_box: Pose | None = None) -> PushPlan:
        """Plan approach and stroke for `push` from the arm's current state, collision-checked against the
        box at `believed_box` (the true pose when None); raises PlanningFailure."""
        t0 = time.perf_counter()
        s = self.settings
        deadline = t0 + s.time_limit
        self.checker.set_world(sim.data.qpos if believed_box is None else sim.qpos_with_box(believed_box))
        q_now = self.arm_q(sim)
        z = self.box_height / 2
        unit = np.array([*push.unit, 0.0])
        # The pre-push pose is DESCENT_BACK behind the push start, as the tip's descent: a box perceived
        # 1-2 cm off is not landed on, and the extra stroke is free motion up to the planned start.
        start = np.array([push.start[0], push.start[1], z]) - DESCENT_BACK * unit
        end = np.array([*push.end, z])
        approach, q_goal, tries, off = None, None, 0, False
        goal_start = start
        while tries < s.max_tries and approach is None:
            tries += 1
            goal_start = start - (tries - 1) * s.backoff_step * unit
            q_goal = self._pre_push_q(q_now, goal_start, push.direction)
            if q_goal is not None:
                left = deadline - time.perf_counter()
                if left <= 0:
                    raise PlanningFailure(f"planning failure: no approach within {s.time_limit:g} s")
                approach = plan_joint_path(self.checker, q_now, q_goal, self.rng,
                                           time_limit=min(left, s.time_limit / s.max_tries))
        if approach is None and q_goal is not None:
            # Last resort (Alg 3.5): the farthest backed-off start, with box collisions off.
            off = True
            left = deadline - time.perf_counter()
            if left > 0:
                approach = plan_joint_path(self.checker, q_now, q_goal, self.rng, time_limit=left, with_box=False)
        if approach is None:
            raise PlanningFailure(
                f"planning failure: no approach to the push start ({push.start[0]:.3f}, {push.start[1]:.3f}) "
                f"after {tries} tries" + (" and with box collisions off" if off else ""))
        stroke = self.stroke_planner.plan(approach[-1], goal_start, end, push.direction)
        if stroke is None:
            raise PlanningFailure(
                f"planning failure: no straight stroke from ({goal_start[0]:.3f}, {goal_start[1]:.3f}) "
                f"to ({end[0]:.3f}, {end[1]:.3f})")
        if time.perf_counter() > deadline:
            raise PlanningFailure(f"planning failure: push plan took longer than {s.time_limit:g} s")
        return PushPlan(approach, stroke.waypoints, goal_start, end, tries, off, time.perf_counter() - t0)

    def _pre_push_q(self, q_now, position, yaw):
        """A collision-free IK solution (rad) for the pre-push pose, or None."""
        for seed in (q_now, RETRACT_Q, _NOMINAL_Q):
            res = self.ik.solve(seed, position, yaw)
            if res.ok and self.checker.is_free(res.q):
                return res.q
        return None

    # -- execution ------------------------------------------------------------------------
    def _hold(self, sim: Sim, q) -> None:
        sim.data.ctrl[self.index.actuators] = q
        sim.data.ctrl[self.index.gripper] = 0.0  # closed

    def _unwanted(self, sim: Sim, stylus_too: bool = False, table: bool = False) -> str | None:
        """The name of an arm geom touching the box that must not (the stylus too, before the stroke), and with
        `table` the name of an arm geom but the stylus and the base touching the table, as "<geom> (table)"."""
        watched = self._arm_only | ({int(self.index.stylus)} if stylus_too else set())
        on_table = self._arm_only - self.checker.base_geoms if table else set()
        table_geom = sim.model.geom("table").id
        for i in range(sim.data.ncon):
            c = sim.data.contact[i]
            a, b = int(c.geom1), int(c.geom2)
            for mine, other in ((a, b), (b, a)):
                if mine in watched and other in sim.box_geoms:
                    return self.checker.name(mine)
                if mine in on_table and other == table_geom:
                    return f"{self.checker.name(mine)} (table)"
        return None

    def _run(self, sim: Sim, times, path, where: str, watch: bool = True, on_step=None,
             stylus_too: bool = False) -> str | None:
        """Track the joint path (N, 7) rad reached at `times` (s from now) with the actuators; with `watch`,
        stop at an unwanted contact (with `stylus_too`, the stylus touching the box counts as one)."""
        t0 = sim.time
        total = float(times[-1])
        steps = max(1, int(np.ceil(total / sim.dt)))
        for k in range(1, steps + 1):
            t = min(k * sim.dt, total)
            q = np.array([np.interp(t, times, path[:, j]) for j in range(7)])
            sim.step(lambda q=q: self._hold(sim, q))
            if on_step is not None:
                on_step()
            if watch:
                geom = self._unwanted(sim, stylus_too)
                if geom is not None:
                    return f"unwanted contact: arm geom {geom} touched the box {where} (t={sim.time - t0:.2f} s)"
        return None

    def _follow(self, sim: Sim, path, speed: float, where: str, watch: bool = True,
                stylus_too: bool = False) -> str | None:
        path = np.asarray(path, float)
        if len(path) < 2:
            return None
        dt = np.maximum(np.max(np.abs(np.diff(path, axis=0)), axis=1) / speed, 0.02)
        times = np.concatenate([[0.0], np.cumsum(dt)])
        times = np.append(times, times[-1] + 0.3)  # dwell: let the servos catch up
        return self._run(sim, times, np.vstack([path, path[-1]]), where, watch, stylus_too=stylus_too)

    def _stroke(self, sim: Sim, plan: PushPlan, record: dict) -> str | None:
        wp = plan.stroke
        pts = np.array([self.ik.site_pose(q)[0] for q in wp])
        dt = np.maximum(np.linalg.norm(np.diff(pts, axis=0), axis=1) / self.settings.speed, sim.dt)
        times = np.concatenate([[0.0], np.cumsum(dt)])
        track = []
        fault = self._run(sim, times, wp, "during the stroke", on_step=lambda: track.append(self.push_point(sim)))
        dev = float(np.max(point_line_distance(np.array(track), plan.start, plan.end))) if track else 0.0
        record["line_deviation"] = dev
        if fault is None and dev > self.settings.exec_line_tol:
            fault = f"push left the line: the push point strayed {dev:.4f} m (> {self.settings.exec_line_tol} m)"
        return fault

    def _retract(self, sim: Sim, watch: bool = True) -> None:
        """Back off, lift, and go to the folded pose beside the base (out of the scanner's view)."""
        q = self.arm_q(sim)
        self.checker.set_world(sim.data.qpos)
        pos, rot = self.ik.site_pose(q)
        yaw = float(np.arctan2(rot[1, 0], rot[0, 0]))
        back = pos - 0.01 * np.array([np.cos(yaw), np.sin(yaw), 0.0])
        path = [q]
        for target in (back, back + [0.0, 0.0, LIFT]):
            res = self.ik.solve(path[-1], target, yaw, max_iters=150, posture=path[-1])
            if res.ok:
                path.append(res.q)
        self._follow(sim, np.array(path), JOINT_SPEED / 2, "backing off", watch=False)
        q = self.arm_q(sim)
        way = plan_joint_path(self.checker, q, RETRACT_Q, self.rng, time_limit=5.0)
        if way is None:
            way = plan_joint_path(self.checker, q, RETRACT_Q, self.rng, time_limit=5.0, with_box=False)
        if way is None:
            way = np.stack([q, RETRACT_Q])
        self._follow(sim, way, JOINT_SPEED, "retracting", watch=False)


# A seed for IK with the hand down in front of the base (rad, joint1..7).
_NOMINAL_Q = np.array([0.0, 0.3, 0.0, -2.2, 0.0, 2.5, 0.785])
