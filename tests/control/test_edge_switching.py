"""A goal path that needs another edge: the tip leaves, goes round the object clear of it, re-approaches and goes
on (`pushlab.control.transfer`, `run_tracking`'s edges); on the limit-surface model world."""

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from pushlab.control.continuous import REPLAN_OFF, START_GAP, Shove
from pushlab.control.pusher_slider import PusherSlider
from pushlab.control.ratio_estimator import RatioEstimator
from pushlab.control.transfer import CLEARANCE, SLACK, Transfer, transfer_path
from pushlab.experiments.tracking import track
from pushlab.geometry import Polygon, Pose
from pushlab.params import ParamPrior, PhysicalParams
from pushlab.perception.stream_sensors import PerfectSensor
from pushlab.shapes import parse_shape
from pushlab.world.stream import ContinuousModelWorld, limited

BOX = Polygon.box(0.10, 0.15)
TRUTH = PhysicalParams(0.22, 0.32, 0.549, 0.5, 0.0, 0.0)  # paper-like friction; the controller assumes mu_p 0.6
GOAL = "goal:0.15,0,0"


def _edges(shape):
    return PusherSlider.facing_edges(shape, ParamPrior.for_shape(shape).mean())


def _near_leg(points, a, b, tol=SLACK):
    """Whether each point (K, 2) is within tol of segment a-b."""
    return shapely.distance(shapely.LineString([a, b]), shapely.points(points)) < tol


@settings(max_examples=25, deadline=None)
@given(st.sampled_from(["box:0.10x0.15", "box:0.09x0.09", "tri1", "hex"]), st.integers(0, 11), st.integers(0, 11),
       st.floats(-math.pi, math.pi), st.floats(0.1, 0.9), st.floats(0.1, 0.9))
def test_the_tip_goes_round_clear_of_the_inflated_outline_and_never_touches(name, i, j, theta, start, end):
    shape = parse_shape(name)
    edges = _edges(shape)
    n = len(edges)
    old, new = edges[i % n], edges[(i + 1 + j % (n - 1)) % n]  # two different edges
    pose = Pose(0.3, -0.2, theta)
    lo, hi = old.s_range
    tip = pose.to_world(old.tip_local(lo + start * (hi - lo)))
    place = new.s_range[0] + end * (new.s_range[1] - new.s_range[0])
    approach = pose.to_world(new.tip_local(place) - START_GAP * new.n)
    way = transfer_path(shape, pose, tip, old, new, approach)
    assert way is not None  # a convex outline always has a way round
    np.testing.assert_allclose(way[0], tip)
    np.testing.assert_allclose(way[-1], approach, atol=1e-12)
    arrive = pose.rotation().T @ (way[-1] - way[-2])  # the last leg goes in along the new edge's n
    assert arrive @ new.n > 0 and abs(arrive @ new.t) < 1e-9
    leave = pose.rotation().T @ (way[1] - way[0])  # the first leg leaves along the edge's -n
    assert leave @ old.n < 0 and abs(leave @ old.t) < 1e-9
    outline = shapely.Polygon(pose.to_world(shape.vertices))
    inflated = outline.buffer(old.tip_radius + CLEARANCE - 1e-9)
    assert not shapely.LineString(way[1:-1]).intersects(inflated)  # every travelling leg
    # The tip driven along it as the worlds drive it (their limits at every 2 ms step, each command held a
    # period): never touching, and off the leaving and arriving legs clear of the inflated outline.
    transfer, at, velocity, seen = Transfer(way, new), np.array(tip), np.zeros(2), []
    for _ in range(1000):
        v = transfer.velocity(at, 0.02)
        if v is None:
            break
        for _ in range(10):
            velocity = limited(velocity, v, 0.002)
            at = at + 0.002 * velocity
            seen.append(at)
    else:
        pytest.fail("the tip never got there")
    seen = np.array(seen)
    np.testing.assert_allclose(seen[-1], way[-1], atol=0.0005)
    distance = shapely.distance(outline, shapely.points(seen))
    assert distance.min() > old.tip_radius
    travelling = ~(_near_leg(seen, way[0], way[1]) | _near_leg(seen, way[-2], way[-1]))
    assert travelling.any() and distance[travelling].min() >= old.tip_radius + CLEARANCE - 1e-6


def _goal_run(shove=None, switch=True, path=GOAL):
    world = ContinuousModelWorld(BOX, Pose(0.0, 0.0, 0.0), TRUTH, step=0.01)
    record, out, _, slider = track(world, PerfectSensor(), BOX, Pose(0.0, 0.0, 0.0), path, 0.05, shove=shove,
                                   switch=switch)
    return record, out, slider


def test_a_goal_left_behind_by_a_shove_is_reached_from_the_opposite_edge_without_touching_on_the_way():
    shove = Shove(1.0, 0.15, 0.0, 0.0)  # 15 cm on, 5 cm past the goal: the pushed edge would loop round
    record, out, first = _goal_run(shove)
    assert len(record.edge_switches) == 1, record.edge_switches
    left, back, old, new = record.edge_switches[0]
    assert old == first.edge and left == pytest.approx(1.0)
    opposite = next(e for e in _edges(BOX) if e.edge == new)
    assert opposite.n @ first.n == pytest.approx(-1.0)
    assert out["reached"] and out["final_true_distance"] < 0.03, out
    t = np.array(record.time)
    during = (t >= left) & (t < back)
    assert during.sum() > 10 and not np.array(record.contact)[during].any()
    assert set(np.array(record.mode, dtype=object)[during]) == {"transfer"}
    true = np.array(record.true)[during]
    assert np.abs(true - true[0]).max() < 1e-9  # the object was left where it was
    ratio = np.array(record.ratio)
    assert ratio[during][0] == ratio[np.searchsorted(t, left) - 1]  # c carried over to the new edge
    assert np.array(record.contact)[t >= back + 0.5].all()  # and the new edge is pushed
    _, stay, _ = _goal_run(shove, switch=False)
    assert not stay["reached"] or stay["final_true_distance"] > out["final_true_distance"], stay


@pytest.mark.parametrize("shove", [None, Shove(1.0, 0.0, 0.03, 0.0)])
def test_a_goal_the_pushed_edge_can_reach_never_switches(shove):
    record, out, _ = _goal_run(shove, path="goal:0.15,0.03,20")
    assert record.edge_switches == [] and out["edge_switches"] == 0
    assert out["reached"], out
    if shove is not None:  # more than REPLAN_OFF off the path: a switch was considered, and refused
        off = np.hypot(*(np.array(record.perceived)[:, :2] - np.array(record.reference)[:, :2]).T)
        assert off.max() > REPLAN_OFF


def test_the_estimator_keeps_its_torque_ratio_on_another_edge():
    old, new = _edges(BOX)[:2]
    estimator = RatioEstimator(old)
    estimator.k = 1.7 * estimator.k0
    estimator.switch_edge(new)
    assert estimator.slider is new and estimator.k == pytest.approx(1.7 * estimator.k0)
    assert old.c == new.c  # the prior's c is the outline's about the centre of friction, whatever the edge
