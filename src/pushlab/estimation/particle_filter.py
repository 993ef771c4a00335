"""The belief: a particle filter over the object's pose, its physical parameters and the pusher's
calibration offset (thesis 5.1.1 and 5.1.2), updated from every push the loop sees.

A particle is (pose x, y, theta in the world frame; mu_s, mu_p, tau, mass, cof_x, cof_y as in
`pushlab.params`; offset_x, offset_y). The offset is where the pusher's tip really went minus where it
was commanded (m, world frame), constant over an experiment, the same quantity as the world's
`calibration_offset`.

- Start (`initialize`): poses are the first scan minus draws of the tracker's error, parameters are
  drawn from the prior, offsets from N(0, offset_sd) clipped to +-offset_limit.
- Motion update (`predict`): every particle makes the commanded push displaced by its own offset and
  perturbed by the world's actuation noise (start 2 mm per axis, direction 1 degree), through the batched
  push model in one call with its own parameters; then the model's own error is added: Gaussian pose
  noise of sd `model_xy + model_xy_frac * |displacement|` (m) and `model_theta + model_theta_frac *
  |turn|` (rad). A push that would start inside a particle's object is started further back along its
  line, as the real tip runs up to the object from behind its start.
- Measurement update (`update`): weights times the tracker's error density, independent Student-t per
  axis, headings compared modulo the object's rotational symmetry (TRACKER_ERROR, measured from the
  tracker with benchmarks/tracker_error.py: one observe() of 5 scans errs by sd 5.0-5.7 mm in x,
  15.8-16.2 mm in y, 2.7-3.0 deg in theta, correlations <= 0.19, near-Gaussian tails; nu = 6 gives
  heavier tails and a 22 % wider spread than measured, so the filter is not overconfident when the
  scan misses).
- Resampling: systematic, when the effective sample size falls below `resample_ess` x N; then the
  parameters and offsets are jittered by the Liu-West kernel (shrink by a = sqrt(1 - h^2) toward the
  weighted mean, add N(0, h^2 var)), which keeps their spread while letting them move, and reflected
  into the prior's bounds; poses get `pose_jitter`.

Pure numpy plus the batched model: no MuJoCo here, so it is tested on the ModelWorld, where the truth
is known exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from pushlab.errors import PushlabError
from pushlab.geometry import DISC_ORDER, Polygon, Pose, angle_difference, pose_distance, to_object_frames, wrap_angle
from pushlab.limits import MAX_PARTICLES, check_count, check_rng
from pushlab.models import PushModel
from pushlab.params import PARAM_NAMES, ParamPrior, PhysicalParams
from pushlab.perception.error_model import TRACKER_ERROR, TrackerErrorModel
from pushlab.push import DEFAULT_TIP_RADIUS, DIRECTION_NOISE, START_NOISE, Push

OFFSET_NAMES = ("offset_x", "offset_y")
STATE_NAMES = PARAM_NAMES + OFFSET_NAMES
ESTIMATORS = ("none", "filter")


@dataclass(frozen=True)
class FilterConfig:
    """Settings of the particle filter (units in the names; see the module docstring)."""

    particles: int = 1000
    offset_sd: float = 0.01  # m, prior standard deviation of each calibration-offset axis
    offset_limit: float = 0.03  # m, the offset prior's bound
    start_noise: float = START_NOISE  # m, actuation noise of the push start, per axis
    direction_noise: float = DIRECTION_NOISE  # rad, actuation noise of the push direction
    model_xy: float = 0.002  # m, the model's own position error per push
    model_xy_frac: float = 0.1  # of the particle's displacement
    model_theta: float = math.radians(1.0)  # rad, the model's own rotation error per push
    model_theta_frac: float = 0.2  # of the particle's turn
    resample_ess: float = 0.5
    jitter: float = 0.15  # Liu-West kernel width h
    pose_jitter: tuple[float, float] = (0.001, math.radians(0.3))  # m, rad, after resampling
    stop_probability: float = 0.85  # termination: posterior P(distance < tolerance) at least this (the loop)
    tracker: TrackerErrorModel = field(default=TRACKER_ERROR)

    def __post_init__(self):
        check_count(self.particles, "FilterConfig.particles (the filter needs at least 10)", 10, MAX_PARTICLES)
        if not 0.0 < self.stop_probability < 1.0:
            raise PushlabError(f"stop probability must be in (0, 1), got {self.stop_probability}")
        if not 0.0 < self.resample_ess <= 1.0 or not 0.0 <= self.jitter < 1.0:
            raise PushlabError("resample_ess must be in (0, 1] and jitter in [0, 1)")


@dataclass
class BeliefSamples:
    """Draws from the posterior: poses (n, 3) world frame, parameters (arrays (n,)), offsets (n, 2) m."""

    poses: np.ndarray
    params: PhysicalParams
    offsets: np.ndarray


def run_up_starts(shape: Polygon, poses: np.ndarray, starts: np.ndarray, directions: np.ndarray,
                  distances: np.ndarray, tip_radius: float) -> tuple[np.ndarray, np.ndarray]:
    """Starts (B, 2) and distances (B,) with every tip that would start overlapping its object (poses
    (B, 3)) moved back along its push line until clear, the stroke lengthened by as much: the real tip
    runs up to the object from behind its start, so the push still meets the object where it is."""
    starts, distances = starts.copy(), distances.copy()
    idx = np.arange(len(starts))
    for _ in range(8):  # each pass backs the still-overlapping tips off by their depth and 2 mm
        gap = shape.signed_distance(to_object_frames(poses[idx], starts[idx])) - tip_radius
        short = gap < 1e-6
        if not np.any(short):
            break
        idx, back = idx[short], -gap[short] + 0.002
        starts[idx] -= back[:, None] * np.stack([np.cos(directions[idx]), np.sin(directions[idx])], axis=1)
        distances[idx] += back
    return starts, distances


class ParticleFilter:
    """The belief over (pose, parameters, calibration offset); see the module docstring.

    shape: the object's outline (object frame); prior: the parameter prior; model: the batched push
    model of the motion update; rng: the filter's own randomness.
    """

    def __init__(self, shape: Polygon, prior: ParamPrior, model: PushModel, config: FilterConfig | None = None,
                 rng: np.random.Generator | None = None, tip_radius: float = DEFAULT_TIP_RADIUS):
        self.shape, self.prior, self.model = shape, prior, model
        self.config = config or FilterConfig()
        self.rng = check_rng(rng) if rng is not None else np.random.default_rng(0)
        self.tip_radius = tip_radius
        self._low = np.array([float(getattr(prior.low, n)) for n in PARAM_NAMES]
                             + [-self.config.offset_limit] * 2)
        self._high = np.array([float(getattr(prior.high, n)) for n in PARAM_NAMES]
                              + [self.config.offset_limit] * 2)
        self.poses = np.zeros((0, 3))
        self.states = np.zeros((0, len(STATE_NAMES)))  # parameters then offsets, one row per particle
        self.weights = np.zeros(0)

    # -- the filter's steps -------------------------------------------------------------------------
    def initialize(self, seen: Pose) -> None:
        """Particles from the first perceived pose (world frame) and the priors; equal weights."""
        n, cfg = self.config.particles, self.config
        self.poses = seen.as_array() - cfg.tracker.sample(self.rng, n)
        self.poses[:, 2] = wrap_angle(self.poses[:, 2])
        params = self.prior.sample(self.rng, n)
        offsets = np.clip(self.rng.normal(0.0, cfg.offset_sd, (n, 2)), -cfg.offset_limit, cfg.offset_limit)
        self.states = np.column_stack([np.asarray(getattr(params, name), float) for name in PARAM_NAMES] + [offsets])
        self.weights = np.full(n, 1.0 / n)

    def predict(self, push: Push) -> None:
        """Motion update: every particle makes `push` (commanded, world frame) with its own offset,
        actuation noise and parameters; then the model's own error is added."""
        self._require_particles()
        n, cfg = len(self.poses), self.config
        starts = np.asarray(push.start, float) + self.states[:, -2:] + self.rng.normal(0.0, cfg.start_noise, (n, 2))
        dirs = push.direction + self.rng.normal(0.0, cfg.direction_noise, n)
        starts, dists = run_up_starts(self.shape, self.poses, starts, dirs, np.full(n, push.distance),
                                      self.tip_radius)
        out = self.model.rollout(self.shape, self.poses, starts, dirs, dists, self.particle_params(),
                                 self.tip_radius)
        moved = np.hypot(*(out.poses[:, :2] - self.poses[:, :2]).T)
        turned = np.abs(wrap_angle(out.poses[:, 2] - self.poses[:, 2]))
        sd_xy = cfg.model_xy + cfg.model_xy_frac * moved
        sd_theta = cfg.model_theta + cfg.model_theta_frac * turned
        noise = self.rng.normal(0.0, 1.0, (n, 3)) * np.column_stack([sd_xy, sd_xy, sd_theta])
        self.poses = out.poses + noise
        self.poses[:, 2] = wrap_angle(self.poses[:, 2])

    def update(self, seen: Pose) -> None:
        """Measurement update by the tracker's error model; resample when the sample size falls."""
        self._require_particles()
        logw = np.log(np.maximum(self.weights, 1e-300)) + self.config.tracker.log_likelihood(
            self.poses, seen.as_array(), self.shape.symmetry_order)
        w = np.exp(logw - logw.max())
        self.weights = w / w.sum()
        # Equivalent headings of a symmetric object are one pose: keep every particle's heading in the
        # class nearest the mean, so the cloud stays one cloud.
        heading = self.mean_pose().theta
        self.poses[:, 2] = heading + angle_difference(self.poses[:, 2] - heading, self._heading_order())
        if self.effective_sample_size() < self.config.resample_ess * len(self.weights):
            self._resample()

    # -- what the loop and the planner read -------------------------------------------------------
    def effective_sample_size(self) -> float:
        return float(1.0 / np.sum(self.weights**2))

    def particle_params(self) -> PhysicalParams:
        """The particles' physical parameters as arrays (N,)."""
        return PhysicalParams(**{name: self.states[:, i].copy() for i, name in enumerate(PARAM_NAMES)})

    def mean_pose(self) -> Pose:
        """The posterior mean pose (world frame), the angle averaged on the circle modulo the object's
        rotational symmetry (an n-fold symmetric object's equivalent headings count as one)."""
        w, theta = self.weights, self.poses[:, 2]
        order = self._heading_order()
        anchor = float(theta[int(np.argmax(w))])
        mean = math.atan2(float(w @ np.sin(order * theta)), float(w @ np.cos(order * theta))) / order
        heading = anchor + float(angle_difference(mean - anchor, order))
        return Pose(float(w @ self.poses[:, 0]), float(w @ self.poses[:, 1]), float(wrap_angle(heading)))

    def pose_sd(self) -> np.ndarray:
        """Posterior standard deviations (m, m, rad) of x, y and the angle about its mean (modulo the
        symmetry)."""
        w, mean = self.weights, self.mean_pose().as_array()
        d = self.poses - mean
        d[:, 2] = angle_difference(d[:, 2], self._heading_order())
        return np.sqrt(w @ (d * d))

    def probability_within(self, goal: Pose, tolerance: float) -> float:
        """Posterior probability that the object is within `tolerance` of `goal` (pose distance, 4.3.2, headings
        modulo the object's rotational symmetry)."""
        near = pose_distance(self.poses, goal.as_array(), self.shape.symmetry_order) < tolerance
        return float(self.weights @ near)

    def sample(self, n: int, rng: np.random.Generator) -> BeliefSamples:
        """n joint draws (pose, parameters, offset) from the posterior, by systematic resampling."""
        self._require_particles()
        idx = _systematic(self.weights, n, rng)
        states = self.states[idx]
        params = PhysicalParams(**{name: states[:, i].copy() for i, name in enumerate(PARAM_NAMES)})
        return BeliefSamples(self.poses[idx].copy(), params, states[:, -2:].copy())

    def summary(self) -> dict:
        """The belief as a record: pose mean and sd, parameter and offset means and sds."""
        mean = self.weights @ self.states
        sd = np.sqrt(self.weights @ (self.states - mean) ** 2)
        return {"pose": self.mean_pose().as_array().tolist(), "pose_sd": self.pose_sd().tolist(),
                "params": {name: float(v) for name, v in zip(STATE_NAMES, mean, strict=True)},
                "params_sd": {name: float(v) for name, v in zip(STATE_NAMES, sd, strict=True)}}

    # -- internals ------------------------------------------------------------------------------------
    def _heading_order(self) -> int:
        """The symmetry order headings are averaged with: the shape's, or 1 for a disc (whose heading is
        not observed at all, so the plain circular mean of the particles' headings serves)."""
        order = int(self.shape.symmetry_order)
        return 1 if order >= DISC_ORDER else max(order, 1)

    def _require_particles(self) -> None:
        if len(self.weights) == 0:
            raise PushlabError("the particle filter has no particles: call initialize(first_scan) first")

    def _resample(self) -> None:
        n, cfg = len(self.weights), self.config
        mean = self.weights @ self.states
        var = self.weights @ (self.states - mean) ** 2
        idx = _systematic(self.weights, n, self.rng)
        a = math.sqrt(1.0 - cfg.jitter**2)
        states = a * self.states[idx] + (1.0 - a) * mean
        states += self.rng.normal(0.0, 1.0, states.shape) * (cfg.jitter * np.sqrt(var))
        self.states = _reflect(states, self._low, self._high)
        self.states[:, PARAM_NAMES.index("mass")] = np.maximum(self.states[:, PARAM_NAMES.index("mass")], 1e-3)
        sd_xy, sd_theta = cfg.pose_jitter
        self.poses = self.poses[idx] + self.rng.normal(0.0, 1.0, (n, 3)) * [sd_xy, sd_xy, sd_theta]
        self.weights = np.full(n, 1.0 / n)


def _systematic(weights: np.ndarray, n: int, rng: np.random.Generator) -> np.ndarray:
    """Indices of n systematic-resampling draws from normalised `weights`."""
    positions = (rng.random() + np.arange(n)) / n
    return np.minimum(np.searchsorted(np.cumsum(weights), positions), len(weights) - 1)


def _reflect(values: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """Values (N, K) folded back into [low, high] per column (a column with low == high is pinned)."""
    span = high - low
    safe = np.where(span > 0, span, 1.0)
    t = np.mod(values - low, 2.0 * safe)
    folded = low + np.where(t > safe, 2.0 * safe - t, t)
    return np.where(span > 0, folded, low)
