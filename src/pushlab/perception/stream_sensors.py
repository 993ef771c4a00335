"""Sensors for continuous pushing: each takes frames at its own rate of simulated time and releases each frame
`latency_frames` frames later (a frame captured at t is seen at t + latency_frames / rate).

`poll(world)` is called by the loop at the control rate; it captures a frame when one is due and returns the
latest released `Measurement` (or None before the first). The world is only asked for what the sensor's
hardware would give: `world.time` and, by the truth-based sensors, `world.true_pose()` (the camera renders
`world.sim`, the laser casts rays in it).

- `PerfectSensor`: the true pose at every poll, no latency.
- `LaserSensor`: the laser scanner and tracker, one sweep (1 s) a frame.
- `MocapSensor`: the true pose plus Gaussian noise (mean and sd per axis, m, m, rad), at the camera's rate and
  latency; its default noise is the camera's, measured (`CAMERA_NOISE`, benchmarks/camera_error.py), so a
  campaign can run the camera's error without rendering.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from pushlab.geometry import Pose

CAMERA_RATE = 30.0  # Hz of simulated time
# The camera's error of one frame, mean and sd of (x, y, theta) in m, m, rad: benchmarks/camera_error.py measures
# (box:0.10x0.15, 30 poses, seed 0) means within 0.05 mm and 0.04 deg, sd 0.25 mm, 0.22 mm and 0.23 deg; the model
# rounds the sd up (x2 in position) to cover the other shapes (the triangles' heading sd is 1.2 deg: give their
# runs `noise` of their own row).
CAMERA_NOISE = ((0.0, 0.0, 0.0), (0.0005, 0.0005, math.radians(0.3)))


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
    """The true pose plus N(mean, sd) per axis (m, m, rad) from `rng`, at `rate` Hz with `latency_frames`."""

    def __init__(self, rng: np.random.Generator, noise=CAMERA_NOISE, rate: float = CAMERA_RATE,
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
