"""Sensors for continuous pushing: each takes frames at its own rate of simulated time and releases each frame
`latency_frames` frames later (a frame captured at t is seen at t + latency_frames / rate).

`poll(world)` is called by the loop at the control rate; it captures a frame when one is due and returns the
latest released `Measurement` (or None before the first). The world is only asked for what the sensor's
hardware would give: `world.time` and, by the truth-based sensors, `world.true_pose()` (the camera renders
`world.sim`, the laser casts rays in it).

- `PerfectSensor`: the true pose at every poll, no latency.
- `LaserSensor`: the laser scanner and tracker, one sweep (1 s) a frame.
- `MocapSensor`: the true pose plus Gaussian noise (mean and sd per axis, m, m, rad), at the camera's rate and
  latency; `camera_noise(shape)` gives the camera's noise as measured for a tag of that shape's size
  (benchmarks/camera_error.py), so a campaign can run the camera's error without rendering.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

from pushlab.geometry import Polygon, Pose
from pushlab.perception.camera_noise import MEASURED
from pushlab.perception.tag import tag_side

CAMERA_RATE = 30.0  # Hz of simulated time
SIDE_TIE = 1e-4  # m: measured tags' sides closer than this count as one side (the largest sd kept)


def camera_noise(shape: Polygon) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """The camera's error of one frame on `shape`, as `MocapSensor` takes it: zero mean (the measured means are
    within a tenth of the sd) and the sd of (x, y, theta) in m, m, rad, interpolated over the side of the shape's
    tag between the shapes measured (`pushlab.perception.camera_noise`; a small tag turns its heading much less
    surely), the nearest measured side's beyond them."""
    sides: dict[float, np.ndarray] = {}
    for _, side, *sd in MEASURED:
        key = next((k for k in sides if abs(k - side) < SIDE_TIE), side)
        sides[key] = np.maximum(sides.get(key, 0.0), sd)
    xs = sorted(sides)
    side = tag_side(shape)
    sd = tuple(float(np.interp(side, xs, [sides[x][k] for x in xs])) for k in range(3))
    return (0.0, 0.0, 0.0), sd


@dataclass(frozen=True)
class Measurement:
    """A perceived pose (world frame) and the simulated time (s) its frame was captured."""

    pose: Pose
    stamp: float


class RateSensor:
    """Frames at `rate` Hz, each released `latency_frames` frames after capture (see the module docstring)."""

    def __init__(self, rate: float = CAMERA_RATE, latency_frames: int = 1):
        if not (0.1 <= rate <= 1000.0) or latency_frames < 0:
            raise ValueError(f"sensor rate {rate} Hz or latency {latency_frames} frames out of range")
        self.rate, self.latency_frames = float(rate), int(latency_frames)
        self._next = None
        self._pending: deque[tuple[float, Measurement | None]] = deque()
        self.latest: Measurement | None = None

    @property
    def latency(self) -> float:
        """Seconds from capture to release."""
        return self.latency_frames / self.rate

    def capture(self, world) -> Pose | None:
        """The pose seen in one frame, or None when the frame shows no object."""
        raise NotImplementedError

    def poll(self, world) -> Measurement | None:
        now = world.time
        if self._next is None:
            self._next = now
        while now + 1e-9 >= self._next:  # one frame per period; the world steps finer than that
            pose = self.capture(world)
            seen = None if pose is None else Measurement(pose, now)
            self._pending.append((now + self.latency, seen))
            self._next += 1.0 / self.rate
        while self._pending and self._pending[0][0] <= now + 1e-9:
            _, seen = self._pending.popleft()
            if seen is not None:
                self.latest = seen
        return self.latest


class PerfectSensor(RateSensor):
    """The true pose at every poll (rate 1 kHz, no latency)."""

    def __init__(self):
        super().__init__(rate=1000.0, latency_frames=0)

    def capture(self, world) -> Pose:
        return world.true_pose()


class MocapSensor(RateSensor):
    """The true pose plus N(mean, sd) per axis (m, m, rad) from `rng`, at `rate` Hz with `latency_frames`;
    `noise` is (mean, sd), e.g. `camera_noise(shape)`."""

    def __init__(self, rng: np.random.Generator, noise, rate: float = CAMERA_RATE,
                 latency_frames: int = 1):
        super().__init__(rate, latency_frames)
        self.rng = rng
        self.mean, self.sd = (np.asarray(v, float) for v in noise)

    def capture(self, world) -> Pose:
        return Pose.from_array(world.true_pose().as_array() + self.mean + self.sd * self.rng.normal(size=3))


class LaserSensor(RateSensor):
    """The tilting laser (`pushlab.perception.scanner`) and the top-face tracker, one sweep a second: each fit is
    released when the next sweep starts (a second late). `start` is the tracker's first guess (world)."""

    def __init__(self, scanner, tracker, rng: np.random.Generator, start: Pose):
        super().__init__(rate=1.0, latency_frames=1)
        self.scanner, self.tracker, self.rng, self._last = scanner, tracker, rng, start

    def capture(self, world) -> Pose | None:
        fit = self.tracker.fit(self.scanner.scan(world.sim.model, world.sim.data, self.rng), self._last)
        if fit is not None:
            self._last = fit
        return fit
