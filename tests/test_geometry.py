import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pushlab.errors import PushlabError
from pushlab.geometry import Polygon, Pose, parse_shape, pose_distance, wrap_angle


def test_box_is_counter_clockwise_with_outward_normals():
    box = Polygon.box(0.10, 0.15)
    assert box.area == pytest.approx(0.015)
    assert box.width == pytest.approx(0.10) and box.length == pytest.approx(0.15)
    mids = 0.5 * (box.edge_starts + box.edge_ends)
    # Outward: stepping from an edge's midpoint along its normal leaves the box.
    assert np.all(box.signed_distance(mids + 1e-3 * box.normals) > 0)
    assert np.all(box.signed_distance(mids - 1e-3 * box.normals) < 0)


def test_non_convex_outline_becomes_its_hull_with_a_warning():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        poly = Polygon([[0, 0], [1, 0], [0.5, 0.2], [1, 1], [0, 1]])
    assert len(poly) == 4
    assert any("convex hull" in str(w.message) for w in caught)


def test_clockwise_input_is_reordered():
    poly = Polygon([[0, 0], [0, 1], [1, 1], [1, 0]])
    assert poly.area > 0


def test_ray_exit_and_segment_hits():
    box = Polygon.box(0.10, 0.15)
    point, edge = box.ray_exit([0, 0], [-1, 0])
    assert point == pytest.approx([-0.05, 0.0])
    assert np.allclose(box.normals[edge], [-1, 0])
    hits = box.segment_hits([-0.2, 0.0], [0.2, 0.0])
    assert [round(t, 6) for t, _ in hits] == [0.375, 0.625]


def test_pose_distance_weighs_five_degrees_as_one_centimetre():
    assert pose_distance(Pose(0, 0, math.radians(5)), Pose(0, 0, 0)) == pytest.approx(0.01)
    assert pose_distance(Pose(0.03, 0.04, 0), Pose(0, 0, 0)) == pytest.approx(0.05)
    # Angle differences wrap: 359 degrees is 1 degree away from 0.
    assert pose_distance(Pose(0, 0, math.radians(359)), Pose(0, 0, 0)) == pytest.approx(0.002)


def test_pose_round_trip_between_frames():
    pose = Pose(0.3, -0.2, 0.7)
    pts = np.array([[0.01, 0.02], [-0.05, 0.04]])
    assert np.allclose(pose.to_object(pose.to_world(pts)), pts)


@pytest.mark.parametrize("text", ["circle:0.1", "box:0.1", "box:axb", "box:-0.1x0.2"])
def test_bad_shapes_are_refused(text):
    with pytest.raises(PushlabError):
        parse_shape(text)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.floats(-1, 1), st.floats(-1, 1)), min_size=5, max_size=30), st.floats(-3.2, 3.2))
def test_random_convex_polygons(points, angle):
    pts = np.array(points)
    if np.linalg.matrix_rank(pts - pts.mean(0), tol=1e-3) < 2:
        return
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            poly = Polygon(pts)
        except PushlabError:
            return
    if poly.area < 1e-4:
        return
    # Every input point is inside or on the hull, and the ray from the centroid exits on the boundary.
    assert np.all(poly.signed_distance(pts) <= 1e-9)
    exit_point, _ = poly.ray_exit(poly.centroid, [math.cos(angle), math.sin(angle)])
    assert abs(float(poly.signed_distance(exit_point))) < 1e-9


def test_wrap_angle_range():
    a = wrap_angle(np.linspace(-20, 20, 101))
    assert np.all(a >= -math.pi) and np.all(a < math.pi)
