"""Paths for an object that resists turning (a large torque ratio c: corner feet), goal paths planned again, and
a tip that has slid past an end of the edge brought back."""

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pushlab.control.continuous import _new_path, back_to_edge, on_edge
from pushlab.control.pusher_slider import PusherSlider
from pushlab.control.references import goal_length, make_reference, min_radius
from pushlab.errors import PushlabError
from pushlab.geometry import Polygon, Pose
from pushlab.params import ParamPrior

BOX = Polygon.box(0.10, 0.15)
SLIDER = PusherSlider.for_edge(BOX, 3, ParamPrior.for_shape(BOX).mean())  # the long edge, c from uniform pressure
FEET = replace(SLIDER, c=0.085)  # the rubber box's torque ratio, as its estimator finds it


@settings(max_examples=20, deadline=None)
@given(st.floats(0.03, 0.10))
def test_the_lean_lets_a_circle_turn_tighter_than_the_contact_alone_and_no_tighter(c):
    slider = replace(SLIDER, c=c)
    plain, leaning = min_radius(slider), min_radius(slider, lean=True)
    assert leaning < plain
    make_reference(f"circle:{leaning * 1.001}", slider, Pose(0, 0, 0), 0.05)  # accepted
    with pytest.raises(PushlabError, match="below"):
        make_reference(f"circle:{leaning * 0.99}", slider, Pose(0, 0, 0), 0.05)


def test_a_circle_that_leans_from_its_start_starts_at_the_objects_own_heading():
    start = Pose(0.01, -0.02, 0.3)
    ref = make_reference("circle:0.10", FEET, start, 0.05)
    z, u = ref.states([0.0, 2.0])
    assert abs(u[1, 1]) > 0.1 * u[1, 0]  # it leans: f_t is not 0
    np.testing.assert_allclose(z[0, :3], start.as_array(), atol=1e-9)
    times = np.arange(0.0, 3.0, 0.01)
    z, u = ref.states(times)
    rates = np.array([FEET.dynamics(zk, uk) for zk, uk in zip(z[:-1], u[:-1], strict=True)])
    np.testing.assert_allclose(np.diff(z, axis=0), 0.01 * rates, atol=2e-5)  # and it is the model's motion


def test_a_tip_past_the_end_of_the_edge_slides_back_along_it_held_off_the_edge():
    pose = Pose(0.1, 0.2, 0.7)
    lo, hi = SLIDER.s_range
    for s, back in ((hi + 0.01, -1.0), (lo - 0.01, 1.0)):
        assert not on_edge(SLIDER, s)
        v = pose.rotation().T @ back_to_edge(SLIDER, pose, s, gap=-0.001)  # object frame
        assert back * (v @ SLIDER.t) > 0  # towards the edge
        assert v @ SLIDER.n < 0  # out of the object: the gap opens
    assert on_edge(SLIDER, 0.5 * (lo + hi))


def test_a_goal_path_is_planned_again_for_a_larger_torque_ratio_and_when_far_off_but_not_into_a_loop():
    ref = make_reference("goal:0.10,0.10,90", SLIDER, Pose(0, 0, 0), 0.05)
    on_path = ref.pose_at(1.0)
    assert _new_path(SLIDER, ref, on_path, 1.0) is None
    wider = _new_path(FEET, ref, on_path, 1.0)  # the learnt c turns the object slower: a wider path
    assert wider is not None and np.max(np.abs(wider.kappa)) < np.max(np.abs(ref.kappa))
    assert wider.goal == ref.goal
    # An estimate that was not so large half a second before (an overshoot in the first second) plans nothing yet.
    assert _new_path(FEET, ref, on_path, 1.0, held_c=SLIDER.c) is None
    assert _new_path(FEET, ref, on_path, 1.0, held_c=FEET.c) is not None
    off = Pose(on_path.x, on_path.y - 0.03, on_path.theta)  # 3 cm to the right: a plan about as long as what is left
    again = _new_path(SLIDER, ref, off, 1.0)
    assert again is not None and again.cof[0] == pytest.approx(off.to_world(SLIDER.cof))
    end = ref.duration - 0.4
    near_goal = ref.pose_at(end)
    sideways = Pose(near_goal.x + 0.03, near_goal.y, near_goal.theta)  # beside the goal: a new plan loops round
    assert _new_path(SLIDER, ref, sideways, end) is None


@settings(max_examples=20, deadline=None)
@given(st.floats(-0.05, 0.05), st.floats(-0.05, 0.05), st.floats(-1.0, 1.0))
def test_a_goal_paths_length_is_known_before_it_is_sampled(x, y, theta):
    start = Pose(x, y, theta)
    for slider in (SLIDER, FEET):
        ref = make_reference("goal:0.10,0.10,90", slider, start, 0.05)
        assert goal_length("goal:0.10,0.10,90", slider, start) == pytest.approx(ref.length, abs=1e-12)


def _outline_extent(ref, shape: Polygon) -> tuple[float, float, float, float]:
    """The x min, x max, y min, y max (m) the object's outline reaches along `ref`, pose by pose, vertex by vertex."""
    xs, ys = [], []
    for time in ref.sigma / ref.speed:
        pose = ref.pose_at(float(time))
        for vertex in pose.to_world(shape.vertices):
            xs.append(vertex[0]), ys.append(vertex[1])
    return min(xs), max(xs), min(ys), max(ys)


@pytest.mark.parametrize("path", ["line:0.20", "goal:0.10,0.10,90"])
def test_a_path_is_within_a_table_exactly_when_the_outline_is_at_every_pose(path):
    ref = make_reference(path, SLIDER, Pose(0.01, -0.02, 0.0), 0.05)
    extent = np.array(_outline_extent(ref, BOX))
    assert ref.within(BOX, None)
    assert ref.within(BOX, tuple(extent + [-1e-6, 1e-6, -1e-6, 1e-6]))
    for side in range(4):  # each side of the table moved 1 mm inwards past the outline's reach
        table = extent + [-1e-6, 1e-6, -1e-6, 1e-6]
        table[side] += 1e-3 if side in (0, 2) else -1e-3
        assert not ref.within(BOX, tuple(table))


def test_a_new_plan_that_would_take_the_object_over_the_tables_edge_is_not_taken():
    ref = make_reference("goal:0.10,0.10,90", SLIDER, Pose(0, 0, 0), 0.05)
    on_path = ref.pose_at(1.0)
    wider = _new_path(FEET, ref, on_path, 1.0)
    x0, x1, y0, y1 = _outline_extent(wider, BOX)
    assert _new_path(FEET, ref, on_path, 1.0, shape=BOX, table=(x0 - 0.01, x1 + 0.01, y0 - 0.01, y1 + 0.01))
    assert _new_path(FEET, ref, on_path, 1.0, shape=BOX, table=(x0 - 0.01, x1 + 0.01, y0 + 0.005, y1 + 0.01)) is None


def test_a_new_plan_longer_than_allowed_keeps_the_current_path_instead_of_stopping_the_run():
    ref = make_reference("goal:0.10,0.10,90", SLIDER, Pose(0, 0, 0), 0.05)
    stiff = replace(SLIDER, c=0.3)  # an object that hardly turns: a plan of about 14 m
    with pytest.raises(PushlabError, match="at most"):
        make_reference("goal:0.10,0.10,90", stiff, ref.pose_at(1.0), 0.05)
    assert _new_path(stiff, ref, ref.pose_at(1.0), 1.0) is None
