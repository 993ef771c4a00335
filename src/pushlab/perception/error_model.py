"""The tracker's error model: how far one perceived pose (5 laser scans averaged) lies from the truth,
measured from the tracker (benchmarks/tracker_error.py); the particle filter's measurement density."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pushlab.geometry import angle_difference


@dataclass(frozen=True)
class TrackerErrorModel:
    """Independent Student-t errors of one perceived pose: scales (m, m, rad) and degrees of freedom."""

    scale: tuple[float, float, float]
    nu: float = 6.0

    def log_likelihood(self, poses: np.ndarray, seen: np.ndarray, order: int = 1) -> np.ndarray:
        """Log density (up to a constant) of seeing `seen` (3,) when the object is at each of poses (N, 3).
        Headings compare modulo the object's `order`-fold symmetry (the tracker reports any of the
        equivalent headings; a disc's not at all)."""
        d = np.asarray(seen, float) - poses
        d[:, 2] = angle_difference(d[:, 2], order)
        z = d / np.asarray(self.scale)
        return -0.5 * (self.nu + 1.0) * np.sum(np.log1p(z * z / self.nu), axis=1)

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """n error draws (n, 3)."""
        return rng.standard_t(self.nu, (n, 3)) * np.asarray(self.scale)


# Measured by benchmarks/tracker_error.py (200 poses each, seeds 0 and 1): sd x 5.7 / 5.0 mm,
# y 16.2 / 15.8 mm, theta 2.9 / 3.0 deg. The tracker also pulls headings toward the scan axes (seen
# theta about 0.9 of the true one within 20 degrees of them); that share, left unmodelled, is covered
# by the heavier tails (2.9 deg of scatter about the pull, 3.7 deg of spread in the model).
TRACKER_ERROR = TrackerErrorModel((0.0055, 0.016, math.radians(3.0)), nu=6.0)
