import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from pushlab.errors import PushlabError
from pushlab.geometry import DISC_ORDER, Polygon, Pose, angle_difference, convex_hull, pose_distance, wrap_angle
from pushlab.shapes import parse_shape


def test_box_is_counter_clockwise_with_outward_normals():
    box = Polygon.box(0.10, 0.15)
    assert box.area == pytest.approx(0.015)
    assert box.width == pytest.approx(0.10) and box.length == pytest.approx(0.15)
    mids = 0.5 * (box.edge_starts + box.edge_ends)
    # Outward: stepping from an edge's midpoint along its normal leaves the box.
    assert np.all(box.signed_distance(mids + 1e-3 * box.normals) > 0)
    assert np.all(box.signed_distance(mids - 1e-3 * box.normals) < 0)


NOTCH = [[0, 0], [0.1, 0], [0.05, 0.02], [0.1, 0.1], [0, 0.1]]  # m, a notch cut from the right side


def test_non_convex_outline_is_kept_with_its_hull_and_convex_parts():
    poly = Polygon(NOTCH)
    assert len(poly) == 5 and not poly.is_convex
    assert len(poly.hull) == 4 and poly.hull.area > poly.area
    # The notch is outside the outline but inside its hull.
    assert poly.signed_distance([0.08, 0.03]) > 0 and poly.hull.signed_distance([0.08, 0.03]) < 0
    parts = [Polygon(p) for p in poly.convex_parts()]
    assert all(p.is_convex for p in parts) and 2 <= len(parts) <= 3
    assert sum(p.area for p in parts) == pytest.approx(poly.area, rel=1e-9)
    assert shapely.union_all([p.shapely for p in parts]).equals(poly.shapely)


@pytest.mark.parametrize("verts, what", [
    ([[0, 0], [0.1, 0.1], [0.1, 0], [0, 0.1]], "not a simple polygon"),  # a bow tie crosses itself
    ([[0, 0], [0.1, 0], [0.2, 0]], "degenerate"),  # collinear
    ([[0, 0], [0.1, 0], [0.1, 0], [0, 0]], "at least 3 distinct"),
])
def test_self_intersecting_and_degenerate_outlines_are_refused(verts, what):
    with pytest.raises(PushlabError, match=what):
        Polygon(verts)


def test_symmetry_order_of_common_outlines():
    ang = np.linspace(0, 2 * math.pi, 7)[:-1]
    hexagon = Polygon(np.stack([0.06 * np.cos(ang), 0.06 * np.sin(ang)], 1))
    ang = np.linspace(0, 2 * math.pi, 65)[:-1]
    disc = Polygon(np.stack([0.05 * np.cos(ang), 0.05 * np.sin(ang)], 1))
    assert Polygon.box(0.10, 0.15).symmetry_order == 2
    assert Polygon.box(0.09, 0.09).symmetry_order == 4
    assert hexagon.symmetry_order == 6
    assert Polygon([[0, 0], [0.1, 0], [0, 0.1]]).symmetry_order == 1
    assert disc.symmetry_order >= DISC_ORDER
    # A square off the origin has no symmetry in pose space: turning it about the origin moves it.
    assert Polygon(Polygon.box(0.09, 0.09).vertices + 0.02).symmetry_order == 1


def test_pose_distance_modulo_symmetry():
    half_turn = Pose(0.0, 0.0, math.pi)
    assert pose_distance(half_turn, Pose(0, 0, 0)) == pytest.approx(0.36, rel=1e-3)
    assert pose_distance(half_turn, Pose(0, 0, 0), order=2) == pytest.approx(0.0, abs=1e-12)
    assert pose_distance(Pose(0, 0, math.radians(95)), Pose(0, 0, 0), order=2) == pytest.approx(
        pose_distance(Pose(0, 0, math.radians(-85)), Pose(0, 0, 0)))
    assert pose_distance(Pose(0.03, 0.04, 2.0), Pose(0, 0, 0), order=DISC_ORDER) == pytest.approx(0.05)
    assert np.all(np.abs(angle_difference(np.linspace(-7, 7, 50), 6)) <= math.pi / 6 + 1e-12)


def test_parse_shape_forms():
    assert parse_shape("box:0.1x0.2").area == pytest.approx(0.02)
    tri = parse_shape("polygon:0,0,0.1,0,0,0.1")
    assert len(tri) == 3 and tri.centroid == pytest.approx([0.1 / 3, 0.1 / 3])
    with pytest.raises(PushlabError, match="not a simple polygon"):
        parse_shape("polygon:0,0,0.1,0.1,0.1,0,0,0.1")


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


@pytest.mark.parametrize("text", ["circle:0.1", "box:0.1", "box:axb", "box:-0.1x0.2", "polygon:0,0,1",
                                  "polygon:a,b,c,d,e,f"])
def test_bad_shapes_are_refused(text):
    with pytest.raises(PushlabError):
        parse_shape(text)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.floats(-1, 1), st.floats(-1, 1)), min_size=5, max_size=30), st.floats(-3.2, 3.2))
def test_random_convex_polygons(points, angle):
    pts = np.array(points)
    if np.linalg.matrix_rank(pts - pts.mean(0), tol=1e-3) < 2:
        return
    try:
        poly = Polygon(convex_hull(pts))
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
