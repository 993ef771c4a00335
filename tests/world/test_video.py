"""The goal outline and lights drawn for the camera are inert, and the video shows the push number."""

import numpy as np

from pushlab.control.stop_and_look import GOAL
from pushlab.geometry import Pose
from pushlab.push import Push
from pushlab.world import World
from pushlab.world.video import MARKER_GROUP, with_caption


def _run(goal_marker):
    world = World("paper", seed=4, start_pose=Pose(0.0, 0.01, 0.0), goal_marker=goal_marker)
    world.execute(Push((-0.075, 0.0), 0.0, 0.05))
    return world, world.true_pose(), world.observe()


def test_the_goal_outline_changes_no_number_and_the_laser_does_not_see_it():
    plain, true_a, seen_a = _run(None)
    marked, true_b, seen_b = _run(GOAL)
    assert true_a == true_b and seen_a == seen_b
    m = marked.sim.model
    outline = [g for g in range(m.ngeom) if m.geom(g).name.startswith("goal_outline")]
    assert len(outline) == 4
    assert all(m.geom_group[g] == MARKER_GROUP and m.geom_contype[g] == 0 and m.geom_conaffinity[g] == 0
               for g in outline)
    assert marked.scanner._groups[MARKER_GROUP] == 0


def test_caption_is_drawn_at_the_top_left_only():
    frame = np.full((60, 80, 3), 128, np.uint8)
    out = with_caption(frame, "push 3")
    assert out.shape == frame.shape
    assert np.any(out[:15, :40] != 128) and np.all(out[30:, :] == 128)
