"""`ModelWorld`: a world whose truth is a push model, for tests and quick demos (no MuJoCo)."""

from __future__ import annotations

import numpy as np

from pushlab.errors import PushlabError
from pushlab.geometry import Polygon, Pose
from pushlab.limits import check_rng
from pushlab.models import PushModel, get_model, predict
from pushlab.models.base import check_start_outside
from pushlab.params import ParamPrior, PhysicalParams
from pushlab.push import DEFAULT_TIP_RADIUS, Push, check_calibration_offset


class ModelWorld:
    """A world whose truth is a push model with hidden true parameters, for tests and quick demos.

    Observations add Gaussian noise (sigma_xy m, sigma_theta rad) to the true pose; every push lands
    displaced by `calibration_offset` (m, world frame) from where it was commanded.
    """

    def __init__(self, shape: Polygon, start: Pose, true_params: PhysicalParams, rng: np.random.Generator,
                 model: PushModel | None = None, sigma_xy: float = 0.0, sigma_theta: float = 0.0,
                 tip_radius: float = DEFAULT_TIP_RADIUS, calibration_offset=(0.0, 0.0)):
        if not (np.isfinite(sigma_xy) and sigma_xy >= 0 and np.isfinite(sigma_theta) and sigma_theta >= 0):
            raise PushlabError(f"sigma_xy and sigma_theta must be finite and >= 0 (m, rad), got {sigma_xy}, "
                               f"{sigma_theta}")
        if not isinstance(true_params, PhysicalParams):
            raise TypeError(f"true_params must be a PhysicalParams, got {type(true_params).__name__}")
        self.shape = shape
        self.calibration_offset = check_calibration_offset(calibration_offset)
        self._pose = start
        self.true_params = true_params
        self.rng = check_rng(rng)
        self.model = model or get_model("thesis")
        self.sigma_xy, self.sigma_theta = sigma_xy, sigma_theta
        self.tip_radius = tip_radius

    @classmethod
    def sample(cls, shape: Polygon, prior: ParamPrior, rng: np.random.Generator, **kwargs) -> ModelWorld:
        """A world with true parameters drawn from the prior and the start of 4.1.1 (x +-1 cm, y +-2 cm)."""
        params = prior.sample(check_rng(rng), 1).take(0)
        start = Pose(rng.uniform(-0.01, 0.01), rng.uniform(-0.02, 0.02), 0.0)
        return cls(shape, start, params, rng, **kwargs)

    def observe(self) -> Pose:
        noise = self.rng.normal(0.0, 1.0, 3) * [self.sigma_xy, self.sigma_xy, self.sigma_theta]
        return Pose.from_array(self._pose.as_array() + noise)

    def execute(self, push: Push) -> str | None:
        dx, dy = self.calibration_offset
        push = Push((push.start[0] + dx, push.start[1] + dy), push.direction, push.distance)
        # A push planned on a noisy pose may start overlapping the true box: back it off along
        # the push, as the tip would first touch the box there.
        try:
            check_start_outside(self.shape, self._pose, push, self.tip_radius)
        except ValueError:
            push = self._backed_off(push)
        out = predict(self.model, self.shape, self._pose, push, self.true_params, self.tip_radius)
        self._pose = out[0]
        return None

    def _backed_off(self, push: Push) -> Push:
        start = np.asarray(push.start, float)
        for back in np.arange(0.005, 0.5, 0.005):
            moved = start - back * push.unit
            local = self._pose.to_object(moved)
            if float(self.shape.signed_distance(local)) >= self.tip_radius:
                return Push((float(moved[0]), float(moved[1])), push.direction, push.distance + float(back))
        raise RuntimeError("could not back the push out of the object")

    def true_pose(self) -> Pose:
        return self._pose
