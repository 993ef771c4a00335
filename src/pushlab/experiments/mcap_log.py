"""A run as MCAP with Foxglove's schemas (protobuf), so it opens in Foxglove: `pushlab demo --mcap FILE`.

Channels (every pose in the frame "world": the table top, m; headings as quaternions about z; log times
in the world's simulated time, ns):

| topic | schema | when |
|---|---|---|
| /goal | foxglove.PoseInFrame | once, at the start |
| /object/true, /object/perceived | foxglove.PoseInFrame | at the start and after each push |
| /object/predicted | foxglove.PoseInFrame | after each push (the planner's prediction) |
| /tip | foxglove.PosesInFrame | each push: the tip centre's start and end, oriented along the push |
| /outlines | foxglove.SceneUpdate | start, each push: true (green), perceived (blue), goal (grey) outlines |
| /scan | foxglove.PointCloud | after each push: the laser's hit points of the observation (x, y, z float32) |
| /belief | foxglove.PosesInFrame | after each push with an estimator: the particles' poses |

`pushlab.experiments.mcap_log.read_counts(PATH)` lists each channel's schema and message count.
"""

from __future__ import annotations

import math
from collections import Counter
from pathlib import Path

import numpy as np

from pushlab.errors import PushlabError
from pushlab.geometry import Polygon, Pose

FRAME = "world"
COLORS = {"true": (0.1, 0.7, 0.2, 1.0), "perceived": (0.2, 0.4, 0.9, 1.0), "goal": (0.5, 0.5, 0.5, 1.0)}


def require() -> None:
    """PushlabError naming the extra to install when the MCAP libraries are missing."""
    try:
        import foxglove_schemas_protobuf  # noqa: F401
        import mcap_protobuf.writer  # noqa: F401
    except ImportError as exc:
        raise PushlabError(f"--mcap needs the mcap extra: pip install 'pushlab[mcap]' ({exc})") from None


def _time(t_ns: int):
    from google.protobuf.timestamp_pb2 import Timestamp

    return Timestamp(seconds=t_ns // 1_000_000_000, nanos=t_ns % 1_000_000_000)


def _pose(x: float, y: float, yaw: float, z: float = 0.0):
    from foxglove_schemas_protobuf.Pose_pb2 import Pose as FgPose
    from foxglove_schemas_protobuf.Quaternion_pb2 import Quaternion
    from foxglove_schemas_protobuf.Vector3_pb2 import Vector3

    return FgPose(position=Vector3(x=float(x), y=float(y), z=float(z)),
                  orientation=Quaternion(x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2)))


class McapLog:
    """Writes one run to an MCAP file as it happens; `close()` finishes the file (its summary and index)."""

    def __init__(self, path: Path, shape: Polygon, goal: Pose, height: float = 0.0):
        from mcap_protobuf.writer import Writer

        self.path, self.shape, self.goal, self.height = Path(path), shape, goal, height
        self._file = open(self.path, "wb")  # noqa: SIM115  (closed by close())
        self._writer = Writer(self._file)
        self._write_pose("/goal", 0, goal)

    def start(self, t_ns: int, true: Pose, perceived: Pose) -> None:
        """The state before the first push."""
        self._write_pose("/object/true", t_ns, true)
        self._write_pose("/object/perceived", t_ns, perceived)
        self._write_outlines(t_ns, true, perceived)

    def push(self, t_ns: int, push: dict, true: Pose, perceived: Pose, predicted: Pose,
             scan: np.ndarray | None = None, particles: np.ndarray | None = None) -> None:
        """One push (a `PushRecord.push` dict: start m, direction rad, distance m) and what followed it."""
        from foxglove_schemas_protobuf.PosesInFrame_pb2 import PosesInFrame

        start, direction = np.asarray(push["start"], float), float(push["direction"])
        end = start + float(push["distance"]) * np.array([math.cos(direction), math.sin(direction)])
        self._writer.write_message("/tip", PosesInFrame(timestamp=_time(t_ns), frame_id=FRAME, poses=[
            _pose(*start, direction, self.height), _pose(*end, direction, self.height)]), log_time=t_ns,
            publish_time=t_ns)
        self._write_pose("/object/true", t_ns, true)
        self._write_pose("/object/perceived", t_ns, perceived)
        self._write_pose("/object/predicted", t_ns, predicted)
        self._write_outlines(t_ns, true, perceived)
        if scan is not None:
            self._write_scan(t_ns, np.asarray(scan, np.float32).reshape(-1, 3))
        if particles is not None:
            self._writer.write_message("/belief", PosesInFrame(timestamp=_time(t_ns), frame_id=FRAME, poses=[
                _pose(x, y, th) for x, y, th in np.asarray(particles, float)]), log_time=t_ns, publish_time=t_ns)

    def close(self) -> None:
        self._writer.finish()
        self._file.close()

    def _write_pose(self, topic: str, t_ns: int, pose: Pose) -> None:
        from foxglove_schemas_protobuf.PoseInFrame_pb2 import PoseInFrame

        self._writer.write_message(topic, PoseInFrame(timestamp=_time(t_ns), frame_id=FRAME,
                                                      pose=_pose(pose.x, pose.y, pose.theta)),
                                   log_time=t_ns, publish_time=t_ns)

    def _write_outlines(self, t_ns: int, true: Pose, perceived: Pose) -> None:
        from foxglove_schemas_protobuf.Color_pb2 import Color
        from foxglove_schemas_protobuf.LinePrimitive_pb2 import LinePrimitive
        from foxglove_schemas_protobuf.Point3_pb2 import Point3
        from foxglove_schemas_protobuf.SceneEntity_pb2 import SceneEntity
        from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate

        points = [Point3(x=float(x), y=float(y), z=self.height) for x, y in self.shape.vertices]
        entities = [SceneEntity(timestamp=_time(t_ns), frame_id=FRAME, id=name, lines=[LinePrimitive(
            type=LinePrimitive.LINE_LOOP, pose=_pose(p.x, p.y, p.theta), thickness=2.0, scale_invariant=True,
            points=points, color=Color(r=c[0], g=c[1], b=c[2], a=c[3]))])
            for name, p, c in (("true", true, COLORS["true"]), ("perceived", perceived, COLORS["perceived"]),
                               ("goal", self.goal, COLORS["goal"]))]
        self._writer.write_message("/outlines", SceneUpdate(entities=entities), log_time=t_ns, publish_time=t_ns)

    def _write_scan(self, t_ns: int, points: np.ndarray) -> None:
        from foxglove_schemas_protobuf.PackedElementField_pb2 import PackedElementField
        from foxglove_schemas_protobuf.PointCloud_pb2 import PointCloud

        f32 = PackedElementField.FLOAT32
        fields = [PackedElementField(name=n, offset=4 * i, type=f32) for i, n in enumerate("xyz")]
        self._writer.write_message("/scan", PointCloud(timestamp=_time(t_ns), frame_id=FRAME, pose=_pose(0, 0, 0),
                                                       point_stride=12, fields=fields, data=points.tobytes()),
                                   log_time=t_ns, publish_time=t_ns)


def read_counts(path) -> dict[str, tuple[str, int]]:
    """Each channel of an MCAP file: topic -> (schema name, message count), every message decoded."""
    from mcap.reader import make_reader
    from mcap_protobuf.decoder import DecoderFactory

    counts: Counter = Counter()
    schemas: dict[str, str] = {}
    with open(path, "rb") as f:
        for schema, channel, _message, _decoded in make_reader(f, decoder_factories=[DecoderFactory()]) \
                .iter_decoded_messages():
            counts[channel.topic] += 1
            schemas[channel.topic] = schema.name
    return {topic: (schemas[topic], n) for topic, n in sorted(counts.items())}
