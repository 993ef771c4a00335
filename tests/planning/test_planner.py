import math

import numpy as np
import pytest

from pushlab.control.stop_and_look import GOAL
from pushlab.errors import PushlabError
from pushlab.geometry import Polygon, Pose
from pushlab.params import ParamPrior
from pushlab.planning.costs import distance_cost, get_cost, safety_cost
from pushlab.planning.planner import (
    REACH_MARGIN,
    BaselinePlanner,
    Planner,
    PlannerConfig,
    edge_pushes_to_world,
    far_edge,
)
from pushlab.push import DEFAULT_TIP_RADIUS, DESCENT_BACK

BOX = Polygon.box(0.10, 0.15)
PRIOR = ParamPrior.table_4_2(0.10)


def test_far_edge_faces_away_from_the_goal():
    assert np.allclose(BOX.normals[far_edge(BOX, Pose(0, 0, 0), GOAL)], [-1, 0])
    # Rotated by 90 degrees, the object's +y edge faces the world's -x.
    assert np.allclose(BOX.normals[far_edge(BOX, Pose(0, 0, math.pi / 2), GOAL)], [0, 1])


def test_candidates_follow_alg_3_3_and_the_last_best_joins():
    planner = Planner(BOX, PRIOR, PlannerConfig(samples=5), rng=np.random.default_rng(0))
    pose = Pose(0.01, -0.01, 0.1)
    first = planner.candidates(pose, GOAL)
    assert len(first) == 100
    places = sorted({c.place for c in first})
    assert places[0] == pytest.approx(0.1) and places[-1] == pytest.approx(0.9)
    assert max(abs(c.angle) for c in first) == pytest.approx(math.radians(36))
    plan = planner.plan(pose, GOAL)
    second = planner.candidates(pose, GOAL)
    assert len(second) == 101 and second[-1] == plan.edge_push


def test_planned_push_starts_one_centimetre_clear_and_pushes_the_distance_after_contact():
    planner = Planner(BOX, PRIOR, PlannerConfig(samples=5), rng=np.random.default_rng(0))
    pose = Pose(0.0, 0.0, 0.0)
    for cand in planner.candidates(pose, GOAL):
        push = cand.to_world(BOX, pose, 0.005)
        gap = float(BOX.signed_distance(pose.to_object(push.start)))
        # Along the push direction the tip is 1.5 cm (r + 1 cm) from the contact point.
        contact = np.asarray(push.start) + 0.015 * push.unit
        assert abs(float(BOX.signed_distance(contact))) < 1e-12
        assert gap >= 0.005
        # The tip's surface touches after 1 cm of free motion, then pushes the planned 4 cm.
        assert push.distance == pytest.approx(0.04 + 0.01)


def test_plan_is_the_argmin_of_the_expected_cost():
    planner = Planner(BOX, PRIOR, PlannerConfig(samples=20), rng=np.random.default_rng(3))
    plan = planner.plan(Pose(0.0, 0.01, 0.0), GOAL)
    assert plan.expected_cost == pytest.approx(plan.costs.min())
    assert plan.candidates == 100
    # The best push moves the box toward the goal: the predicted pose is closer than the start.
    assert distance_cost(plan.predicted.as_array(), GOAL.as_array()) < 0.2


def test_mean_method_uses_one_sample_and_is_deterministic():
    a = Planner(BOX, PRIOR, PlannerConfig(method="mean"), rng=np.random.default_rng(1)).plan(Pose(0, 0, 0), GOAL)
    b = Planner(BOX, PRIOR, PlannerConfig(method="mean"), rng=np.random.default_rng(2)).plan(Pose(0, 0, 0), GOAL)
    assert a.push == b.push


def test_same_seed_same_plan():
    plans = [Planner(BOX, PRIOR, rng=np.random.default_rng(7)).plan(Pose(0.005, 0.01, 0.02), GOAL) for _ in range(2)]
    assert plans[0].push == plans[1].push and plans[0].expected_cost == plans[1].expected_cost


def test_baseline_pushes_the_middle_of_the_far_edge_toward_the_goal():
    plan = BaselinePlanner(BOX).plan(Pose(0.0, 0.02, 0.0), GOAL)
    contact = np.asarray(plan.push.start) + 0.015 * plan.push.unit
    assert contact == pytest.approx([-0.05, 0.02])
    assert plan.push.direction == pytest.approx(math.atan2(-0.02, 0.2))
    assert plan.push.distance == pytest.approx(math.hypot(0.2, 0.02) + 0.01)
    assert plan.predicted.as_array() == pytest.approx([0.2, 0.0, 0.0])


def test_costs():
    goal = np.zeros(3)
    inside, outside = np.array([0.03, 0.019, 0.0]), np.array([0.03, 0.021, 0.0])
    assert safety_cost(inside, goal) == pytest.approx(distance_cost(inside, goal))
    assert safety_cost(outside, goal) == pytest.approx(math.sqrt(0.03**2 + 0.021**2 + 1.0))
    with pytest.raises(PushlabError):
        get_cost("speed")
    with pytest.raises(PushlabError):
        PlannerConfig(method="guess")


SLOT = Polygon([[-0.05, -0.05], [0.05, -0.05], [0.05, -0.01], [0, -0.01], [0, 0.01], [0.05, 0.01], [0.05, 0.05],
                [-0.05, 0.05]], name="slot")  # m, a U open towards +x
TURN = Pose(0.10, 0.10, math.radians(90))


def test_auto_rules_keep_the_thesis_far_edge_without_a_turn_and_use_every_edge_for_one():
    straight = Planner(BOX, PRIOR, PlannerConfig(samples=5), rng=np.random.default_rng(0))
    assert straight.edge_rule(Pose(0, 0, 0), GOAL) == "far" and not straight.looks_ahead()
    turning = Planner(BOX, PRIOR, PlannerConfig(samples=5), rng=np.random.default_rng(0))
    cands = turning.candidates(Pose(0, 0, 0), TURN)
    assert not turning.looks_ahead() and Planner(BOX, PRIOR, PlannerConfig(lookahead="two")).looks_ahead()
    assert {c.edge for c in cands} == {0, 1, 2, 3} and len(cands) == 400
    # A half turn of the box is no turn at all: its outline maps onto itself.
    assert Planner(BOX, PRIOR).edge_rule(Pose(0, 0, 0), Pose(0.2, 0, math.pi)) == "far"


WIDE_SLOT = Polygon([[-0.05, -0.05], [0.05, -0.05], [0.05, -0.02], [0, -0.02], [0, 0.02], [0.05, 0.02], [0.05, 0.05],
                     [-0.05, 0.05]], name="wide slot")  # m, a U with a 4 cm slot


def test_every_edge_candidate_runs_up_clear_and_first_touches_its_planned_contact():
    planner = Planner(WIDE_SLOT, ParamPrior.for_shape(WIDE_SLOT), PlannerConfig(samples=5, edges="all"))
    cands = planner.candidates(Pose(0, 0, 0), TURN)
    starts, dirs, _ = edge_pushes_to_world(WIDE_SLOT, Pose(0, 0, 0), cands, DEFAULT_TIP_RADIUS)
    # Each tip's run-up, from where the pushers descend to within 2 mm of travel of its planned touch, stays
    # clear of the U by the tip radius and the margin.
    unit = np.stack([np.cos(dirs), np.sin(dirs)], axis=1)
    grown = DEFAULT_TIP_RADIUS + REACH_MARGIN
    planned = DEFAULT_TIP_RADIUS + 0.01 - grown / np.cos([c.angle for c in cands])
    for frac in np.linspace(0.0, 1.0, 21):
        path = starts + ((DESCENT_BACK + planned - 0.002) * frac - DESCENT_BACK)[:, None] * unit
        assert np.all(WIDE_SLOT.signed_distance(path) >= grown - 1e-6)
    # The slot's bottom (edge 3, 4 cm wide) is reached, but not in every direction: some slanted run-ups
    # would meet a side wall.
    bottom = [c for c in cands if c.edge == 3]
    assert 0 < len(bottom) < 10 * len({c.place for c in bottom})
    # A 2 cm slot leaves the tip no room for the tracker's error: none of its inner edges is a candidate.
    narrow = Planner(SLOT, ParamPrior.for_shape(SLOT), PlannerConfig(samples=5, edges="all")).candidates(
        Pose(0, 0, 0), TURN)
    assert {c.edge for c in narrow}.isdisjoint({2, 3, 4}) and len(narrow) > 200


def test_two_push_look_ahead_never_does_worse_than_its_first_push_alone():
    planner = Planner(BOX, PRIOR, PlannerConfig(samples=20, lookahead="two"), rng=np.random.default_rng(3))
    pose = Pose(0.0, 0.0, 0.0)
    plan = planner.plan(pose, TURN)
    greedy = Planner(BOX, PRIOR, PlannerConfig(samples=20, lookahead="greedy"), rng=np.random.default_rng(3))
    first = greedy.plan(pose, TURN)
    # Same samples, same candidates: the look-ahead's choice is among the 12 best single pushes.
    order = np.argsort(first.costs)[:12]
    cands = greedy.candidates(pose, TURN)[:len(first.costs)]
    assert plan.edge_push in [cands[i] for i in order]
    assert plan.expected_cost >= first.expected_cost - 1e-12


def test_costs_compare_headings_modulo_the_symmetry():
    goal = np.array([0.1, 0.1, math.pi / 2])
    assert distance_cost(np.array([0.1, 0.1, -math.pi / 2]), goal, 2) == pytest.approx(0.0, abs=1e-12)
    assert distance_cost(np.array([0.1, 0.1, -math.pi / 2]), goal) > 0.3
