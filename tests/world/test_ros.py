"""The ROS adapter against a fake rosbridge server: a websocket server speaking rosbridge's JSON protocol
(advertise, subscribe, publish) with a fake robot behind it whose truth is a ModelWorld. The loop runs
through roslibpy exactly as it would against a robot."""

import json
import math
import threading

import numpy as np
import pytest
from websockets.sync.server import serve

from pushlab.control import GOAL, run_experiment
from pushlab.errors import PushlabError
from pushlab.geometry import Polygon, Pose
from pushlab.params import ParamPrior
from pushlab.planning import Planner, PlannerConfig
from pushlab.push import Push
from pushlab.world import ModelWorld
from pushlab.world.ros import RosTopics, RosWorld, pose_message, pose_of

BOX = Polygon.box(0.10, 0.15)


class FakeRosbridge:
    """A rosbridge server in a thread: topics routed between clients, and a robot on the push topics.

    The robot answers a goal ([start, end]) by pushing its ModelWorld, a twist stream by integrating the
    twists at the declared rate; after each motion it publishes "" on done and then the perceived pose."""

    def __init__(self, topics: RosTopics, world: ModelWorld):
        self.topics, self.world = topics, world
        self.subscribers: dict[str, list] = {}
        self.ops: list[str] = []
        self.pushes: list[Push] = []
        self._approach = None
        self._travel = np.zeros(2)
        self.fault = ""  # what the robot answers on done after a push ("" = finished)
        self._lock = threading.Lock()
        self.server = serve(self._handler, "127.0.0.1", 0)
        self.port = self.server.socket.getsockname()[1]
        threading.Thread(target=self.server.serve_forever, daemon=True).start()

    def close(self):
        self.server.shutdown()

    def _send(self, topic: str, msg: dict):
        for conn in list(self.subscribers.get(topic, [])):
            conn.send(json.dumps({"op": "publish", "topic": topic, "msg": msg}))

    def _handler(self, conn):
        for text in conn:
            m = json.loads(text)
            with self._lock:
                self.ops.append(m["op"])
                if m["op"] == "subscribe":
                    self.subscribers.setdefault(m["topic"], []).append(conn)
                    if m["topic"] == self.topics.pose:  # a latched pose, as a tracker node would have one
                        self._publish_pose(conn)
                elif m["op"] == "unsubscribe":
                    self.subscribers[m["topic"]] = [c for c in self.subscribers.get(m["topic"], []) if c is not conn]
                elif m["op"] == "publish":
                    self._send(m["topic"], m["msg"])
                    self._robot(m["topic"], m["msg"])

    def _publish_pose(self, conn=None):
        p = self.world.observe()
        if self.topics.pose_type == "geometry_msgs/Pose2D":
            msg = {"x": p.x, "y": p.y, "theta": p.theta}
        else:
            msg = {"header": {"frame_id": "world"}, "pose": pose_message(p.x, p.y, p.theta)}
        for c in [conn] if conn else self.subscribers.get(self.topics.pose, []):
            c.send(json.dumps({"op": "publish", "topic": self.topics.pose, "msg": msg}))

    def _robot(self, topic: str, msg: dict):
        t = self.topics
        if topic == t.cmd_vel:
            self._travel += np.array([msg["linear"]["x"], msg["linear"]["y"]]) / t.rate_hz
            return
        if topic != t.push:
            return
        poses = [(p["position"]["x"], p["position"]["y"]) for p in msg["poses"]]
        if len(poses) == 2:  # a goal: the whole push
            self._move(Push.from_points(*poses))
        elif len(poses) == 1:  # the approach of a twist stream
            self._approach, self._travel = np.array(poses[0]), np.zeros(2)
            self._send(t.done, {"data": ""})
            return
        else:  # the stream ended: push along the integrated travel
            self._move(Push.from_points(self._approach, self._approach + self._travel))
        self._send(t.done, {"data": self.fault})
        self._publish_pose()

    def _move(self, push: Push):
        self.pushes.append(push)
        self.world.execute(push)


def loop_through_bridge(topics: RosTopics, seed: int, fault: str = ""):
    prior = ParamPrior.table_4_2(0.10)
    truth = ModelWorld.sample(BOX, prior, np.random.default_rng(seed), sigma_xy=0.003, sigma_theta=math.radians(1))
    bridge = FakeRosbridge(topics, truth)
    bridge.fault = fault
    try:
        world = RosWorld.connect("127.0.0.1", bridge.port, BOX, topics)
        planner = Planner(BOX, prior, PlannerConfig(method="sampling", cost="distance"), rng=np.random.default_rng(1))
        record = run_experiment(world, planner, GOAL, mean_params=prior.mean())
        world.close()
    finally:
        bridge.close()
    return record, bridge, truth


@pytest.mark.parametrize("pose_type", ["geometry_msgs/Pose2D", "geometry_msgs/PoseStamped"])
def test_loop_reaches_the_goal_through_rosbridge_with_goals(pose_type):
    topics = RosTopics(pose="/tracker/box", pose_type=pose_type, push="/arm/push_goal", done="/arm/done",
                       timeout_s=20)
    record, bridge, truth = loop_through_bridge(topics, seed=0)
    assert record.fault is None and record.reached
    # every push the planner made crossed the bridge as the goal [start, end], and the robot made it
    assert len(bridge.pushes) == len(record.pushes) >= 1
    for sent, rec in zip(bridge.pushes, record.pushes, strict=True):
        assert np.allclose(sent.start, rec.push["start"], atol=1e-9)
        assert sent.distance == pytest.approx(rec.push["distance"], abs=1e-9)
    assert {"subscribe", "advertise", "publish"} <= set(bridge.ops)
    true = truth.true_pose()
    assert math.hypot(true.x - GOAL.x, true.y - GOAL.y) < 0.05


def test_loop_through_rosbridge_with_a_twist_stream():
    topics = RosTopics(mode="twist", speed=1.0, rate_hz=100.0, timeout_s=20)
    record, bridge, _ = loop_through_bridge(topics, seed=1)
    assert record.fault is None and len(record.pushes) >= 1
    # the robot integrated the streamed twists into the same push (a twist per 1 cm, the last shortened)
    for sent, rec in zip(bridge.pushes, record.pushes, strict=True):
        assert sent.distance == pytest.approx(rec.push["distance"], abs=1e-9)
        assert sent.direction == pytest.approx(rec.push["direction"], abs=1e-9)
    assert bridge.ops.count("publish") > 3 * len(record.pushes)


def test_a_fault_from_the_robot_stops_the_loop():
    record, bridge, _ = loop_through_bridge(RosTopics(timeout_s=20), seed=0, fault="unwanted contact: the wrist")
    assert record.fault == "unwanted contact: the wrist" and len(record.pushes) == len(bridge.pushes) == 1


def test_pose_stamped_yaw_round_trips():
    for yaw in np.linspace(-3.1, 3.1, 9):
        p = pose_of({"pose": pose_message(0.1, -0.2, yaw)}, "geometry_msgs/PoseStamped")
        assert (p.x, p.y) == (0.1, -0.2) and p.theta == pytest.approx(yaw, abs=1e-12)
    assert pose_of({"x": 1, "y": 2, "theta": 0.5}, "geometry_msgs/Pose2D") == Pose(1.0, 2.0, 0.5)


def test_bad_topics_and_no_server_are_one_clear_error():
    with pytest.raises(PushlabError, match="mode must be one of goal, twist"):
        RosTopics(mode="stream")
    with pytest.raises(PushlabError, match="pose_type must be one of"):
        RosTopics(pose_type="nav_msgs/Odometry")
    with pytest.raises(PushlabError, match="rate_hz must be a finite number > 0"):
        RosTopics(rate_hz=0)
    with pytest.raises(PushlabError, match="no rosbridge server at ws://127.0.0.1:9"):
        RosWorld.connect("127.0.0.1", 9, BOX, timeout_s=1)
