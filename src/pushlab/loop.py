"""The perceive-plan-act loop (Alg 3.1 with 3.4's reuse), its termination rules, and a model world.

Termination (4.1.2): machine termination when the perceived distance to the
goal is below `tolerance` (0.03); a stop after `max_pushes` (15); manual
termination when the world reports a fault (unwanted contact, no motion plan).
Distances to the goal compare headings modulo the object's rotational symmetry
(`Polygon.symmetry_order`, recorded as `ExperimentRecord.symmetry_order`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from typing import Protocol

import numpy as np

from pushlab.geometry import Polygon, Pose, pose_distance
from pushlab.models import PushModel, get_model, predict
from pushlab.models.base import check_start_outside
from pushlab.params import ParamPrior, PhysicalParams
from pushlab.planner import Plan
from pushlab.push import DEFAULT_TIP_RADIUS, Push

GOAL = Pose(0.20, 0.0, 0.0)  # 4.1.2: 20 cm along x, no rotation
GOAL_TOLERANCE = 0.03
MAX_PUSHES = 15


class World(Protocol):
    """What the loop needs of a world: perceive, act, and (for evaluation only) the truth."""

    shape: Polygon

    def observe(self) -> Pose: ...

    def execute(self, push: Push) -> str | None:
        """Run one push; a fault text (unwanted contact, no motion plan) or None."""
        ...

    def true_pose(self) -> Pose: ...


class PushPlanner(Protocol):
    def plan(self, pose: Pose, goal: Pose) -> Plan: ...

    def reset(self) -> None: ...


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

    def to_dict(self) -> dict:
        return asdict(self)


def _pose_list(p: Pose) -> list:
    return [float(p.x), float(p.y), float(p.theta)]


def run_experiment(world: World, planner: PushPlanner, goal: Pose = GOAL, *, mean_params: PhysicalParams,
                   state_model: PushModel | None = None, max_pushes: int = MAX_PUSHES,
                   tolerance: float = GOAL_TOLERANCE, tip_radius: float = DEFAULT_TIP_RADIUS,
                   on_push: Callable[[int, PushRecord], None] | None = None) -> ExperimentRecord:
    """Push until the perceived pose is within `tolerance` of the goal, a fault, or `max_pushes`.

    `states` of each record are the modes of the chosen push predicted with `mean_params`.
    A push that ends in a fault is recorded with its fault and is the last one.
    """
    state_model = state_model or get_model("thesis")
    planner.reset()
    start_true = world.true_pose()
    q = world.observe()
    records: list[PushRecord] = []
    fault = None
    order = world.shape.symmetry_order
    while pose_distance(q, goal, order) >= tolerance and len(records) < max_pushes:
        true_before = world.true_pose()
        plan = planner.plan(q, goal)
        _, states = predict(state_model, world.shape, q, plan.push, mean_params, tip_radius)
        fault = world.execute(plan.push)
        perceived = world.observe() if fault is None else q
        record = PushRecord(_pose_list(q), _pose_list(true_before), plan.push.to_dict(), _pose_list(plan.predicted),
                            _pose_list(perceived), _pose_list(world.true_pose()), states, plan.expected_cost, fault)
        records.append(record)
        if on_push is not None:
            on_push(len(records), record)
        if fault is not None:
            break
        q = perceived
    final_true = world.true_pose()
    return ExperimentRecord(
        reached=fault is None and bool(pose_distance(q, goal, order) < tolerance),
        fault=fault,
        final_true_distance=float(pose_distance(final_true, goal, order)),
        final_perceived_distance=float(pose_distance(q, goal, order)),
        start_true=_pose_list(start_true),
        goal=_pose_list(goal),
        pushes=records,
        symmetry_order=order,
    )


class ModelWorld:
    """A world whose truth is a push model with hidden true parameters, for tests and quick demos.

    Observations add Gaussian noise (sigma_xy m, sigma_theta rad) to the true pose.
    """

    def __init__(self, shape: Polygon, start: Pose, true_params: PhysicalParams, rng: np.random.Generator,
                 model: PushModel | None = None, sigma_xy: float = 0.0, sigma_theta: float = 0.0,
                 tip_radius: float = DEFAULT_TIP_RADIUS):
        self.shape = shape
        self._pose = start
        self.true_params = true_params
        self.rng = rng
        self.model = model or get_model("thesis")
        self.sigma_xy, self.sigma_theta = sigma_xy, sigma_theta
        self.tip_radius = tip_radius

    @classmethod
    def sample(cls, shape: Polygon, prior: ParamPrior, rng: np.random.Generator, **kwargs) -> ModelWorld:
        """A world with true parameters drawn from the prior and the start of 4.1.1 (x +-1 cm, y +-2 cm)."""
        params = prior.sample(rng, 1).take(0)
        start = Pose(rng.uniform(-0.01, 0.01), rng.uniform(-0.02, 0.02), 0.0)
        return cls(shape, start, params, rng, **kwargs)

    def observe(self) -> Pose:
        noise = self.rng.normal(0.0, 1.0, 3) * [self.sigma_xy, self.sigma_xy, self.sigma_theta]
        return Pose.from_array(self._pose.as_array() + noise)

    def execute(self, push: Push) -> str | None:
        # A push planned on a noisy pose may start overlapping the true box: back it off along
        # the push, as the tip would first touch the box there.
        try:
            check_start_outside(self.shape, self._pose, push, self.tip_radius)
        except ValueError:
            push = self._backed_off(push)
        out = predict(self.model, self.shape, self._pose, push, self.true_params, self.tip_radius)
        self._pose = out[0]
        return None

    def _backed_off(self, push: Push) -> Push:
        start = np.asarray(push.start, float)
        for back in np.arange(0.005, 0.5, 0.005):
            moved = start - back * push.unit
            local = self._pose.to_object(moved)
            if float(self.shape.signed_distance(local)) >= self.tip_radius:
                return Push((float(moved[0]), float(moved[1])), push.direction, push.distance + float(back))
        raise RuntimeError("could not back the push out of the object")

    def true_pose(self) -> Pose:
        return self._pose
