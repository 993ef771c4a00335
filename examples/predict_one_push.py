"""Predict one push with each model: where the box ends and the contact modes on the way.

The box (0.10 m along its x, 0.15 m along y) rests at the world origin; the tip centre moves from
(-0.10, 0) to (-0.01, 0) m, straight into the middle of its -x edge, then a push 2 cm off centre.
"""

import math

from pushlab import Polygon, Pose, Push
from pushlab.models import get_model, predict
from pushlab.params import ParamPrior

box = Polygon.box(0.10, 0.15)
params = ParamPrior.for_shape(box).mean()  # Table 4.2's prior mean: mu_s 0.35, mu_p 0.6, tau 0.5, mass 0.3 kg
for offset in (0.0, 0.02):
    push = Push(start=(-0.10, offset), direction=0.0, distance=0.09)  # world frame, m and rad
    for name in ("thesis", "limit-surface"):
        pose, modes = predict(get_model(name), box, Pose(0.0, 0.0, 0.0), push, params)
        print(f"offset {offset:.2f} m, {name:13s}: x {pose.x:.4f} m, y {pose.y:.4f} m, "
              f"theta {math.degrees(pose.theta):6.2f} deg; modes {' > '.join(modes)}")
