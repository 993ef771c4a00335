"""The push planner of thesis 3.2 (Alg 3.2-3.4) and the baseline method of 4.1.4.

Candidates (Alg 3.3, as 4.1.4 describes): the ray from the object's centre
pointing away from the goal leaves the object through the far edge; contact
points are evenly spread over the middle 80% of that edge, directions evenly
spread within +-36 degrees of its inward normal, distances from a list. The
last best push (Alg 3.4) is kept in the object frame (edge, place along it,
angle to the normal, distance) and joins the candidates; the first push has none.
Each candidate is simulated with every parameter sample in one batched call, and
the one with the lowest expected cost wins.

Beyond the thesis, for any outline and goals that turn the object:
- edges "all": contact points spread evenly by arc length over the whole outline
  (4 x num_locations of them), each with the same directions; a candidate is kept
  when its whole run-up, from where the pushers descend (DESCENT_BACK behind the
  start), clears the object by REACH_MARGIN more than the tip radius (room for the
  tracker's error) until it touches at the planned contact (within REACH_SLACK of
  travel), not on another part of a non-convex outline.
- look-ahead "two": the num_lookahead best first pushes are each followed by every
  candidate second push laid out on their mean predicted pose and simulated from each
  of the first lookahead_samples samples' own predicted pose with the same sample (one
  batched call); a first push is scored by its best two-push expected cost, or by its
  own when that alone already ends within LOOKAHEAD_DONE of the goal.
- edges "auto" (the default): when the goal needs turning (its heading differs from
  the start's by more than TURN_THRESHOLD modulo the object's symmetry), edges "all",
  otherwise the thesis's far edge, so Chapter 4's task (no turn) plans as the thesis
  does (decided at the first plan of an experiment). Look-ahead is greedy by default: on
  the turn task (12 shapes x 5 trials, MuJoCo) two pushes ahead did not pay (80 % of
  trials truly within 0.03 in 8.0 pushes against greedy's 82 % in 7.4, at 1.3-2.3 x
  the planning time; README), so "two" is there to ask for.
- an outline of more than PLAN_MAX_VERTICES vertices is planned on its simplification to
  within PLAN_OUTLINE_TOLERANCE (butter 636 -> 44 edges: the kernels loop over edges).
- costs compare headings modulo the object's rotational symmetry.

Methods: "sampling" draws the parameter samples from the prior and simulates them from the given
pose (thesis 3.2.3); "mean" uses the prior's mean alone; "belief" draws pose, parameters and the
pusher's calibration offset jointly from a posterior (`pushlab.estimation.ParticleFilter`): the
candidates are laid out on the posterior mean pose and each sample pushes its own object, displaced
by its own offset.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from pushlab.errors import PushlabError
from pushlab.estimation import BeliefSamples, run_up_starts
from pushlab.geometry import Polygon, Pose, angle_difference, wrap_angle
from pushlab.limits import MAX_CANDIDATES, MAX_SAMPLES, check_count, check_rng
from pushlab.models import MODEL_NAMES, PushModel, get_model
from pushlab.models.base import expand
from pushlab.models.contact import first_contact_distance
from pushlab.params import ParamPrior, PhysicalParams
from pushlab.planning.costs import get_cost
from pushlab.push import APPROACH_CLEARANCE, DEFAULT_TIP_RADIUS, DESCENT_BACK, Push

METHODS = ("sampling", "mean", "belief")
EDGE_RULES = ("auto", "far", "all")
LOOKAHEADS = ("greedy", "two")
TURN_THRESHOLD = math.radians(10.0)  # rad: a goal this far from the start's heading needs turning
LOOKAHEAD_DONE = 0.03  # a first push expected to end this close (the loop's tolerance) needs no second
PLAN_MAX_VERTICES = 40
PLAN_OUTLINE_TOLERANCE = 0.0005  # m
REACH_SLACK = 0.002  # m: a candidate's tip may first touch this much before its planned contact
REACH_MARGIN = 0.005  # m: the run-up clears the object by this much beyond the tip radius


@dataclass(frozen=True)
class EdgePush:
    """A push in the object frame: edge index, place along it (0..1), angle to the inward normal (rad), m."""

    edge: int
    place: float
    angle: float
    distance: float

    def to_world(self, shape: Polygon, pose: Pose, tip_radius: float) -> Push:
        starts, dirs, dists = edge_pushes_to_world(shape, pose, [self], tip_radius)
        return Push((float(starts[0, 0]), float(starts[0, 1])), float(dirs[0]), float(dists[0]))


def edge_pushes_to_world(shape: Polygon, pose: Pose, pushes: list[EdgePush], tip_radius: float):
    """The thesis's planned pushes as tip motions, all at once: starts (N, 2) world m, directions (N,)
    rad, distances (N,) m; each starts r + 1 cm back from its contact point and pushes its distance
    after contact (`Push.planned`)."""
    edges = np.array([p.edge for p in pushes])
    places = np.array([p.place for p in pushes])[:, None]
    a, b = shape.edge_starts[edges], shape.edge_ends[edges]
    contacts = pose.to_world(a + places * (b - a))
    n = shape.normals[edges]
    dirs = np.arctan2(-n[:, 1], -n[:, 0]) + pose.theta + np.array([p.angle for p in pushes])
    starts = contacts - (tip_radius + APPROACH_CLEARANCE) * np.stack([np.cos(dirs), np.sin(dirs)], axis=1)
    return starts, dirs, np.array([p.distance for p in pushes]) + APPROACH_CLEARANCE


@dataclass
class PlannerConfig:
    """Settings of the planner; defaults are those of thesis 4.1.3. Beyond it (module docstring): edges
    "auto" | "far" | "all" (candidate contacts), lookahead "greedy" | "two" (two-push sequences over
    the num_lookahead best first pushes, lookahead_samples samples each)."""

    num_locations: int = 10
    num_angles: int = 10
    max_angle_deg: float = 36.0
    push_distances: tuple[float, ...] = (0.04,)
    samples: int = 100
    method: str = "sampling"
    cost: str = "distance"
    model: str = "thesis"
    tip_radius: float = DEFAULT_TIP_RADIUS
    reuse_last: bool = True
    edges: str = "auto"
    lookahead: str = "greedy"
    num_lookahead: int = 12
    lookahead_samples: int = 10

    def __post_init__(self):
        if self.method not in METHODS:
            raise PushlabError(f"unknown method {self.method!r}: allowed {', '.join(METHODS)}")
        if self.edges not in EDGE_RULES:
            raise PushlabError(f"unknown candidate edges {self.edges!r}: allowed {', '.join(EDGE_RULES)}")
        if self.lookahead not in LOOKAHEADS:
            raise PushlabError(f"unknown look-ahead {self.lookahead!r}: allowed {', '.join(LOOKAHEADS)}")
        if self.model not in MODEL_NAMES:
            raise PushlabError(f"unknown model {self.model!r}: allowed {', '.join(MODEL_NAMES)}")
        get_cost(self.cost)
        for name, high in (("num_locations", MAX_CANDIDATES), ("num_angles", MAX_CANDIDATES),
                           ("num_lookahead", MAX_CANDIDATES), ("samples", MAX_SAMPLES),
                           ("lookahead_samples", MAX_SAMPLES)):
            check_count(getattr(self, name), f"PlannerConfig.{name}", 1, high)
        if not self.push_distances or any(d <= 0 for d in self.push_distances):
            raise PushlabError(f"push distances must be positive (m), got {list(self.push_distances)}")


@dataclass
class Plan:
    """The chosen push, its expected cost, and the predicted pose (mean over the samples, 4.2)."""

    push: Push
    edge_push: EdgePush
    expected_cost: float
    predicted: Pose
    candidates: int = 0
    costs: np.ndarray = field(default=None, repr=False)


def far_edge(shape: Polygon, pose: Pose, goal: Pose) -> int:
    """The edge the ray from the object's centre, pointing away from the goal, leaves by (object frame)."""
    away = np.array([pose.x - goal.x, pose.y - goal.y])
    if np.hypot(*away) < 1e-12:
        away = -np.array([math.cos(pose.theta), math.sin(pose.theta)])
    local = away @ pose.rotation()
    return shape.ray_exit(shape.centroid, local)[1]


def mean_pose(poses: np.ndarray) -> np.ndarray:
    """Mean of poses (N, 3), angles averaged on the circle."""
    theta = np.arctan2(np.mean(np.sin(poses[:, 2])), np.mean(np.cos(poses[:, 2])))
    return np.array([poses[:, 0].mean(), poses[:, 1].mean(), theta])


class Planner:
    """Picks the push with the lowest expected cost over parameter samples (Alg 3.2 with 3.4's reuse)."""

    def __init__(self, shape: Polygon, prior: ParamPrior, config: PlannerConfig | None = None,
                 rng: np.random.Generator | None = None, model: PushModel | None = None,
                 candidate_filter: Callable[[Pose, Push], bool] | None = None):
        """`candidate_filter(pose, push)` may reject candidates (for example arm motions that would touch
        the box elsewhere, 5.1.3); the last best push is always kept as a fallback. A densely sampled
        outline is planned on its simplification (module docstring)."""
        self.shape = shape.simplified(PLAN_OUTLINE_TOLERANCE) if len(shape) > PLAN_MAX_VERTICES else shape
        self.prior = prior
        self.config = config or PlannerConfig()
        self.rng = check_rng(rng) if rng is not None else np.random.default_rng(0)
        self.model = model or get_model(self.config.model)
        self.cost = get_cost(self.config.cost)
        self.candidate_filter = candidate_filter
        self.last_best: EdgePush | None = None
        self.turning: bool | None = None  # the "auto" edge rule's decision for this experiment
        self._edge_pushes: dict[int, list[EdgePush]] = {}  # each edge's far-edge candidates, made once

    def parameter_samples(self) -> PhysicalParams:
        """The prior's samples ("sampling") or its mean ("mean")."""
        if self.config.method == "mean":
            return self.prior.mean().as_arrays(1)
        return self.prior.sample(self.rng, self.config.samples)

    def samples_for(self, pose: Pose, belief) -> BeliefSamples:
        """What each candidate is simulated with: the posterior's joint draws (method "belief", `belief`
        a ParticleFilter), else the prior's parameters at `pose` with no offset."""
        if self.config.method == "belief":
            if belief is None:
                raise PushlabError("method 'belief' plans on a posterior: run the loop with the particle filter")
            return belief.sample(self.config.samples, self.rng)
        params = self.parameter_samples()
        n = len(params)
        return BeliefSamples(np.tile(pose.as_array(), (n, 1)), params, np.zeros((n, 2)))

    def _needs_turning(self, pose: Pose, goal: Pose) -> bool:
        """The "auto" edge rule's test, made at the experiment's first plan: does the goal turn the object?"""
        if self.turning is None:
            turn = angle_difference(goal.theta - pose.theta, self.shape.symmetry_order)
            self.turning = bool(abs(turn) > TURN_THRESHOLD)
        return self.turning

    def edge_rule(self, pose: Pose, goal: Pose) -> str:
        """"far" or "all" for this plan (the "auto" rule: all edges when the goal needs turning)."""
        if self.config.edges != "auto":
            return self.config.edges
        return "all" if self._needs_turning(pose, goal) else "far"

    def looks_ahead(self) -> bool:
        """Whether to score first pushes by two-push sequences (lookahead "two", module docstring)."""
        return self.config.lookahead == "two"

    def _angles(self) -> np.ndarray:
        cfg = self.config
        limit = math.radians(cfg.max_angle_deg)
        return np.linspace(-limit, limit, cfg.num_angles) if cfg.num_angles > 1 else np.array([0.0])

    def _far_edge_pushes(self, pose: Pose, goal: Pose) -> list[EdgePush]:
        """The thesis's candidates (4.1.3) on the edge far from the goal: num_locations places x num_angles
        angles x the push distances (object frame, so made once per edge)."""
        cfg = self.config
        edge = far_edge(self.shape, pose, goal)
        if edge not in self._edge_pushes:
            places = np.linspace(0.1, 0.9, cfg.num_locations) if cfg.num_locations > 1 else np.array([0.5])
            angles = self._angles()
            self._edge_pushes[edge] = [EdgePush(edge, float(p), float(a), float(d)) for d in cfg.push_distances
                                       for p in places for a in angles]
        return list(self._edge_pushes[edge])

    @cached_property
    def _all_edge_pushes(self) -> list[EdgePush]:
        """Candidates over the whole outline (object frame, so computed once): 4 x num_locations contact
        points evenly by arc length, every direction and distance; kept when the run-up from DESCENT_BACK
        behind the start, with the tip grown by REACH_MARGIN, first touches the object at the planned contact
        (within REACH_SLACK of travel)."""
        cfg, shape, r = self.config, self.shape, self.config.tip_radius
        cum = np.concatenate([[0.0], np.cumsum(shape.edge_lengths)])
        k = 4 * cfg.num_locations
        arc = (np.arange(k) + 0.5) * cum[-1] / k
        edges = np.minimum(np.searchsorted(cum, arc, side="right") - 1, len(shape) - 1)
        places = (arc - cum[edges]) / shape.edge_lengths[edges]
        angles = self._angles()
        out = [EdgePush(int(e), float(p), float(a), float(d)) for d in cfg.push_distances
               for e, p in zip(edges, places, strict=True) for a in angles]
        starts, dirs, _ = edge_pushes_to_world(shape, Pose(0.0, 0.0, 0.0), out, r)
        unit = np.stack([np.cos(dirs), np.sin(dirs)], axis=1)
        grown = r + REACH_MARGIN
        # Travel from the descent point until the grown tip touches the contact edge's line.
        planned = DESCENT_BACK + r + APPROACH_CLEARANCE - grown / np.cos([c.angle for c in out])
        descent = starts - DESCENT_BACK * unit
        touch = first_contact_distance(shape.vertices, descent, unit, planned + 1.0, grown)
        clear = shape.signed_distance(descent) >= grown + 1e-9
        return [c for c, ok in zip(out, clear & (touch >= planned - REACH_SLACK), strict=True) if ok]

    def candidates(self, pose: Pose, goal: Pose) -> list[EdgePush]:
        cfg = self.config
        out = self._far_edge_pushes(pose, goal) if self.edge_rule(pose, goal) == "far" else list(self._all_edge_pushes)
        if self.candidate_filter is not None:
            out = [c for c in out if self.candidate_filter(pose, c.to_world(self.shape, pose, cfg.tip_radius))]
        if cfg.reuse_last and self.last_best is not None:
            out.append(self.last_best)
        if not out:
            raise PushlabError("every candidate push was rejected by the candidate filter")
        return out

    def rollout_batch(self, pose: Pose, cands: list[EdgePush], samples: BeliefSamples) -> tuple:
        """Every (candidate, sample) pair, candidate-major, as the arguments of `PushModel.rollout` (the
        samples' poses and parameters as one block, which the model repeats for every candidate).

        Candidates are laid out on `pose`; each sample pushes from its own pose, its start displaced by
        its own offset (and run up from behind when that start would lie inside its object)."""
        starts, dirs, dists = edge_pushes_to_world(self.shape, pose, cands, self.config.tip_radius)
        n_s = len(samples.poses)
        starts, dirs, dists = np.repeat(starts, n_s, axis=0), np.repeat(dirs, n_s), np.repeat(dists, n_s)
        # The samples' poses and parameters go as one block, repeated by the model for every candidate.
        # Samples at the candidates' own pose with no offset start clear by construction: the run-up check
        # (a signed distance per push) is needed only for posterior draws.
        if np.any(samples.offsets) or np.ptp(samples.poses, axis=0).any():
            n = len(starts)
            starts, dists = run_up_starts(self.shape, expand(samples.poses, n), starts + expand(samples.offsets, n),
                                          dirs, dists, self.config.tip_radius)
        return self.shape, samples.poses, starts, dirs, dists, samples.params, self.config.tip_radius

    def plan(self, pose: Pose, goal: Pose, belief=None) -> Plan:
        """The best push from `pose` (world frame) toward `goal`; `belief` (a ParticleFilter) is needed by
        the "belief" method, whose candidates are then laid out on `pose`, the posterior mean."""
        cands = self.candidates(pose, goal)
        samples = self.samples_for(pose, belief)
        n_c, n_s = len(cands), len(samples.poses)
        out = self.model.rollout(*self.rollout_batch(pose, cands, samples))
        finals = out.poses.reshape(n_c, n_s, 3)
        costs = self.cost(finals, goal.as_array(), self.shape.symmetry_order).mean(axis=1)
        best = int(np.argmin(costs))
        if self.looks_ahead():
            best = self._best_of_two(goal, costs, finals, samples, self.edge_rule(pose, goal))
        self.last_best = cands[best]
        push = cands[best].to_world(self.shape, pose, self.config.tip_radius)
        return Plan(push, cands[best], float(costs[best]), Pose.from_array(mean_pose(finals[best])),
                    candidates=n_c, costs=costs)

    def _best_of_two(self, goal: Pose, costs: np.ndarray, finals: np.ndarray, samples: BeliefSamples,
                     rule: str) -> int:
        """The first push (index into the candidates) with the best two-push expected cost (module docstring).

        costs (C,): each candidate's one-push expected cost; finals (C, S, 3): its predicted poses per sample;
        rule: the second push's candidate edges, "far" or "all". (A belief sample's calibration offset is left
        out of the second push.)"""
        cfg, order, r = self.config, self.shape.symmetry_order, self.config.tip_radius
        firsts = np.argsort(costs)[:cfg.num_lookahead]
        n2 = min(cfg.lookahead_samples, finals.shape[1])
        params = samples.params.take(np.arange(n2))
        second = list(self._all_edge_pushes) if rule == "all" else None
        poses, starts, dirs, dists, counts = [], [], [], [], []
        for k in firsts:
            mean = Pose.from_array(mean_pose(finals[k]))
            c2 = second if second is not None else self._far_edge_pushes(mean, goal)
            s, d, l = edge_pushes_to_world(self.shape, mean, c2, r)
            poses.append(np.tile(finals[k, :n2], (len(c2), 1)))
            starts.append(np.repeat(s, n2, axis=0))
            dirs.append(np.repeat(d, n2))
            dists.append(np.repeat(l, n2))
            counts.append(len(c2))
        poses, dirs = np.concatenate(poses), np.concatenate(dirs)
        starts, dists = run_up_starts(self.shape, poses, np.concatenate(starts), dirs, np.concatenate(dists), r)
        out = self.model.rollout(self.shape, poses, starts, dirs, dists,
                                 PhysicalParams.tile(params, int(sum(counts))), r)
        cost2 = self.cost(out.poses, goal.as_array(), order).reshape(-1, n2).mean(axis=1)
        bounds = np.cumsum([0] + counts)
        value = np.array([costs[k] - 1.0 if costs[k] < LOOKAHEAD_DONE else cost2[bounds[i]:bounds[i + 1]].min()
                          for i, k in enumerate(firsts)])
        return int(firsts[int(np.argmin(value))])

    def reset(self) -> None:
        """Forget the last best push and the "auto" edge rule's decision (a new experiment)."""
        self.last_best = None
        self.turning = None


class BaselinePlanner:
    """The baseline of 4.1.4: middle of the far edge, along start to goal, the whole distance.

    Its prediction is the object translated by the push distance along the push (Table 4.18).
    """

    def __init__(self, shape: Polygon, tip_radius: float = DEFAULT_TIP_RADIUS, cost: str = "distance"):
        self.shape = shape
        self.tip_radius = tip_radius
        self.cost = get_cost(cost)

    def plan(self, pose: Pose, goal: Pose, belief=None) -> Plan:
        """The one long push from `pose` (world frame) to `goal`; a belief, if given, is not used."""
        edge = far_edge(self.shape, pose, goal)
        a, b = self.shape.edge_starts[edge], self.shape.edge_ends[edge]
        contact = pose.to_world(0.5 * (a + b))
        to_goal = np.array([goal.x - pose.x, goal.y - pose.y])
        distance = float(np.hypot(*to_goal))
        direction = math.atan2(to_goal[1], to_goal[0])
        push = Push.planned(contact, direction, distance, self.tip_radius)
        predicted = Pose(pose.x + to_goal[0], pose.y + to_goal[1], pose.theta)
        n = self.shape.normals[edge]
        angle = float(wrap_angle(direction - (math.atan2(-n[1], -n[0]) + pose.theta)))
        cost = float(self.cost(predicted.as_array(), goal.as_array(), self.shape.symmetry_order))
        return Plan(push, EdgePush(edge, 0.5, angle, distance), cost, predicted, 1)

    def reset(self) -> None:
        """The baseline keeps no state between pushes."""
