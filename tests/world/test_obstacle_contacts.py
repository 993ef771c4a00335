"""Contacts with obstacles: the object pushed into a wall and the tip run into a post are recorded as
events (bodies, times, force), one event per touch."""

import math

import pytest

from pushlab.geometry import Pose
from pushlab.obstacles import Layout, Obstacle, wall
from pushlab.push import Push
from pushlab.world import World
from pushlab.world.obstacle_contacts import REJOIN

BESIDE = Layout([wall((-0.2, 0.13), (0.3, 0.13)), Obstacle("cylinder", (0.0, -0.25), (0.02,))])


def test_a_push_into_a_wall_and_a_tip_into_a_post_are_recorded():
    world = World("acrylic", seed=3, start_pose=Pose(0.0, 0.0, 0.0), perception="perfect", actuation_noise=False,
                  obstacles=BESIDE)
    assert world.obstacle_contacts() == []
    assert world.execute(Push.planned([0.0, -0.075], math.pi / 2, 0.08)) is None  # the box 4.5 cm from the wall
    events = world.obstacle_contacts()
    boxes = [e for e in events if e["body"] == "box"]
    assert len(boxes) == 1 and boxes[0]["obstacle"] == "obstacle0"
    assert boxes[0]["end_time"] >= boxes[0]["start_time"] and boxes[0]["peak_force"] > 0.1
    assert boxes[0]["position"][1] == pytest.approx(0.12, abs=0.005)  # at the wall's face
    # The tip, not the object, driven into the post: the pusher's body is recorded.
    world.execute(Push((0.0, -0.20), -math.pi / 2, 0.05))
    tips = [e for e in world.obstacle_contacts() if e["obstacle"] == "obstacle1"]
    assert tips and all(e["body"] != "box" for e in tips)


def test_a_touch_that_breaks_for_less_than_rejoin_is_one_event():
    world = World("paper", seed=0, perception="perfect", actuation_noise=False, obstacles=BESIDE)
    sim, monitor = world.sim, world.contact_monitor
    t0 = sim.data.time
    touching, clear = Pose(0.0, 0.05, 0.0), Pose(0.0, 0.0, 0.0)  # the box's +y face 5 mm into the wall, or 4.5 cm off
    for dt, pose in [(0.0, touching), (0.5 * REJOIN, clear), (0.5 * REJOIN, touching), (3 * REJOIN, clear),
                     (3 * REJOIN, touching)]:
        sim.data.time += dt
        sim.set_box_pose(pose)
        monitor(sim)
    events = world.obstacle_contacts()
    assert [e["body"] for e in events] == ["box", "box"]  # a short break rejoins, a long one is a new touch
    assert events[0]["start_time"] == t0 and events[0]["end_time"] == pytest.approx(t0 + REJOIN)
    assert events[1]["start_time"] == pytest.approx(t0 + 7 * REJOIN)
