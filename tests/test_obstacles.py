"""Obstacles: the clearance checks against shapely on random outlines, parsing and refusals of layouts."""

import json
import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from pushlab.errors import PushlabError
from pushlab.geometry import Polygon
from pushlab.obstacles import Layout, Obstacle, check_layout, outlines_at, parse_obstacle, wall

coord = st.floats(-0.3, 0.3)
size = st.floats(0.005, 0.2)


@st.composite
def outlines(draw):
    """A random simple outline: a star-shaped polygon of 3-9 vertices about the origin (convex or not), of at
    least geometry.MIN_AREA: every gap between vertex angles under 0.9 pi (so the origin sees every edge and
    the outline cannot cross itself) and radii of 2 cm or more."""
    n = draw(st.integers(3, 9))
    angles = np.sort(np.array(draw(st.lists(st.floats(0, 2 * math.pi), min_size=n, max_size=n, unique=True))))
    gaps = np.diff(np.concatenate([angles, [angles[0] + 2 * math.pi]]))
    if np.min(gaps) < 0.05 or np.max(gaps) > 0.9 * math.pi:
        angles = np.linspace(0, 2 * math.pi, n, endpoint=False)
    radii = np.array(draw(st.lists(st.floats(0.02, 0.1), min_size=n, max_size=n)))
    return Polygon(np.column_stack([radii * np.cos(angles), radii * np.sin(angles)]))


@st.composite
def obstacles(draw):
    centre = (draw(coord), draw(coord))
    if draw(st.booleans()):
        return Obstacle("box", centre, (draw(size), draw(size)), draw(st.floats(-math.pi, math.pi)))
    return Obstacle("cylinder", centre, (draw(size),))


def _pose(draw):
    return np.array([draw(coord), draw(coord), draw(st.floats(-math.pi, math.pi))])


@settings(max_examples=150, deadline=None)
@given(outlines(), obstacles(), st.data())
def test_outline_clearance_matches_shapely(shape, obstacle, data):
    pose = _pose(data.draw)
    got = Layout([obstacle]).outline_clearance(shape, pose)[0]
    placed = shapely.Polygon(outlines_at(shape, pose)[0])
    if obstacle.kind == "box":
        want = shapely.distance(placed, obstacle.footprint())
    else:  # exact for a circle: the distance to its centre less the radius
        centre = shapely.Point(obstacle.centre)
        want = 0.0 if placed.intersects(centre) else max(shapely.distance(placed, centre) - obstacle.size[0], 0.0)
    assert got == pytest.approx(want, abs=1e-9)


@settings(max_examples=150, deadline=None)
@given(obstacles(), coord, coord, coord, coord, st.floats(0.001, 0.03))
def test_path_clearance_matches_shapely(obstacle, x0, y0, x1, y1, radius):
    got = Layout([obstacle]).path_clearance([[x0, y0]], [[x1, y1]], radius)[0]
    # A segment shorter than 1e-12 m is a point (shapely's distance to a LineString of 1e-291 m is inf).
    point = math.hypot(x1 - x0, y1 - y0) <= 1e-12
    segment = shapely.Point(x0, y0) if point else shapely.LineString([(x0, y0), (x1, y1)])
    if obstacle.kind == "box":
        want = max(shapely.distance(segment, obstacle.footprint()) - radius, 0.0)
    else:
        want = max(shapely.distance(segment, shapely.Point(obstacle.centre)) - obstacle.size[0] - radius, 0.0)
    assert got == pytest.approx(want, abs=1e-9)


def test_clearance_is_batched_and_infinite_without_obstacles():
    box = Polygon.box(0.10, 0.15)
    layout = Layout([parse_obstacle("cylinder:0.2,0,0.02"), wall((-0.2, -0.2), (0.4, -0.2))])
    poses = np.array([[0.0, 0.0, 0.0], [0.15, 0.0, 0.0], [0.0, -0.12, math.pi / 2]])
    got = layout.outline_clearance(box, poses)
    assert got == pytest.approx([0.115, 0.0, 0.02], abs=1e-9)  # to the wall (face at y = -0.19); overlap; to the wall
    assert np.all(np.isinf(Layout().outline_clearance(box, poses)))


def test_obstacle_strings_and_scene_files(tmp_path):
    box = parse_obstacle("box:0.1,0.2,0.02,0.3,90")
    assert box.kind == "box" and box.angle == pytest.approx(math.pi / 2) and box.describe() == "box:0.1,0.2,0.02,0.3,90"
    assert parse_obstacle("cylinder:0.1,0,0.03").size == (0.03,)
    scene = {"obstacles": [box.to_dict(), {"type": "cylinder", "centre": [0, 0.3], "radius": 0.02},
                           {"type": "wall", "from": [0, -0.3], "to": [0.3, -0.3], "thickness": 0.01}]}
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(scene))
    layout = Layout.read(path)
    assert len(layout) == 3
    w = layout.obstacles[2]
    assert w.centre == pytest.approx((0.15, -0.3)) and w.size == pytest.approx((0.3, 0.01))
    assert Layout.from_dict(json.loads(layout.to_json())).to_dict() == layout.to_dict()


@pytest.mark.parametrize("text", ["box:1,2", "cylinder:a,b,c", "sphere:0,0,1", "box:0,0,0.1,0.1,0,0",
                                  "cylinder:0,0,-0.1", "cylinder:0,0,nan"])
def test_malformed_obstacle_strings_are_refused(text):
    with pytest.raises(PushlabError):
        parse_obstacle(text)


@pytest.mark.parametrize("scene", ["[]", "{\"obstacles\": 3}", "{\"obstacles\": [{\"type\": \"cone\"}]}",
                                   "{\"obstacles\": [{\"type\": \"cylinder\", \"centre\": [0, 0]}]}",
                                   "{\"obstacles\": [{\"type\": \"box\", \"centre\": [0, 0], \"size\": [1, 1], "
                                   "\"colour\": 1}]}", "not json"])
def test_malformed_scene_files_are_refused(tmp_path, scene):
    path = tmp_path / "s.json"
    path.write_text(scene)
    with pytest.raises(PushlabError, match="scene"):
        Layout.read(path)


def test_layouts_off_the_table_or_over_the_start_or_goal_are_refused():
    box = Polygon.box(0.10, 0.15)
    with pytest.raises(PushlabError, match="outside the table"):
        Layout([parse_obstacle("cylinder:0.69,0,0.05")])
    with pytest.raises(PushlabError, match="overlaps the object's start"):  # within the start's +-1, +-2 cm
        check_layout(Layout([parse_obstacle("cylinder:0.09,0,0.02")]), box, (0, 0, 0), (0.01, 0.02), (0.2, 0, 0))
    with pytest.raises(PushlabError, match="inside obstacle"):
        check_layout(Layout([parse_obstacle("cylinder:0.2,0,0.02")]), box, (0, 0, 0), (0.01, 0.02), (0.2, 0, 0))
    check_layout(Layout([parse_obstacle("cylinder:0.12,0.2,0.02")]), box, (0, 0, 0), (0.01, 0.02), (0.2, 0, 0))


def test_moved_clear_takes_the_shortest_way_out_of_an_obstacle():
    box = Polygon.box(0.10, 0.15)
    layout = Layout([wall((-0.2, -0.10), (0.4, -0.10))])  # face at y = -0.09 m
    clear = np.array([0.1, -0.01, 0.0])  # 0.5 cm from the face
    assert np.array_equal(layout.moved_clear(box, clear), clear)
    into = np.array([0.1, -0.02, 0.0])  # 0.5 cm into the wall: out along +y, by 5-6 mm, heading kept
    out = layout.moved_clear(box, into)
    assert out[0] == pytest.approx(0.1, abs=1e-9) and out[2] == 0.0
    assert 0.005 < out[1] + 0.02 <= 0.006 + 1e-9
    assert layout.outline_clearance(box, out)[0] > 0.0
    buried = Layout([Obstacle("box", (0.0, 0.0), (0.5, 0.5), 0.0, 0.05)])  # no way out within 10 cm
    assert np.array_equal(buried.moved_clear(box, clear), clear)
