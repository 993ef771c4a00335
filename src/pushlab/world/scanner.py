"""A tilting laser line scanner above the table edge, simulated with `mujoco.mj_multiRay`.

Geometry (world frame, m, rad): the scanner sits at `SCANNER_POS`, above the near
edge of the table (x = -0.5), looking along +x. One scan sweeps `n_lines` scan
lines, pitched down from `tilt_range[0]` to `tilt_range[1]`; each line is a fan
of `n_beams` beams across `fan` (total angle). Each scan starts the sweep at a
random phase within one line step, so successive scans sample different points.
Every range gets independent Gaussian noise of standard deviation `range_noise`
(m). Only geom group 0 (table, box hull) is seen; pushers park out of view.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from pushlab.errors import PushlabError

SCANNER_POS = (-0.5, 0.0, 0.6)  # m
TILT_RANGE = (math.radians(25.0), math.radians(65.0))  # rad, pitch below horizontal
FAN = math.radians(40.0)  # rad, total angle of one scan line
DEFAULT_RANGE_NOISE = 0.03  # m; set by the tracker's measured error (see tracker.py)


class LaserScanner:
    """Tilting line scanner; `scan(model, data, rng)` returns hit points (N, 3) in the world frame (m)."""

    def __init__(self, range_noise: float = DEFAULT_RANGE_NOISE, n_lines: int = 40, n_beams: int = 81,
                 tilt_range=TILT_RANGE, fan: float = FAN,
                 position=SCANNER_POS):
        if not (0.0 <= range_noise <= 0.2):
            raise PushlabError(f"range noise must be in [0, 0.2] m, got {range_noise}")
        if n_lines < 2 or n_beams < 2:
            raise PushlabError(f"a scan needs at least 2 lines and 2 beams, got {n_lines} x {n_beams}")
        self.range_noise = float(range_noise)
        self.n_lines, self.n_beams = int(n_lines), int(n_beams)
        self.tilt_range, self.fan = tuple(float(t) for t in tilt_range), float(fan)
        self.position = np.asarray(position, float)
        self._groups = np.array([1, 0, 0, 0, 0, 0], np.uint8)

    def directions(self, phase: float) -> np.ndarray:
        """Unit beam directions (n_lines * n_beams, 3); `phase` in [0, 1) shifts the tilt lines."""
        lo, hi = self.tilt_range
        step = (hi - lo) / (self.n_lines - 1)
        tilts = lo + step * (np.arange(self.n_lines) + phase - 0.5)
        pans = np.linspace(-self.fan / 2, self.fan / 2, self.n_beams)
        t, p = np.meshgrid(tilts, pans, indexing="ij")
        # A beam pans by p inside the line's plane, which is pitched down by t about the y axis.
        d = np.stack([np.cos(p) * np.cos(t), np.sin(p), -np.cos(p) * np.sin(t)], axis=-1)
        return d.reshape(-1, 3)

    def scan(self, model: mujoco.MjModel, data: mujoco.MjData, rng: np.random.Generator) -> np.ndarray:
        """One sweep: noisy hit points (N, 3), world frame (m); beams that hit nothing are dropped."""
        vec = self.directions(float(rng.uniform(0.0, 1.0)))
        n = len(vec)
        geomid = np.zeros(n, np.int32)
        dist = np.zeros(n)
        mujoco.mj_multiRay(model, data, self.position, vec.ravel(), self._groups, 1, -1, geomid, dist, None, n, 5.0)
        hit = dist >= 0
        ranges = dist[hit] + rng.normal(0.0, self.range_noise, int(hit.sum()))
        return self.position + ranges[:, None] * vec[hit]
