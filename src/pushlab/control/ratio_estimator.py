"""A light online estimator of the one parameter the pusher-slider's motion depends on most: the limit
surface's torque ratio c (m), through k = 1 / c^2.

Why this and not the particle filter: the filter (`pushlab.estimation`) moves 1000 particles through whole
pushes of the batched model, a few ms per update, at 1 Hz in the stop-and-look loop; at the camera's 30 Hz with
a 20 ms control period it cannot keep up, and most of what it tracks (mu_s, the mass) drops out of
quasi-static motion. What a fixed prior gets wrong in continuous pushing is mostly c: a too-small c turns the
object too fast in the model, and the linearised MPC then settles with a steady offset across the path. c is
observable from every frame pair: for the ellipsoid omega = (r x f) / c^2 with f the COF's velocity in the
object frame and r the contact point less the COF (on a straight edge -d n + s t), so over a window of frames

    delta_theta = k * phi,   phi = (r x n) dp_n + (r x t) dp_t   (m^2; on a straight edge -(d dp_t + s dp_n))

with dp the COF's displacement in the object frame at the window's middle, n, t and the moment arms at the
contact's mean place over the window (`PusherSlider.moment_arms`). A scalar
recursive least squares with forgetting estimates k from the windows where the tip touches and phi is large
enough to be seen above the camera's noise; k is kept within `BOUNDS` times the prior's.
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np

from pushlab.control.pusher_slider import PusherSlider
from pushlab.geometry import Pose, angle_difference

WINDOW = 0.2  # s between the two frames of one observation
FORGETTING = 0.98  # per observation (30 a second at the camera's rate: a memory of about 1.7 s)
MIN_PHI = 5e-5  # m^2: smaller windows are mostly noise (0.3 deg of heading noise against ~3 deg of turn)
PRIOR_SD = 0.3  # the prior's k is known to this fraction
NOISE_SD = 0.01  # rad, one window's heading residual (the camera's noise on two frames and model error)
BOUNDS = (0.25, 4.0)  # k within these multiples of the prior's


class RatioEstimator:
    """Recursive least squares on k = 1 / c^2 for `slider`'s edge (see the module docstring)."""

    def __init__(self, slider: PusherSlider):
        self.slider = slider
        self.k0 = 1.0 / slider.c**2
        self.k = self.k0
        self._p = (PRIOR_SD * self.k0) ** 2  # the estimate's variance, (1/m^2)^2
        self._frames: deque[tuple[float, Pose, float]] = deque()
        self.updates = 0

    def switch_edge(self, slider: PusherSlider) -> None:
        """Observe the pushing of another edge (`slider`) from now on, the estimate kept: c is the object's (its
        support about the centre of friction), not the edge's; the frames of the last edge are dropped."""
        self.slider = slider
        self._frames.clear()

    @property
    def c(self) -> float:
        return 1.0 / math.sqrt(self.k)

    def observe(self, stamp: float, pose: Pose, place: float, touching: bool) -> bool:
        """Add a frame (capture time s, perceived pose, contact place s m, whether the tip was on the edge);
        True when the estimate changed."""
        if self._frames and stamp <= self._frames[-1][0] + 1e-9:
            return False
        if not touching:
            self._frames.clear()
            return False
        self._frames.append((stamp, pose, place))
        while self._frames and self._frames[0][0] < stamp - WINDOW - 1e-9:
            self._frames.popleft()
        t1, first, s1 = self._frames[0]
        if stamp - t1 < WINDOW - 1e-6:
            return False
        sl = self.slider
        p1, p2 = first.to_world(sl.cof), pose.to_world(sl.cof)
        dtheta = float(angle_difference(pose.theta - first.theta))
        mid = Pose(0.0, 0.0, first.theta + 0.5 * dtheta)
        dp = mid.to_object(p2 - p1)  # the displacement in the mid-window object frame
        middle = 0.5 * (s1 + place)
        arm_n, arm_t = (float(v[0]) for v in sl.moment_arms(middle))
        phi = arm_n * float(dp @ sl.normal(middle)) + arm_t * float(dp @ sl.tangent(middle))
        if abs(phi) < MIN_PHI:
            return False
        x = phi / NOISE_SD  # the regression in units of the residual's sd
        gain = self._p * x / (FORGETTING + x * x * self._p)
        self.k = float(np.clip(self.k + gain * (dtheta / NOISE_SD - self.k * x), BOUNDS[0] * self.k0,
                               BOUNDS[1] * self.k0))
        self._p = (self._p - gain * x * self._p) / FORGETTING
        self.updates += 1
        return True
