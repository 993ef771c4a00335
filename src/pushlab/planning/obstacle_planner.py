"""Planning pushes among obstacles: a search over push sequences with the push model as the propagator
(a weighted A* of our own by default; OMPL's control RRT or KPIECE1 on request), and the thesis planner for
the last stretch.

Each plan (`ObstaclePlanner.plan`, world frame, m, rad):

1. The margin rule (`margin`): every planned state keeps the object's outline at least
   m = min(MARGIN_MAX, MODEL_ERROR + sqrt(sd_x^2 + sd_y^2) + R sd_theta) from every obstacle, sd the
   belief's pose spread (the tracker's measured error, TRACKER_SPREAD, without a filter) and R the
   outline's largest radius; MODEL_ERROR is half of what one 4 cm push's prediction errs by in the MuJoCo
   world (about 1 cm, README), as the plan is re-made after every push. The push about to be made (the
   first of the plan, executed before the next look) keeps ERROR_PER_M per m of its length beyond
   FULL_PUSH more (an 8 cm push's prediction erred by 3-5 cm in the trials): its half-way and final
   outline keep m + ERROR_PER_M max(d - 4 cm, 0), so long pushes stay away from obstacles. Every push of a
   plan keeps ERROR_PER_TURN R |dtheta| more, dtheta the object's turn the push is predicted to make (with
   the prior's mean parameters in the search; the samples' mean turn in step 2): a push's prediction errs
   the more the more it turns the object (over the `gap` runs' pushes, the outline's error |position error|
   + R |heading error| fitted by least squares against R |dtheta|: 0.16 for the 4 cm pushes, 0.32 over all;
   before this rule the box turned in front of the gap's jambs, and its corners met them).
   The length's extra holds for the push about to be made only, since a later long push can still be made
   as several short ones; a turn's extra is the same however the turn is split, so it holds at every
   planned push, and a plan turns the object where there is room for it. Where the
   believed pose is already nearer than m (the object starts 1.5 cm from a wall), m is that clearance:
   no state may come nearer than the object is now. Every push's tip path, from where it descends
   DESCENT_BACK behind its start to its end, keeps TIP_MARGIN (a world-frame path: no belief in it).
2. When the object's outline, slid straight from the believed pose to the goal (heading turned evenly),
   keeps the margin, the thesis planner (`Planner`) picks the push, with every candidate whose tip path
   breaks TIP_MARGIN, or whose predicted outcome comes nearer than the margin plus its extra (or the
   sample's own start clearance) for more than OUTCOME_SLACK of the samples, rejected.
3. Otherwise a search: states are SE(2) poses of the object inside STATE_BOUNDS (where the scanner sees
   the whole object); a control is (a candidate contact and angle of `Planner`'s whole-outline set, every
   SEARCH_ANGLE_STRIDE-th, the distance after contact of PUSH_DISTANCES); one push moves the object by the
   batched push model's motion with the prior's mean parameters (computed once for every control,
   `_motions`); it is rejected when it breaks a margin of step 1 at its half-way or final pose or its tip
   path. The goal region: pose distance (4.3.2, modulo the symmetry) below GOAL_REGION (or half the
   distance left, when nearer), from where step 2 takes over. The default search ("best-first") is a
   weighted A* on a grid of poses (1 cm, 1 cm, 10 deg): a push costs 1, plus up to SOFT_WEIGHT more as its
   end comes nearer than SOFT_CLEARANCE to an obstacle (paths keep wide where there is room), and the
   heuristic is HEURISTIC_WEIGHT times the pose distance left over the longest push. "rrt" (`oc.RRT`,
   goal bias 0.05) and "kpiece" (`oc.KPIECE1`) run the same propagator and checks on OMPL's control
   layer, keeping the fewest-push solution found in `search_time`. SST and PDST, which the issue names,
   have no constructor in the OMPL 2.0 Python bindings installed here. Nothing found within `time_limit`
   (s): `NoPlan`, which the loop reports as the fault "no plan" and stops.
4. Reuse: the rest of the last solution is propagated again from the new believed pose; when every state
   stays valid and it still ends in the goal region, it is the plan (no search).

The loop executes the first push of the plan and plans again after the next look. The best-first search
is deterministic (the same pose, the same plan) unless it runs out of time; OMPL draws from its
process-wide generator (seeded once, `SEARCH_SEED`), so an OMPL search repeats exactly in a fresh
process (a demo), not across a campaign worker's sequence of trials.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from ompl import base as ob
from ompl import control as oc
from ompl import util as ou

from pushlab.geometry import Polygon, Pose, angle_difference, pose_distance
from pushlab.models import PushModel
from pushlab.obstacles import Layout
from pushlab.params import ParamPrior, PhysicalParams
from pushlab.planning.planner import EdgePush, NoPlan, Plan, Planner, edge_pushes_to_world
from pushlab.push import DESCENT_BACK

ou.setLogLevel(ou.LOG_WARN)
SEARCH_SEED = 20170601
ou.RNG.setSeed(SEARCH_SEED)

MARGIN_MAX = 0.015  # m
MODEL_ERROR = 0.005  # m
TRACKER_SPREAD = (0.015, math.radians(2.4))  # m, rad: the tracker's measured error (perception/tracker.py)
TIP_MARGIN = 0.005  # m: the tip's path clears obstacles by this (start noise 2 mm, and a little)
OUTCOME_SLACK = 0.1  # share of samples whose predicted outcome may break the margin
GOAL_REGION = 0.05  # pose distance (m, 4.3.2) at which the search hands over to the thesis planner
STATE_BOUNDS = ((-0.06, 0.32), (-0.19, 0.19))  # m, world x and y of the object's origin
PUSH_DISTANCES = (0.02, 0.04, 0.06, 0.08)  # m after contact
CORRIDOR_STEP = 0.01  # m between the straight slide's checked poses
PLANNERS = ("best-first", "rrt", "kpiece")
HEURISTIC_WEIGHT = 3.0
SEARCH_ANGLE_STRIDE = 2
ERROR_PER_M = 0.5  # m of model error per m of push beyond FULL_PUSH (8 cm pushes erred by 3-5 cm, measured)
FULL_PUSH = 0.04  # m after contact: the thesis's push, whose error MODEL_ERROR covers
ERROR_PER_TURN = 0.2  # m of model error per m of the outline's turn, R |dtheta| (module docstring, step 1)
SOFT_CLEARANCE = 0.04  # m: a state nearer than this costs up to SOFT_WEIGHT pushes more (linear)
SOFT_WEIGHT = 1.0
_OUT = 1e3  # m: where a rejected propagation lands (outside the bounds, so invalid)


@dataclass(frozen=True)
class ObstaclePlannerConfig:
    """search_time: s of (OMPL) search after which the shortest solution found is taken; time_limit: s after
    which "no plan" is declared (every search counts this process's CPU time, so a busy machine does not
    shorten it); planner: "best-first" | "rrt" | "kpiece" (module docstring, step 3);
    goal_region: pose distance (m) at which the search hands over to the thesis planner; margin_max (m)."""

    search_time: float = 0.5
    time_limit: float = 5.0
    planner: str = "best-first"
    goal_region: float = GOAL_REGION
    margin_max: float = MARGIN_MAX

    def __post_init__(self):
        if self.planner not in PLANNERS:
            from pushlab.errors import PushlabError

            raise PushlabError(f"unknown obstacle planner {self.planner!r}: allowed {', '.join(PLANNERS)}")


class ObstaclePlanner:
    """Plans pushes around the obstacles of `layout` (module docstring); the loop's planner interface."""

    def __init__(self, local: Planner, layout: Layout, config: ObstaclePlannerConfig | None = None):
        self.local = local
        self.shape: Polygon = local.shape
        self.layout = layout
        self.config = config or ObstaclePlannerConfig()
        self.model: PushModel = local.model
        self.prior: ParamPrior = local.prior
        self.tip_radius = local.config.tip_radius
        self.mean = self.prior.mean()
        self.reach = self.shape.max_radius()
        # Contacts and angles whose run-up clears the object: every SEARCH_ANGLE_STRIDE-th angle of the
        # thesis planner's whole-outline candidates (5 of its 10 by default; halves the search's branching).
        self.controls = list(local._all_edge_pushes)[::SEARCH_ANGLE_STRIDE]
        self.motions = self._motions()
        self.controls_distance = np.array([c.distance for c in self.controls])
        # Each control's margin beyond the plan's (step 1): its turn's share in every push of a plan, its
        # length's too when it is the push about to be made.
        self.extra_turn = self.push_error(np.zeros(len(self.motions)), self.motions[:, 2])
        self.extra = self.push_error(np.repeat(PUSH_DISTANCES, len(self.controls)), self.motions[:, 2])
        self.last_solution: list[int] = []  # the rest of the last search's controls
        self.last_margin = 0.0
        local.outcome_filter = self._outcomes_ok

    # -- the margin and the checks ---------------------------------------------------------------------
    def margin(self, pose: Pose, belief=None) -> float:
        """The outline's margin for this plan (m; module docstring, step 1)."""
        if belief is not None:
            sd = np.asarray(belief.pose_sd(), float)
            spread = math.hypot(sd[0], sd[1]) + self.reach * sd[2]
        else:
            spread = TRACKER_SPREAD[0] + self.reach * TRACKER_SPREAD[1]
        m = min(self.config.margin_max, MODEL_ERROR + spread)
        return float(min(m, self.clearance(pose.as_array())[0]))

    def push_error(self, distances, turns) -> np.ndarray:
        """The extra margins (m) of step 1 of pushes of these distances after contact (m) and predicted turns of
        the object (rad): ERROR_PER_M per m of distance beyond FULL_PUSH (the push about to be made; a zero
        distance for a later push) plus ERROR_PER_TURN times the outline's largest radius times the turn."""
        beyond = np.maximum(np.asarray(distances, float) - FULL_PUSH, 0.0)
        return ERROR_PER_M * beyond + ERROR_PER_TURN * self.reach * np.abs(np.asarray(turns, float))

    def clearance(self, poses) -> np.ndarray:
        """The outline's clearance (m) at poses (N, 3)."""
        return self.layout.outline_clearance(self.shape, np.asarray(poses, float).reshape(-1, 3))

    def tip_clear(self, starts, dirs, dists) -> np.ndarray:
        """Whether each tip path (descent point DESCENT_BACK behind the start to the end) clears TIP_MARGIN."""
        unit = np.stack([np.cos(dirs), np.sin(dirs)], axis=-1)
        descent = starts - DESCENT_BACK * unit
        end = starts + np.asarray(dists)[:, None] * unit
        return self.layout.path_clearance(descent, end, self.tip_radius) >= TIP_MARGIN

    def corridor_clear(self, pose: Pose, goal: Pose, margin: float) -> bool:
        """Whether the outline slid straight from `pose` to `goal` (heading turned evenly, modulo the
        symmetry) keeps `margin` everywhere."""
        p, g = pose.as_array(), goal.as_array()
        turn = float(angle_difference(g[2] - p[2], self.shape.symmetry_order))
        n = max(2, int(math.ceil(max(math.hypot(*(g[:2] - p[:2])), self.reach * abs(turn)) / CORRIDOR_STEP)) + 1)
        s = np.linspace(0.0, 1.0, n)[:, None]
        poses = np.concatenate([p[:2] + s * (g[:2] - p[:2]), p[2] + s * turn], axis=1)
        return bool(np.all(self.clearance(poses) >= margin - 1e-9))

    def _outcomes_ok(self, pose: Pose, cands, samples, finals: np.ndarray) -> np.ndarray:
        """The thesis planner's outcome filter (step 2): tip paths clear, predicted outcomes keep the margin."""
        starts, dirs, dists = edge_pushes_to_world(self.shape, pose, cands, self.tip_radius)
        tip = self.tip_clear(starts, dirs, dists)
        n_c, n_s = finals.shape[:2]
        turns = np.mean(finals[:, :, 2] - samples.poses[None, :, 2], axis=1)  # (C,) rad, the mean predicted turn
        extra = self.push_error([c.distance for c in cands], turns)
        need = np.minimum(self.last_margin + extra[:, None], self.clearance(samples.poses)[None])  # (C, S)
        ok = self.clearance(finals.reshape(-1, 3)).reshape(n_c, n_s) >= need - 1e-9
        return tip & (ok.mean(axis=1) >= 1.0 - OUTCOME_SLACK)

    # -- one push of the model -------------------------------------------------------------------------
    def _motions(self) -> np.ndarray:
        """Every control's motion of the object, in its own frame (K * D, 3): one batched rollout from the
        origin with the prior's mean parameters. The models are rigid-motion invariant (a push moves the
        object the same way relative to itself wherever it lies on the table), so a push from any pose
        moves the object by this motion composed onto that pose."""
        controls = [EdgePush(c.edge, c.place, c.angle, d) for d in PUSH_DISTANCES for c in self.controls]
        starts, dirs, dists = edge_pushes_to_world(self.shape, Pose(0.0, 0.0, 0.0), controls, self.tip_radius)
        n = len(controls)
        out = self.model.rollout(self.shape, np.zeros((n, 3)), starts, dirs, dists,
                                 PhysicalParams.tile(self.mean, n), self.tip_radius)
        return out.poses

    def edge_push(self, control: int) -> EdgePush:
        """Control `control` (an index over distance x candidate) as an EdgePush."""
        d, k = divmod(int(control), len(self.controls))
        c = self.controls[k]
        return EdgePush(c.edge, c.place, c.angle, PUSH_DISTANCES[d])

    def propagate(self, pose: np.ndarray, control: int, margin: float, first: bool = False) -> np.ndarray | None:
        """The object's pose (3,) after control `control` from `pose`, or None when the tip's path or the
        object half-way breaks the margins."""
        starts, dirs, dists = edge_pushes_to_world(self.shape, Pose.from_array(pose), [self.edge_push(control)],
                                                   self.tip_radius)
        if not self.tip_clear(starts, dirs, dists)[0]:
            return None
        dx, dy, dtheta = self.motions[int(control)]
        c, s = math.cos(pose[2]), math.sin(pose[2])
        final = np.array([pose[0] + c * dx - s * dy, pose[1] + s * dx + c * dy, pose[2] + dtheta])
        half = np.array([pose[0] + (c * dx - s * dy) / 2, pose[1] + (s * dx + c * dy) / 2, pose[2] + dtheta / 2])
        need = margin + (self.extra if first else self.extra_turn)[int(control)]
        if self.clearance(half)[0] < need - 1e-9 or self.clearance(final)[0] < need - 1e-9:
            return None
        return final

    def _path_of(self, pose: np.ndarray, controls, margin: float, goal: Pose) -> list | None:
        """The poses of `controls` run from `pose`, or None when a state breaks the margins or the bounds, or
        the last does not reach the goal region."""
        poses = [pose]
        for control in controls:
            nxt = self.propagate(poses[-1], control, margin, first=len(poses) == 1)
            if nxt is None or not self._valid(nxt, margin):
                return None
            poses.append(nxt)
        if pose_distance(poses[-1], goal.as_array(), self.shape.symmetry_order) > self.region(pose, goal):
            return None
        return poses

    def region(self, pose: np.ndarray, goal: Pose) -> float:
        """The search's goal region (pose distance, m): GOAL_REGION, or half the distance still to go when the
        object is already nearer (the thesis planner found no push there), so a plan always makes progress."""
        left = float(pose_distance(pose, goal.as_array(), self.shape.symmetry_order))
        return min(self.config.goal_region, 0.5 * left)

    def _valid(self, pose: np.ndarray, margin: float) -> bool:
        (x0, x1), (y0, y1) = STATE_BOUNDS
        if not (x0 <= pose[0] <= x1 and y0 <= pose[1] <= y1):
            return False
        return bool(self.clearance(pose)[0] >= margin - 1e-9)

    # -- the planner interface -------------------------------------------------------------------------
    def plan(self, pose: Pose, goal: Pose, belief=None) -> Plan:
        """The next push from the believed `pose` toward `goal` (module docstring); raises NoPlan."""
        margin = self.margin(pose, belief)
        self.last_margin = margin
        if self.corridor_clear(pose, goal, margin):
            try:
                plan = self.local.plan(pose, goal, belief)
                plan.path = [pose.as_array().tolist(), plan.predicted.as_array().tolist()]
                self.last_solution = []
                return plan
            except NoPlan:
                pass  # every straight-ahead push breaks a margin: search instead
        path = self._path_of(pose.as_array(), self.last_solution, margin, goal) if self.last_solution else None
        controls = self.last_solution
        if path is None:
            controls, path = self._search(pose, goal, margin)
        self.last_solution = controls[1:]
        edge_push = self.edge_push(controls[0])
        push = edge_push.to_world(self.shape, pose, self.tip_radius)
        cost = float(pose_distance(path[-1], goal.as_array(), self.shape.symmetry_order))
        return Plan(push, edge_push, cost, Pose.from_array(path[1]), candidates=len(self.controls),
                    path=[np.asarray(p).tolist() for p in path])

    def reset(self) -> None:
        """A new experiment: forget the last solution and the thesis planner's state."""
        self.local.reset()
        self.last_solution = []

    # -- the search ------------------------------------------------------------------------------------
    def _search(self, pose: Pose, goal: Pose, margin: float):
        """The shortest solution (controls, poses) found within the search time, else NoPlan."""
        t0 = time.process_time()
        best = None
        while True:
            left = self.config.time_limit - (time.process_time() - t0)
            if left <= 0.0 or (best is not None and time.process_time() - t0 >= self.config.search_time):
                break
            found = self._one_search(pose, goal, margin, left)
            if found is not None and (best is None or len(found[0]) < len(best[0])):
                best = found
            if self.config.planner == "best-first":  # deterministic: a second search finds the same
                break
        if best is None:
            raise NoPlan(f"no plan around the obstacles within {self.config.time_limit:g} s "
                         f"(margin {margin * 100:.1f} cm)")
        return best

    def _one_search(self, pose: Pose, goal: Pose, margin: float, time_left: float):
        if self.config.planner == "best-first":
            return self._best_first(pose, goal, margin, time_left)
        return self._ompl_search(pose, goal, margin, time_left)

    def _children(self, pose: np.ndarray, margin: float, first: bool, fresh=None):
        """Every control's resulting pose from `pose` (K * D, 3) and whether it is allowed (tip path, half-way
        and final outline, bounds): the propagator and validity check for all controls at once. `fresh(finals)`
        (bool (K * D,)), when given, marks the only poses worth checking (the others count as not allowed)."""
        m = self.motions
        c, s = math.cos(pose[2]), math.sin(pose[2])
        step = np.stack([c * m[:, 0] - s * m[:, 1], s * m[:, 0] + c * m[:, 1], m[:, 2]], axis=1)
        finals, halves = pose + step, pose + step / 2
        (x0, x1), (y0, y1) = STATE_BOUNDS
        ok = (finals[:, 0] >= x0) & (finals[:, 0] <= x1) & (finals[:, 1] >= y0) & (finals[:, 1] <= y1)
        if fresh is not None:
            ok &= fresh(finals)
        idx = np.flatnonzero(ok)
        d, k = np.divmod(idx, len(self.controls))  # control = distance index * K + candidate
        starts, dirs, dists = edge_pushes_to_world(self.shape, Pose.from_array(pose), self.controls, self.tip_radius)
        ok[idx] = self.tip_clear(starts[k], dirs[k], dists[k] - self.controls_distance[k] + np.take(PUSH_DISTANCES, d))
        need = margin + (self.extra if first else self.extra_turn) - 1e-9
        clear = np.full(len(finals), np.inf)
        idx = np.flatnonzero(ok)
        clear[idx] = self.clearance(finals[idx])
        ok[idx] = clear[idx] >= need[idx]
        idx = np.flatnonzero(ok)
        ok[idx] = self.clearance(halves[idx]) >= need[idx]
        return finals, ok, clear

    def _best_first(self, pose: Pose, goal: Pose, margin: float, time_left: float):
        """Weighted A* over push sequences: a push costs 1, the heuristic is HEURISTIC_WEIGHT times the pose
        distance to the goal over the longest push; poses on a grid (1 cm, 1 cm, 10 deg modulo the symmetry)
        are expanded once. (controls, poses) of the first sequence into the goal region, or None."""
        import heapq

        t0 = time.process_time()
        order, target = self.shape.symmetry_order, goal.as_array()
        period = 2 * math.pi / order if order < 1000 else 2 * math.pi

        cell = np.array([0.01, 0.01, math.radians(10.0)])

        def keys(poses):
            wrapped = np.column_stack([poses[:, :2], poses[:, 2] % period])
            return [tuple(k) for k in np.round(wrapped / cell).astype(int).tolist()]

        def h(poses):
            return HEURISTIC_WEIGHT * pose_distance(poses, target, order) / PUSH_DISTANCES[-1]

        root = pose.as_array()
        region = self.region(root, goal)
        nodes = [(root, -1, -1)]  # pose, parent index, control
        heap = [(float(h(root)), 0, 0)]
        seen = set(keys(root[None]))
        while heap and time.process_time() - t0 < time_left:
            _, depth, i = heapq.heappop(heap)
            here = nodes[i][0]
            if pose_distance(here, target, order) <= region:
                controls, poses = [], []
                while i > 0:
                    controls.append(nodes[i][2])
                    poses.append(nodes[i][0])
                    i = nodes[i][1]
                return controls[::-1], [root] + poses[::-1]
            # Poses in a cell already reached are not checked (they would be skipped below).
            finals, ok, clear = self._children(here, margin, i == 0,
                                               lambda f: np.array([k not in seen for k in keys(f)], bool))
            idx = np.flatnonzero(ok)
            step = 1.0 + SOFT_WEIGHT * np.clip(1.0 - clear[idx] / SOFT_CLEARANCE, 0.0, 1.0)
            for k, kk, hk, sk in zip(idx.tolist(), keys(finals[idx]), h(finals[idx]).tolist(), step.tolist(),
                                     strict=True):
                if kk in seen:
                    continue
                seen.add(kk)
                nodes.append((finals[k], i, k))
                heapq.heappush(heap, (depth + sk + hk, depth + sk, len(nodes) - 1))
        return None

    def _ompl_search(self, pose: Pose, goal: Pose, margin: float, time_left: float):
        root = pose.as_array()
        space = ob.SE2StateSpace()
        bounds = ob.RealVectorBounds(2)
        (x0, x1), (y0, y1) = STATE_BOUNDS
        bounds.setLow(0, x0)
        bounds.setHigh(0, x1)
        bounds.setLow(1, y0)
        bounds.setHigh(1, y1)
        space.setBounds(bounds)
        cspace = oc.RealVectorControlSpace(space, 1)
        cb = ob.RealVectorBounds(1)
        cb.setLow(0, 0.0)
        cb.setHigh(0, len(self.motions) - 1e-6)
        cspace.setBounds(cb)
        setup = oc.SimpleSetup(cspace)
        info = setup.getSpaceInformation()

        def valid(state) -> bool:
            return self._valid(np.array([state.getX(), state.getY(), state.getYaw()]), margin)

        def propagate(start, control, duration, result) -> None:
            here = np.array([start.getX(), start.getY(), start.getYaw()])
            nxt = self.propagate(here, int(control[0]), margin, first=bool(np.allclose(here, root)))
            if nxt is None:
                result.setX(_OUT)
                result.setY(_OUT)
                result.setYaw(0.0)
                return
            result.setX(float(nxt[0]))
            result.setY(float(nxt[1]))
            result.setYaw(float(math.remainder(nxt[2], 2 * math.pi)))

        setup.setStateValidityChecker(valid)
        setup.setStatePropagator(propagate)
        info.setPropagationStepSize(1.0)
        info.setMinMaxControlDuration(1, 1)
        target, order, region = goal.as_array(), self.shape.symmetry_order, self.region(pose.as_array(), goal)

        class Region(ob.GoalRegion):
            def __init__(self, si):
                super().__init__(si)
                self.setThreshold(region)

            def distanceGoal(self, state) -> float:
                return float(pose_distance(np.array([state.getX(), state.getY(), state.getYaw()]), target, order))

        start = space.allocState()
        start.setX(pose.x)
        start.setY(pose.y)
        start.setYaw(math.remainder(pose.theta, 2 * math.pi))
        setup.setStartState(start)
        setup.setGoal(Region(info))
        planner = oc.RRT(info) if self.config.planner == "rrt" else oc.KPIECE1(info)
        if self.config.planner == "rrt":
            planner.setGoalBias(0.05)
        setup.setPlanner(planner)
        t0 = time.process_time()
        setup.solve(ob.PlannerTerminationCondition(lambda: time.process_time() - t0 >= time_left))
        if not setup.haveExactSolutionPath():
            return None
        path = setup.getSolutionPath()
        controls = [int(path.getControl(i)[0]) for i in range(path.getControlCount())]
        poses = [np.array([pose.x, pose.y, pose.theta])]
        for control in controls:  # the poses again, in the object's own heading (not wrapped)
            poses.append(self.propagate(poses[-1], control, margin, first=len(poses) == 1))
            if poses[-1] is None:
                return None
        return controls, poses
