"""A tilting laser line scanner above the table edge, simulated with `mujoco.mj_multiRay`.

Geometry (world frame, m, rad): the scanner sits at `SCANNER_POS`, above the near
edge of the table (x = -0.5), looking along +x. One scan sweeps `n_lines` scan
lines, pitched down from `tilt_range[0]` to `tilt_range[1]`; each line is a fan
of `n_beams` beams across `fan` (total angle). Each scan starts the sweep at a
random phase within one line step, so successive scans sample different points.
Every range gets independent Gaussian noise of standard deviation `range_noise`
(m). The pointing has errors too, and the points are reported along the nominal
directions while the beams are cast along the true ones, as a real driver does, so the
error is the sensor's, not the object's (standard deviations, rad, Gaussian):
  - `tilt_jitter`, once per sweep: the tilting platform's encoder-to-laser timing
    (a 10 ms sync error at the PR2 tilt speed of about 1 rad/s is 0.6 deg);
  - `pan_jitter`, once per sweep: the head mount's sway about the vertical (the PR2's
    pan joint under its controller), an in-fan offset of the whole sweep;
  - `line_jitter`, once per scan line: the lines of a tilting laser are taken at
    different times (40 lines at 40 Hz), and each line's beam angles are reckoned
    from its own sync pulse; the UTM-30LX mirror turns at 14.4 deg/ms, so a 70 us
    timing jitter of a line's start is 1 deg of in-fan offset for that line.
    Lines offset differently skew the box's edges, which is most of the heading error.
Defaults: range noise 0.03 m, tilt 0.6 deg, pan 2.5 deg, line 1.0 deg. With the beam
model tracker (tracker.py) and 5 scans averaged they give 1.49 cm and 2.35 deg (thesis
3.1: 1-2 cm, 1-5 deg) with no bias; the range noise alone gives 0.10 cm and 0.65 deg.
Only geom group 0 (table, box hull) is seen; pushers park out of view.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from pushlab.errors import PushlabError

SCANNER_POS = (-0.5, 0.0, 0.6)  # m
TILT_RANGE = (math.radians(25.0), math.radians(65.0))  # rad, pitch below horizontal
FAN = math.radians(40.0)  # rad, total angle of one scan line
DEFAULT_RANGE_NOISE = 0.03  # m, the Hokuyo UTM-30LX data-sheet accuracy
# rad; per sweep (tilt, pan) and per scan line (line); set by the tracker's measured error (tracker.py)
DEFAULT_TILT_JITTER = math.radians(0.6)
DEFAULT_PAN_JITTER = math.radians(2.5)
DEFAULT_LINE_JITTER = math.radians(1.0)


def beam_directions(tilts, pans) -> np.ndarray:
    """Unit world directions (..., 3) of beams at in-fan angle `pans` (rad) in scan lines pitched down by `tilts`
    (rad) about the y axis (the same shapes): a beam pans by p inside its line's plane."""
    t, p = np.asarray(tilts, float), np.asarray(pans, float)
    return np.stack([np.cos(p) * np.cos(t), np.sin(p), -np.cos(p) * np.sin(t)], axis=-1)


def beam_angles(directions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The tilts and in-fan angles (rad, (N,) each) of unit `directions` (N, 3): `beam_directions` inverted."""
    d = np.asarray(directions, float).reshape(-1, 3)
    return np.arctan2(-d[:, 2], d[:, 0]), np.arcsin(np.clip(d[:, 1], -1.0, 1.0))


class LaserScanner:
    """Tilting line scanner; `scan(model, data, rng)` returns hit points (N, 3) in the world frame (m)."""

    def __init__(self, range_noise: float = DEFAULT_RANGE_NOISE, tilt_jitter: float = DEFAULT_TILT_JITTER,
                 pan_jitter: float = DEFAULT_PAN_JITTER, line_jitter: float = DEFAULT_LINE_JITTER,
                 n_lines: int = 40, n_beams: int = 81,
                 tilt_range=TILT_RANGE, fan: float = FAN,
                 position=SCANNER_POS):
        if not (0.0 <= range_noise <= 0.2):
            raise PushlabError(f"range noise must be in [0, 0.2] m, got {range_noise}")
        if n_lines < 2 or n_beams < 2:
            raise PushlabError(f"a scan needs at least 2 lines and 2 beams, got {n_lines} x {n_beams}")
        if not (0.0 <= tilt_jitter <= 0.1 and 0.0 <= pan_jitter <= 0.1):
            raise PushlabError(f"angle jitter must be in [0, 0.1] rad, got {tilt_jitter}, {pan_jitter}")
        self.range_noise = float(range_noise)
        self.tilt_jitter, self.pan_jitter = float(tilt_jitter), float(pan_jitter)
        self.line_jitter = float(line_jitter)
        self.n_lines, self.n_beams = int(n_lines), int(n_beams)
        self.tilt_range, self.fan = tuple(float(t) for t in tilt_range), float(fan)
        self.position = np.asarray(position, float)
        self._groups = np.array([1, 0, 0, 0, 0, 0], np.uint8)

    def directions(self, phase: float, tilt_offset: float = 0.0, pan_offset: float = 0.0) -> np.ndarray:
        """Unit beam directions (n_lines * n_beams, 3), world frame; `phase` in [0, 1) shifts the tilt
        lines; `tilt_offset` and `pan_offset` (rad) point the whole sweep off its nominal angles."""
        lo, hi = self.tilt_range
        step = (hi - lo) / (self.n_lines - 1)
        tilts = lo + step * (np.arange(self.n_lines) + phase - 0.5) + tilt_offset
        pans = np.linspace(-self.fan / 2, self.fan / 2, self.n_beams)
        t = np.repeat(tilts[:, None], self.n_beams, axis=1)
        p = np.broadcast_to(pans[None, :] + np.reshape(np.asarray(pan_offset, float), (-1, 1)), t.shape)
        return beam_directions(t, p).reshape(-1, 3)

    def scan(self, model: mujoco.MjModel, data: mujoco.MjData, rng: np.random.Generator) -> np.ndarray:
        """One sweep: noisy hit points (N, 3), world frame (m); beams that hit nothing are dropped."""
        phase = float(rng.uniform(0.0, 1.0))
        tilt_off, pan_off = rng.normal(0.0, 1.0, 2) * [self.tilt_jitter, self.pan_jitter]
        pan_off = pan_off + self.line_jitter * rng.normal(0.0, 1.0, self.n_lines)
        vec = self.directions(phase)  # where the driver says the beams point
        true = self.directions(phase, float(tilt_off), pan_off)  # where they really point
        n = len(vec)
        geomid = np.zeros(n, np.int32)
        dist = np.zeros(n)
        mujoco.mj_multiRay(model, data, self.position, true.ravel(), self._groups, 1, -1, geomid, dist, None, n, 5.0)
        hit = dist >= 0
        ranges = dist[hit] + rng.normal(0.0, self.range_noise, int(hit.sum()))
        return self.position + ranges[:, None] * vec[hit]
