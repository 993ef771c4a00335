"""The tracker among obstacles: beams that may have hit an obstacle are dropped, so an obstacle is never
taken for the object, even one of the object's own size and height placed where the tracker looks."""

import math

import numpy as np
import pytest

from pushlab.geometry import Pose
from pushlab.obstacles import Layout, Obstacle
from pushlab.perception.obstacle_beams import drop_obstacle_beams, obstacle_entry_range
from pushlab.world.world import World


def test_entry_range_of_straight_rays():
    layout = Layout([Obstacle("box", (0.0, 0.0), (0.1, 0.1), 0.3, 0.05), Obstacle("cylinder", (0.5, 0.0), (0.1,))])
    origin = np.array([0.0, 0.0, 1.0])
    down = np.array([[0.0, 0.0, -1.0]])
    assert obstacle_entry_range(origin, down, layout, grow=0.0)[0] == pytest.approx(0.95)
    side = np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]])  # at z = 1 m, over both obstacles
    assert np.all(np.isinf(obstacle_entry_range(origin, side, layout)))
    low = np.array([0.25, 0.0, 0.02])
    along = np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    got = obstacle_entry_range(low, along, layout, grow=0.0)
    assert got[0] == pytest.approx(0.15)  # the cylinder's side at x = 0.4
    half = 0.05 / math.cos(0.3)  # where the turned box's side crosses y = 0
    assert got[1] == pytest.approx(0.25 - half)
    assert math.isinf(got[2])


def test_points_at_an_obstacle_are_dropped_and_the_rest_kept():
    layout = Layout([Obstacle("box", (0.3, 0.0), (0.1, 0.1), 0.0, 0.05)])
    origin = np.array([-0.5, 0.0, 0.6])
    on_top = np.array([0.3, 0.0, 0.05])  # the obstacle's top
    beyond = np.array([0.4, 0.0, 0.0])  # the table in its shadow: the ray passes through it
    in_front = np.array([0.0, 0.0, 0.07])  # an object's top well before it
    kept = drop_obstacle_beams(np.array([on_top, beyond, in_front]), origin, layout, range_noise=0.03)
    assert kept.tolist() == [in_front.tolist()]


@pytest.mark.parametrize("drop", [True, False])
def test_an_obstacle_like_the_object_beside_it_does_not_pull_the_fit(drop):
    """An obstacle of the object's own size and height 1 cm beside it. With its beams dropped (and the
    observation moved clear of it) the fits err by about as much as with no obstacle at all (measured:
    1.2 cm); fitting every beam (drop=False) they are pulled towards it (6.1 cm, the test's other half)."""
    start = Pose(0.0, -0.03, 0.0)
    layout = Layout([Obstacle("box", (0.0, 0.13), (0.10, 0.15), 0.0, 0.07)])
    world = World("paper", seed=5, start_pose=start, obstacles=layout)
    if not drop:
        world._scan = lambda m, d: world.scanner.scan(m, d, world.rng)
        world.tracker.obstacles = None
    errors = []
    for _ in range(8):
        world._estimate = start
        seen = world.observe()
        errors.append(math.hypot(seen.x - start.x, seen.y - start.y))
    assert (np.mean(errors) < 0.02) if drop else (np.mean(errors) > 0.04)


def test_beside_a_wall_the_tracker_keeps_its_heading_and_is_not_pushed_off_the_wall():
    """The `wall` preset's box 5 mm from the wall, the tracker started 5 cm behind and 8 deg off (as after
    a push along the wall). Fits free as on the empty table, the observation moved clear of the wall: the
    heading errs by 3.7 deg (sd), y by +0.07 cm on average (benchmarks/tracker_wall.py, 30 poses). The
    previous rule, each fit penalised for reaching into the wall: 15.8 deg (up to 35), +1.15 cm away."""
    from pushlab.experiments.obstacle_tasks import OBSTACLE_TASKS

    layout = OBSTACLE_TASKS["wall"].layout
    world = World("paper", seed=0, obstacles=layout)
    rng = np.random.default_rng(1)
    errors, seen = [], []
    for _ in range(12):
        theta = rng.normal(0.0, math.radians(8))
        half = 0.05 * abs(math.sin(theta)) + 0.075 * math.cos(theta)  # the outline's reach towards the wall
        true = Pose(rng.uniform(0.05, 0.2), -0.09 + 0.005 + half, theta)
        start = Pose(true.x - 0.05, true.y + rng.normal(0, 0.01), theta + rng.normal(0, math.radians(8)))
        errors.append(world.perception_error(true, start))
        seen.append(world._estimate.as_array())
    errors = np.array(errors)
    assert math.degrees(np.sqrt(np.mean(errors[:, 2] ** 2))) < 6.0
    assert abs(np.mean(errors[:, 1])) < 0.005
    assert np.all(layout.outline_clearance(world.shape, np.array(seen)) > 0.0)  # never inside the wall
