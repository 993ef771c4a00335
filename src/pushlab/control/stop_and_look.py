"""The stop-and-look perceive-plan-act loop (Alg 3.1 with 3.4's reuse) and its termination rules.

Termination (4.1.2): machine termination when the perceived distance to the
goal is below `tolerance` (0.03); a stop after `max_pushes` (15); manual
termination when the world reports a fault (unwanted contact, no motion plan), and "no plan" when the
planner finds no acceptable push (`pushlab.planning.planner.NoPlan`; among obstacles, none within its
time limit). A world with obstacles reports every contact with one (`obstacle_contacts()`); the record
counts them (`obstacle_contacts`) and keeps each (`contacts`: time, bodies, peak force).
Distances to the goal compare headings modulo the object's rotational symmetry
(`Polygon.symmetry_order`, recorded as `ExperimentRecord.symmetry_order`).

With an estimator (`pushlab.estimation.ParticleFilter`) the loop keeps a belief:
it starts from the first scan, and after each push runs the filter's motion update
with the commanded push and its measurement update with the one new scan. The
planner plans from the posterior mean (and, with method "belief", on posterior
samples), and machine termination is by the posterior: the loop stops when
P(pose distance to the goal < tolerance) >= the filter's `stop_probability`
(0.85 by default); the rule is written into the record (`termination_rule`).
"""

from __future__ import annotations

import math
import numbers
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from typing import Protocol, runtime_checkable

from pushlab.errors import PushlabError
from pushlab.estimation import ParticleFilter
from pushlab.geometry import Polygon, Pose, pose_distance
from pushlab.limits import MAX_EPISODE_PUSHES, check_count
from pushlab.models import PushModel, get_model, predict
from pushlab.params import PhysicalParams
from pushlab.planning.planner import NoPlan, Plan
from pushlab.push import DEFAULT_TIP_RADIUS, Push

GOAL = Pose(0.20, 0.0, 0.0)  # 4.1.2: 20 cm along x, no rotation
GOAL_TOLERANCE = 0.03
MAX_PUSHES = 15
MAX_GOAL_DISTANCE = 2.0  # m from the start: beyond any table the loop's pushes (<= 10 cm each) work on
OBJECT_LOST = "object lost"  # the fault when perception no longer sees the object (knocked out of view)


@runtime_checkable
class World(Protocol):
    """What the loop needs of a world: perceive, act, and (for evaluation only) the truth.

    `pushlab.world.World` (MuJoCo) and `pushlab.world.ModelWorld` are two; a real robot with its
    tracker is another (docs: "Your own robot and tracker"). A world may also have
    `object_lost() -> bool`: when it says True after an observation the loop stops with the fault
    "object lost".
    """

    shape: Polygon  # the object's outline, object frame (m), counter-clockwise

    def observe(self) -> Pose:
        """The perceived pose of the object frame in the world frame (m, m, rad)."""
        ...

    def execute(self, push: Push) -> str | None:
        """Run one push (world frame, m, rad) and let the object come to rest; a one-line fault text
        (unwanted contact, no motion plan, ...) that stops the loop, or None."""
        ...

    def true_pose(self) -> Pose:
        """The true pose (world frame, m, m, rad), for evaluation only; a robot without ground truth may
        return its best estimate."""
        ...


@runtime_checkable
class PushPlanner(Protocol):
    """What the loop needs of a planner (`pushlab.planning.Planner`, `BaselinePlanner`)."""

    def plan(self, pose: Pose, goal: Pose, belief=None) -> Plan:
        """The next push from the estimated pose towards the goal (world frame, m, rad); `belief` is the
        loop's estimator (a `ParticleFilter`) or None."""
        ...

    def reset(self) -> None:
        """Forget anything kept between pushes (called when an experiment starts)."""
        ...


@dataclass
class PushRecord:
    """One push of an experiment; poses are [x, y, theta_rad] lists, world frame."""

    before: list
    true_before: list
    push: dict
    predicted: list
    perceived: list
    true: list
    states: list
    expected_cost: float
    fault: str | None = None
    belief: dict | None = None  # the posterior after the push (ParticleFilter.summary), None without a filter
    plan_s: float = 0.0  # s the planner took for this push (wall clock)
    path: list | None = None  # the planned object poses from `before` on, when the planner plans ahead
    plan_cpu_s: float = 0.0  # s of this process's CPU time the planner took (one core: the loop is single-threaded)


@dataclass
class ExperimentRecord:
    reached: bool
    fault: str | None
    final_true_distance: float
    final_perceived_distance: float
    start_true: list
    goal: list
    pushes: list[PushRecord] = field(default_factory=list)
    symmetry_order: int = 1  # the object's n-fold rotational symmetry: goal distances compare angles modulo it
    termination_rule: str = ""
    estimator: str = "none"
    obstacle_contacts: int = 0  # contact events of the object or the pusher with an obstacle
    contacts: list = field(default_factory=list)  # each: obstacle, body, start_time, end_time (s), peak_force (N)
    sim_time_s: float | None = None  # simulated s from the start to the end, laser sweeps included (None: untimed)
    controller: str = "stop-and-look"  # or "mpc": pushed without stopping (pushes then empty)
    final_true: list | None = None  # the final true and perceived poses of a run without pushes (else None: the
    final_perceived: list | None = None  # last push's)

    def to_dict(self) -> dict:
        return asdict(self)


TIMINGS = ("plan_s", "plan_cpu_s")  # a push's planning times: the machine's, not the experiment's numbers


def without_timings(record: dict) -> dict:
    """An experiment record (`ExperimentRecord.to_dict`) without its pushes' TIMINGS: what the same seed repeats."""
    return {**record, "pushes": [{k: v for k, v in p.items() if k not in TIMINGS} for p in record["pushes"]]}


def pose_list(p: Pose) -> list:
    """A pose as the records keep it: [x m, y m, theta rad] (world frame)."""
    return [float(p.x), float(p.y), float(p.theta)]


def termination_rule(tolerance: float, estimator: ParticleFilter | None) -> str:
    """Machine termination, in words: by the latest scan, or by the posterior."""
    if estimator is None:
        return f"perceived distance < {tolerance}"
    return f"posterior P(distance < {tolerance}) >= {estimator.config.stop_probability}"


def _arrived(q: Pose, goal: Pose, tolerance: float, estimator: ParticleFilter | None, order: int = 1) -> bool:
    if estimator is None:
        return bool(pose_distance(q, goal, order) < tolerance)
    return estimator.probability_within(goal, tolerance) >= estimator.config.stop_probability


def _check_experiment(goal, mean_params, max_pushes, tolerance) -> None:
    """Refuse (PushlabError, TypeError naming the argument) what run_experiment cannot run as asked."""
    if not isinstance(goal, Pose):
        raise TypeError(f"goal must be a Pose, got {type(goal).__name__}")
    if not isinstance(mean_params, PhysicalParams):
        raise TypeError(f"mean_params must be a PhysicalParams (e.g. prior.mean()), got {type(mean_params).__name__}")
    check_count(max_pushes, "max_pushes", 1, MAX_EPISODE_PUSHES)
    check_tolerance(tolerance)


def check_tolerance(tolerance) -> float:
    """The goal tolerance as a float; refuses (PushlabError) anything but a finite number > 0."""
    if isinstance(tolerance, bool) or not isinstance(tolerance, numbers.Real) or not 0 < tolerance < math.inf:
        raise PushlabError(f"tolerance must be a finite distance > 0, got {tolerance!r}")
    return float(tolerance)


def run_experiment(world: World, planner: PushPlanner, goal: Pose = GOAL, *, mean_params: PhysicalParams,
                   state_model: PushModel | None = None, max_pushes: int = MAX_PUSHES,
                   tolerance: float = GOAL_TOLERANCE, tip_radius: float = DEFAULT_TIP_RADIUS,
                   on_push: Callable[[int, PushRecord], None] | None = None,
                   estimator: ParticleFilter | None = None) -> ExperimentRecord:
    """Push until the robot's estimate is within `tolerance` of the goal, a fault, or `max_pushes`.

    Without `estimator` the estimate is the latest scan (the thesis's loop); with one it is the
    posterior (see the module docstring). `states` of each record are the modes of the chosen push
    predicted with `mean_params` from the estimate. A push that ends in a fault is recorded with its
    fault and is the last one. `final_perceived_distance` is the distance of the robot's final
    estimate (the scan, or the posterior mean) to the goal.
    """
    _check_experiment(goal, mean_params, max_pushes, tolerance)
    state_model = state_model or get_model("thesis")
    planner.reset()
    start_true = world.true_pose()
    away = math.hypot(goal.x - start_true.x, goal.y - start_true.y)
    if away > MAX_GOAL_DISTANCE:
        raise PushlabError(f"goal ({goal.x:g}, {goal.y:g}) m is {away:g} m from the object: at most "
                           f"{MAX_GOAL_DISTANCE:g} m allowed")
    q = world.observe()
    if estimator is not None:
        estimator.initialize(q)
        q = estimator.mean_pose()
    records: list[PushRecord] = []
    fault = None
    order = world.shape.symmetry_order
    while not _arrived(q, goal, tolerance, estimator, order) and len(records) < max_pushes:
        true_before = world.true_pose()
        t_plan, cpu_plan = time.perf_counter(), time.process_time()
        try:
            plan = planner.plan(q, goal, estimator)
        except NoPlan as exc:
            fault = f"no plan: {exc}"
            break
        t_plan, cpu_plan = time.perf_counter() - t_plan, time.process_time() - cpu_plan
        _, states = predict(state_model, world.shape, q, plan.push, mean_params, tip_radius)
        fault = world.execute(plan.push)
        perceived = world.observe() if fault is None else q
        if fault is None and getattr(world, "object_lost", bool)():  # worlds that can lose the object say so
            fault, perceived = OBJECT_LOST, q
        belief = None
        if estimator is not None and fault is None:
            estimator.predict(plan.push)
            estimator.update(perceived)
            belief = estimator.summary()
        record = PushRecord(pose_list(q), pose_list(true_before), plan.push.to_dict(), pose_list(plan.predicted),
                            pose_list(perceived), pose_list(world.true_pose()), states, plan.expected_cost, fault,
                            belief, t_plan, plan.path, cpu_plan)
        records.append(record)
        if on_push is not None:
            on_push(len(records), record)
        if fault is not None:
            break
        q = perceived if estimator is None else estimator.mean_pose()
    final_true = world.true_pose()
    contacts = getattr(world, "obstacle_contacts", list)()  # worlds with obstacles record every contact
    return ExperimentRecord(
        reached=fault is None and _arrived(q, goal, tolerance, estimator, order),
        fault=fault,
        final_true_distance=float(pose_distance(final_true, goal, order)),
        final_perceived_distance=float(pose_distance(q, goal, order)),
        start_true=pose_list(start_true),
        goal=pose_list(goal),
        pushes=records,
        symmetry_order=order,
        termination_rule=termination_rule(tolerance, estimator),
        estimator="none" if estimator is None else "filter",
        obstacle_contacts=len(contacts),
        contacts=contacts,
        sim_time_s=getattr(world, "simulated_time", lambda: None)(),  # worlds that keep time say so
    )
