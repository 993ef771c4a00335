"""The Panda pusher: model loading, IK, RRT approach, straight stroke, unwanted contacts."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from pushlab.errors import PushlabError
from pushlab.geometry import Pose
from pushlab.perception.scanner import LaserScanner
from pushlab.push import Push
from pushlab.world.arm.collision import ArmCollision
from pushlab.world.arm.model import PUSH_SITE, RETRACT_Q, load_panda_spec
from pushlab.world.arm.motion import plan_joint_path
from pushlab.world.arm.panda import PandaPusher, PandaSettings
from pushlab.world.arm.push import point_line_distance
from pushlab.world.arm.safety import ArmSafetyFilter
from pushlab.world.scene import SceneConfig, build_scene, compile_scene
from pushlab.world.sim import Sim

pytestmark = pytest.mark.timeout(300)


def make_world(config: SceneConfig, seed: int = 0):
    spec = build_scene(config)
    pusher = PandaPusher(seed=seed)
    pusher.attach(spec, config)
    sim = Sim(*compile_scene(spec))
    pusher.bind(sim)
    return sim, pusher


@pytest.fixture(scope="module")
def world():
    return make_world(SceneConfig.make("paper"))


def fk(model, q, index):
    """Push-point position and rotation at q, by MuJoCo's own kinematics on fresh data."""
    d = mujoco.MjData(model)
    d.qpos[index.qpos] = q
    mujoco.mj_kinematics(model, d)
    sid = model.site(PUSH_SITE).id
    return d.site_xpos[sid].copy(), d.site_xmat[sid].reshape(3, 3).copy()


def test_missing_model_is_one_clear_line(monkeypatch, tmp_path):
    monkeypatch.setenv("MENAGERIE_ROOT", str(tmp_path))
    with pytest.raises(PushlabError) as err:
        load_panda_spec()
    text = str(err.value)
    assert "\n" not in text
    assert "MENAGERIE_ROOT" in text and "franka_emika_panda" in text


def test_bad_settings_name_the_value():
    with pytest.raises(PushlabError, match="5"):
        PandaSettings(speed=5.0)
    with pytest.raises(PushlabError, match="max_tries"):
        PandaSettings(max_tries=0)


@pytest.mark.parametrize("x,y,yaw", [(-0.08, 0.0, 0.0), (0.15, 0.1, 0.6), (0.3, -0.12, -0.6), (0.05, 0.14, 0.0)])
def test_ik_reaches_pre_push_pose(world, x, y, yaw):
    sim, pusher = world
    target = np.array([x, y, 0.035])
    res = pusher.ik.solve(RETRACT_Q, target, yaw)
    assert res.ok
    pos, rot = fk(sim.model, res.q, pusher.index)
    assert np.linalg.norm(pos - target) < 2e-3
    assert math.acos(min(1.0, rot[2, 2])) < 0.03  # push-point frame z stays up
    reached_yaw = math.atan2(rot[1, 0], rot[0, 0])
    assert abs((reached_yaw - yaw + math.pi) % (2 * math.pi) - math.pi) < 0.4
    assert np.all(res.q >= pusher.index.lower) and np.all(res.q <= pusher.index.upper)


def test_rrt_path_is_collision_free_when_checked_densely(world):
    sim, pusher = world
    sim.set_box_pose(Pose(0.1, 0.0, 0.0))
    pusher.checker.set_world(sim.data.qpos)
    # From behind the box to in front of it: the straight joint-space line sweeps through the box.
    q_a = pusher.ik.solve(RETRACT_Q, [0.03, 0.0, 0.035], 0.0).q
    q_b = pusher.ik.solve(q_a, [0.17, 0.0, 0.035], math.pi).q
    plain = ArmCollision(sim.model, sim.box_geoms, clearance=0.0)
    plain.set_world(sim.data.qpos)
    assert plain.is_free(q_a) and plain.is_free(q_b)
    assert not plain.path_is_free(np.stack([q_a, q_b]), step=0.002)
    path = plan_joint_path(pusher.checker, q_a, q_b, np.random.default_rng(3), time_limit=20.0)
    assert path is not None and len(path) > 2
    assert np.allclose(path[0], q_a) and np.allclose(path[-1], q_b)
    assert plain.path_is_free(path, step=0.002)


def test_straight_push_stays_on_the_line_and_moves_the_box(world):
    sim, pusher = world
    pusher.park(sim)
    sim.set_box_pose(Pose(0.1, 0.0, 0.0))
    direction = math.radians(20)
    push = Push.planned([0.05, 0.0], direction, 0.05)
    plan = pusher.plan(sim, push)
    # The planned stroke, replayed densely by MuJoCo's kinematics, keeps to the line.
    qs = np.concatenate([np.linspace(a, b, 20) for a, b in zip(plan.stroke[:-1], plan.stroke[1:], strict=True)])
    pts = np.array([fk(sim.model, q, pusher.index)[0] for q in qs])
    assert np.max(point_line_distance(pts, plan.start, plan.end)) < pusher.settings.line_tol + 1e-4
    assert np.linalg.norm(pts[-1][:2] - push.end) < 2e-3
    # Executed through the actuators.
    track = []
    step = sim.step

    def recording_step(before=None):
        step(before)
        track.append(sim.data.site_xpos[pusher.index.site].copy())

    sim.step = recording_step
    try:
        fault = pusher.execute(sim, push)
    finally:
        del sim.step
    assert fault is None
    assert pusher.log[-1]["line_deviation"] < 0.01
    pose = sim.box_pose()
    moved = np.array([pose.x - 0.1, pose.y])
    assert 0.03 < moved @ push.unit < 0.07
    # The push point passed through the push's end, then the arm left the table region.
    track = np.array(track)
    assert np.min(np.linalg.norm(track[:, :2] - push.end, axis=1)) < 0.005
    assert np.linalg.norm(track[-1][:2] - [0.1, 0.0]) > 0.35


def test_retracted_arm_is_out_of_the_scanners_view(world):
    sim, pusher = world
    pusher.park(sim)
    sim.set_box_pose(Pose(0.1, 0.0, 0.0))
    scanner = LaserScanner(range_noise=0.0)
    vec = scanner.directions(0.5)
    geomid = np.zeros(len(vec), np.int32)
    dist = np.zeros(len(vec))
    # Every geom group: the arm's collision and visual geoms included.
    mujoco.mj_multiRay(sim.model, sim.data, scanner.position, vec.ravel(), None, 1, -1, geomid, dist, None,
                       len(vec), 5.0)
    arm_bodies = set(pusher.index.bodies.tolist())
    hit_arm = [g for g in geomid[dist >= 0] if sim.model.geom_bodyid[g] in arm_bodies]
    assert not hit_arm
    assert np.any(np.isin(geomid[dist >= 0], list(sim.box_hulls)))


def test_unwanted_contact_is_a_fault():
    # A box taller than the stylus reaches: the fingers run into its face during the stroke.
    sim, pusher = make_world(SceneConfig.make("paper", box_size=(0.10, 0.15, 0.22)))
    sim.set_box_pose(Pose(0.1, 0.0, 0.0))
    fault = pusher.execute(sim, Push.planned([0.05, 0.0], 0.0, 0.05))
    assert fault is not None and fault.startswith("unwanted contact")
    assert "\n" not in fault
    # The arm is retracted after the fault.
    assert np.linalg.norm(pusher.push_point(sim)[:2] - [0.1, 0.0]) > 0.3


def test_unreachable_push_is_a_planning_failure(world):
    sim, pusher = world
    pusher.park(sim)
    sim.set_box_pose(Pose(0.1, 0.0, 0.0))
    fault = pusher.execute(sim, Push((1.5, 0.9), 0.0, 0.05))
    assert fault is not None and fault.startswith("planning failure")


def test_arm_safety_filter():
    tall = SceneConfig.make("paper", box_size=(0.10, 0.15, 0.22))
    pose, push = Pose(0.1, 0.0, 0.0), Push.planned([0.05, 0.0], 0.0, 0.05)
    assert ArmSafetyFilter(SceneConfig.make("paper"))(pose, push)
    assert not ArmSafetyFilter(tall)(pose, push)
