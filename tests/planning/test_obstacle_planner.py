"""Planning among obstacles: a plan's every state keeps the margins; a layout with no way through gives
"no plan" (a fault the loop reports, not a crash)."""

import math
import time

import numpy as np
import pytest

from pushlab.experiments.obstacle_tasks import OBSTACLE_TASKS
from pushlab.geometry import Polygon, Pose, pose_distance
from pushlab.models import get_model
from pushlab.obstacles import Layout, Obstacle, wall
from pushlab.params import ParamPrior
from pushlab.planning.obstacle_planner import (
    ERROR_PER_TURN,
    FULL_PUSH,
    PUSH_DISTANCES,
    STATE_BOUNDS,
    TIP_MARGIN,
    ObstaclePlanner,
    ObstaclePlannerConfig,
)
from pushlab.planning.planner import NoPlan, Planner, PlannerConfig, edge_pushes_to_world
from pushlab.push import DESCENT_BACK

BOX = Polygon.box(0.10, 0.15)


def _planner(layout: Layout, **config) -> ObstaclePlanner:
    local = Planner(BOX, ParamPrior.for_shape(BOX), PlannerConfig(samples=10, model="limit-surface"),
                    rng=np.random.default_rng(0), model=get_model("limit-surface"))
    return ObstaclePlanner(local, layout, ObstaclePlannerConfig(**config))


@pytest.mark.parametrize("task", ["around", "gap"])
def test_every_state_of_a_plan_keeps_the_margin_and_every_push_the_tip_margin(task):
    preset = OBSTACLE_TASKS[task]
    planner = _planner(preset.layout)
    start, goal = Pose(0.0, 0.0, 0.0), Pose(*preset.goal)
    plan = planner.plan(start, goal)
    margin = planner.margin(start)
    path = np.array(plan.path)
    assert len(path) >= 3  # the straight slide is blocked: a search, several pushes
    assert np.allclose(path[0], start.as_array())
    assert pose_distance(path[-1], goal.as_array(), BOX.symmetry_order) <= planner.config.goal_region
    (x0, x1), (y0, y1) = STATE_BOUNDS
    assert np.all((path[:, 0] >= x0) & (path[:, 0] <= x1) & (path[:, 1] >= y0) & (path[:, 1] <= y1))
    # Each state, and each push's half-way pose, keeps the margin; each push's tip path clears TIP_MARGIN.
    assert np.all(preset.layout.outline_clearance(BOX, path) >= margin - 1e-9)
    controls = [plan.edge_push] + [planner.edge_push(c) for c in planner.last_solution]
    assert len(controls) == len(path) - 1
    for here, there, push in zip(path[:-1], path[1:], controls, strict=True):
        half = here + (there - here) / 2
        assert preset.layout.outline_clearance(BOX, half)[0] >= margin - 1e-9
        starts, dirs, dists = edge_pushes_to_world(BOX, Pose.from_array(here), [push], planner.tip_radius)
        unit = np.array([math.cos(dirs[0]), math.sin(dirs[0])])
        tip = preset.layout.path_clearance(starts - DESCENT_BACK * unit, starts + dists[0] * unit,
                                           planner.tip_radius)
        assert tip[0] >= TIP_MARGIN


@pytest.mark.parametrize("search", ["best-first", "rrt", "kpiece"])
def test_a_layout_with_no_way_through_gives_no_plan_within_the_time_limit(search):
    # A wall across the whole scanned workspace between the start and the goal.
    closed = Layout([wall((0.14, -0.40), (0.14, 0.40))])
    planner = _planner(closed, time_limit=1.0, planner=search)
    t0 = time.process_time()
    with pytest.raises(NoPlan, match="no plan around the obstacles within 1 s"):
        planner.plan(Pose(0.0, 0.0, 0.0), Pose(0.25, 0.0, 0.0))
    # Every search counts this process's CPU time (a busy machine does not shorten it).
    cpu = time.process_time() - t0
    assert (search == "best-first" or cpu >= 0.95) and cpu <= 1.5


def test_every_push_keeps_more_margin_the_more_it_turns():
    # A cylinder placed so that a strongly turning 4 cm push (no length extra) passes half-way and ends
    # margin + half its turn's extra from it: refused, as the push made now and as a later one of a plan;
    # at margin + 1.5 times the extra it is allowed.
    start = np.array([0.0, 0.0, 0.0])
    planner = _planner(Layout([Obstacle("cylinder", (0.5, 0.5), (0.01,))]))
    four = np.flatnonzero(np.repeat(PUSH_DISTANCES, len(planner.controls)) == FULL_PUSH)
    control = int(four[np.argmax(np.abs(planner.motions[four, 2]))])
    turn = abs(planner.motions[control, 2])
    assert turn > math.radians(10)
    extra = ERROR_PER_TURN * planner.reach * turn
    assert planner.extra[control] == pytest.approx(extra) and planner.extra_turn[control] == pytest.approx(extra)
    margin = 0.01
    final = planner.propagate(start, control, margin)
    half = start + (final - start) / 2

    # Beside the final pose, where the push moves the outline most toward it (the start far clearer).
    def gain(centre):
        probe = Layout([Obstacle("cylinder", tuple(centre), (0.01,))])
        clear = probe.outline_clearance(BOX, np.array([start, half, final]))
        return clear[0] - min(clear[1:]), float(min(clear[1:]))

    centres = [final[:2] + 0.12 * np.array([math.cos(a), math.sin(a)]) for a in np.linspace(0, 2 * math.pi, 36)]
    centre = max(centres, key=lambda c: gain(c)[0])
    assert gain(centre)[0] > margin + 2 * extra
    for share, allowed in ((0.5, False), (1.5, True)):
        radius = 0.01 + gain(centre)[1] - (margin + share * extra)  # a cylinder's clearance falls as its radius grows
        planner.layout = Layout([Obstacle("cylinder", tuple(centre), (radius,))])
        assert planner.clearance(start)[0] > margin + 2 * extra
        for first in (False, True):
            assert (planner.propagate(start, control, margin, first=first) is not None) == allowed
