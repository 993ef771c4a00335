"""A ROS robot behind the loop, through rosbridge (`roslibpy`): a world with the `World` protocol.

    from pushlab.world.ros import RosTopics, RosWorld
    world = RosWorld.connect("robot.local", 9090, shape=Polygon.box(0.10, 0.15), topics=RosTopics(mode="goal"))
    record = run_experiment(world, planner, GOAL, mean_params=prior.mean())

What goes over the bridge (every name and message type is a field of `RosTopics`):

- the object's pose comes in on `pose` (`geometry_msgs/Pose2D`: x m, y m, theta rad; or
  `geometry_msgs/PoseStamped`: the heading from the quaternion's yaw), world frame. `observe()` takes
  the first message received after the last push ended (a tracker that publishes at any rate works);
- a push goes out as a goal (`mode="goal"`): one `geometry_msgs/PoseArray` on `push` with two poses,
  the tip centre's start and end (world frame, m; both oriented along the push direction); the robot
  approaches, strokes, backs off and answers on `done`;
- or as a stream of twists (`mode="twist"`): a `PoseArray` with the start only (the approach, answered
  on `done`), then `geometry_msgs/Twist` on `cmd_vel` at `rate_hz` (linear x, y in m/s, world frame, at
  `speed`) for distance / speed seconds, a zero twist, then an empty `PoseArray` (back off and retract,
  answered on `done`);
- `done` (`std_msgs/String`): an empty `data` when the motion finished, else a one-line fault (an
  unwanted contact, no motion plan) that stops the loop. No answer within `timeout_s` is a fault too.

The robot has no ground truth: `true_pose()` is the latest pose received (the World protocol allows the
best estimate).
"""

from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass

from pushlab.errors import PushlabError
from pushlab.geometry import Polygon, Pose
from pushlab.push import Push

POSE_TYPES = ("geometry_msgs/Pose2D", "geometry_msgs/PoseStamped")
MODES = ("goal", "twist")


@dataclass(frozen=True)
class RosTopics:
    """Topic names, message types and the push mode of a `RosWorld` (SI units, world frame)."""

    pose: str = "/pushlab/object_pose"
    pose_type: str = "geometry_msgs/Pose2D"
    push: str = "/pushlab/push"  # geometry_msgs/PoseArray: [start, end] (goal), [start] or [] (twist)
    cmd_vel: str = "/pushlab/tip_cmd_vel"  # geometry_msgs/Twist, mode "twist" only
    done: str = "/pushlab/push_done"  # std_msgs/String: "" finished, else a fault
    frame_id: str = "world"
    mode: str = "goal"
    speed: float = 0.02  # m/s of the tip in mode "twist"
    rate_hz: float = 50.0  # twists per second in mode "twist"
    timeout_s: float = 60.0  # for a pose or a done answer

    def __post_init__(self):
        if self.pose_type not in POSE_TYPES:
            raise PushlabError(f"pose_type must be one of {', '.join(POSE_TYPES)}, got {self.pose_type!r}")
        if self.mode not in MODES:
            raise PushlabError(f"mode must be one of {', '.join(MODES)}, got {self.mode!r}")
        for name in ("speed", "rate_hz", "timeout_s"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise PushlabError(f"{name} must be a finite number > 0, got {value}")


def pose_of(message: dict, pose_type: str) -> Pose:
    """The pose (world frame, m, m, rad) in a Pose2D or PoseStamped message (as rosbridge's JSON)."""
    if pose_type == "geometry_msgs/Pose2D":
        return Pose(float(message["x"]), float(message["y"]), float(message["theta"]))
    p, q = message["pose"]["position"], message["pose"]["orientation"]
    yaw = math.atan2(2 * (q["w"] * q["z"] + q["x"] * q["y"]), 1 - 2 * (q["y"] ** 2 + q["z"] ** 2))
    return Pose(float(p["x"]), float(p["y"]), yaw)


def pose_message(x: float, y: float, yaw: float) -> dict:
    """A geometry_msgs/Pose at (x, y, 0) m turned yaw rad about z."""
    return {"position": {"x": float(x), "y": float(y), "z": 0.0},
            "orientation": {"x": 0.0, "y": 0.0, "z": math.sin(yaw / 2), "w": math.cos(yaw / 2)}}


class RosWorld:
    """The loop's world on a ROS robot through a rosbridge connection (a `roslibpy.Ros`, running)."""

    def __init__(self, client, shape: Polygon, topics: RosTopics | None = None):
        roslibpy = _roslibpy()

        self.shape, self.topics, self._client = shape, topics or RosTopics(), client
        t = self.topics
        self._pose_topic = roslibpy.Topic(client, t.pose, t.pose_type)
        self._push_topic = roslibpy.Topic(client, t.push, "geometry_msgs/PoseArray")
        self._done_topic = roslibpy.Topic(client, t.done, "std_msgs/String")
        self._twist_topic = roslibpy.Topic(client, t.cmd_vel, "geometry_msgs/Twist") if t.mode == "twist" else None
        self._lock = threading.Condition()
        self._poses: list[Pose] = []
        self._answers: list[str] = []
        self._fresh_from = 0  # observe() takes the first pose with this index: the first after a done
        self._pose_topic.subscribe(self._on_pose)
        self._done_topic.subscribe(self._on_done)
        self._push_topic.advertise()
        if self._twist_topic is not None:
            self._twist_topic.advertise()

    @classmethod
    def connect(cls, host: str, port: int, shape: Polygon, topics: RosTopics | None = None,
                timeout_s: float = 10.0) -> RosWorld:
        """Connect to the rosbridge server at ws://host:port and wrap it; PushlabError when it does not answer."""
        roslibpy = _roslibpy()

        client = roslibpy.Ros(host=host, port=port)
        try:
            client.run(timeout=timeout_s)
        except Exception as exc:  # roslibpy raises its own timeout or the transport's error
            raise PushlabError(f"no rosbridge server at ws://{host}:{port} within {timeout_s:g} s ({exc})") from None
        return cls(client, shape, topics)

    def close(self) -> None:
        """Unsubscribe, unadvertise and close the connection (the event loop keeps running for others)."""
        self._pose_topic.unsubscribe()
        self._done_topic.unsubscribe()
        self._push_topic.unadvertise()
        if self._twist_topic is not None:
            self._twist_topic.unadvertise()
        self._client.close()

    # ------------------------------------------------------------------ callbacks (the bridge's thread)

    def _on_pose(self, message: dict) -> None:
        pose = pose_of(message, self.topics.pose_type)
        with self._lock:
            self._poses.append(pose)
            self._lock.notify_all()

    def _on_done(self, message: dict) -> None:
        with self._lock:
            self._answers.append(str(message.get("data", "")))
            self._fresh_from = len(self._poses)  # the motion ended: later poses are fresh
            self._lock.notify_all()

    def _wait(self, ready) -> bool:
        with self._lock:
            return self._lock.wait_for(ready, timeout=self.topics.timeout_s)

    # ------------------------------------------------------------------ the World protocol

    def observe(self) -> Pose:
        """The first pose received on the pose topic since the last push ended (world frame, m, m, rad)."""
        if not self._wait(lambda: len(self._poses) > self._fresh_from):
            raise PushlabError(f"no pose on {self.topics.pose} within {self.topics.timeout_s:g} s")
        with self._lock:
            return self._poses[self._fresh_from]

    def true_pose(self) -> Pose:
        """No ground truth on a robot: the latest pose received (waits for the first)."""
        if not self._wait(lambda: bool(self._poses)):
            raise PushlabError(f"no pose on {self.topics.pose} within {self.topics.timeout_s:g} s")
        with self._lock:
            return self._poses[-1]

    def execute(self, push: Push) -> str | None:
        """Send one push (as a goal or a twist stream) and wait for the robot's answers; a fault or None."""
        start, end = push.start, push.end
        if self.topics.mode == "goal":
            fault = self._goal([pose_message(*start, push.direction), pose_message(*end, push.direction)])
        else:
            fault = self._goal([pose_message(*start, push.direction)]) or self._stream(push) or self._goal([])
        return fault

    def _goal(self, poses: list[dict]) -> str | None:
        with self._lock:
            asked = len(self._answers)
        self._push_topic.publish({"header": {"frame_id": self.topics.frame_id}, "poses": poses})
        if not self._wait(lambda: len(self._answers) > asked):
            return f"no answer on {self.topics.done} within {self.topics.timeout_s:g} s"
        with self._lock:
            return self._answers[asked] or None

    def _stream(self, push: Push) -> None:
        """Twists at rate_hz for distance / speed seconds (the last one shortened to land on the end), then zero."""
        t = self.topics
        steps = math.ceil(push.distance / t.speed * t.rate_hz - 1e-9)
        vx, vy = t.speed * math.cos(push.direction), t.speed * math.sin(push.direction)
        last = push.distance / t.speed * t.rate_hz - (steps - 1)  # fraction of the last period at speed
        for k in range(steps):
            scale = last if k == steps - 1 else 1.0
            self._twist_topic.publish(_twist(vx * scale, vy * scale))
            time.sleep(1.0 / t.rate_hz)
        self._twist_topic.publish(_twist(0.0, 0.0))
        return None


def _roslibpy():
    try:
        import roslibpy
    except ImportError as exc:
        raise PushlabError(f"the ROS adapter needs the ros extra: pip install 'pushlab[ros]' ({exc})") from None
    return roslibpy


def _twist(vx: float, vy: float) -> dict:
    return {"linear": {"x": float(vx), "y": float(vy), "z": 0.0}, "angular": {"x": 0.0, "y": 0.0, "z": 0.0}}
