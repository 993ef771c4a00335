"""World(pusher="panda") end to end: observe, execute, faults."""

from __future__ import annotations

import mujoco
import pytest

from pushlab.geometry import Polygon, Pose, pose_distance
from pushlab.obstacles import Layout, Obstacle
from pushlab.push import Push
from pushlab.world.arm.panda import PandaPusher
from pushlab.world.world import World

pytestmark = pytest.mark.timeout(300)


def test_world_with_the_panda_pushes_the_box():
    world = World(pusher="panda", seed=1, start_pose=Pose(0.0, 0.0, 0.0), actuation_noise=False)
    assert isinstance(world.pusher, PandaPusher)
    seen = world.observe()
    assert pose_distance(seen, world.true_pose()) < 0.05
    assert world.execute(Push.planned([-0.05, 0.0], 0.0, 0.04)) is None
    after = world.true_pose()
    assert 0.03 < after.x < 0.055 and abs(after.y) < 0.01
    assert pose_distance(world.observe(), after) < 0.05
    # A push the arm cannot reach is a planning fault, and the world goes on.
    fault = world.execute(Push((1.2, 1.0), 0.0, 0.05))
    assert fault is not None and fault.startswith("planning failure")
    assert pose_distance(world.true_pose(), after) < 1e-3


def test_the_panda_pushes_a_non_convex_outline_by_its_concave_edge():
    # A U open towards -x: the stylus enters the 4 cm wide slot and pushes the slot's bottom (x = 0), its arm
    # clear of the U's walls (approach and stroke are checked against the real outline's prisms).
    u = Polygon([[-0.05, 0.05], [-0.05, 0.02], [0.0, 0.02], [0.0, -0.02], [-0.05, -0.02], [-0.05, -0.05],
                 [0.05, -0.05], [0.05, 0.05]], name="u")
    world = World(pusher="panda", seed=2, shape=u, perception="perfect", actuation_noise=False)
    assert world.execute(Push.planned([0.0, 0.0], 0.0, 0.03)) is None
    after = world.true_pose()
    assert 0.02 < after.x < 0.04 and abs(after.y) < 0.01


def test_every_panda_link_collides_with_obstacles_and_its_contacts_are_recorded():
    probe = World(pusher="panda", seed=1, actuation_noise=False)
    tip = probe.sim.data.site("panda/push_point").xpos.copy()
    # A tall post where the stylus hangs at rest: the stylus (on the hand) and the fingers stand in it.
    post = Layout([Obstacle("cylinder", (float(tip[0]), float(tip[1])), (0.03,), height=0.5)])
    world = World(pusher="panda", seed=1, actuation_noise=False, obstacles=post)
    m, d = world.sim.model, world.sim.data
    (ob,) = [g for g in range(m.ngeom) if m.geom(g).name == "obstacle0"]
    links = {}
    for g in range(m.ngeom):
        body = m.body(m.geom_bodyid[g]).name
        if body.startswith("panda/") and (m.geom_contype[g] or m.geom_conaffinity[g]):
            links.setdefault(body, []).append(bool(m.geom_contype[g] & m.geom_conaffinity[ob]
                                                   or m.geom_contype[ob] & m.geom_conaffinity[g]))
    assert {f"panda/link{i}" for i in range(8)} | {"panda/hand"} <= set(links)
    assert all(all(v) for v in links.values())  # every collision geom of every link meets an obstacle
    mujoco.mj_forward(m, d)
    world.contact_monitor(world.sim)
    bodies = {e["body"] for e in world.obstacle_contacts()}
    assert "panda/hand" in bodies
    assert all(e["peak_force"] >= 0.0 and e["obstacle"] == "obstacle0" for e in world.obstacle_contacts())
