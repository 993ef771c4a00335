"""The belief filter, on the ModelWorld where the truth is known exactly, and its parts against analytic
cases and a plain scalar reference."""

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import stats

from pushlab.control.stop_and_look import GOAL, run_experiment, without_timings
from pushlab.errors import PushlabError
from pushlab.estimation.particle_filter import (
    STATE_NAMES,
    FilterConfig,
    ParticleFilter,
    _reflect,
    _systematic,
    run_up_starts,
)
from pushlab.geometry import Polygon, Pose, pose_distance
from pushlab.models import get_model
from pushlab.models.reference import rollout_one
from pushlab.params import ParamPrior
from pushlab.perception.error_model import TRACKER_ERROR, TrackerErrorModel
from pushlab.planning.planner import Planner, PlannerConfig
from pushlab.push import Push
from pushlab.world.model_world import ModelWorld

BOX = Polygon.box(0.10, 0.15)
PRIOR = ParamPrior.table_4_2(0.10)
THESIS = get_model("thesis")


def _filter(seed=0, **cfg):
    return ParticleFilter(BOX, PRIOR, THESIS, FilterConfig(**cfg), np.random.default_rng(seed))


def _belief_trial(seed, offset=(0.0, 0.0), method="belief"):
    rng = np.random.default_rng(seed)
    world = ModelWorld.sample(BOX, PRIOR, rng, sigma_xy=0.008, sigma_theta=math.radians(3),
                              calibration_offset=offset)
    planner = Planner(BOX, PRIOR, PlannerConfig(method=method), rng=np.random.default_rng([seed, 1]))
    est = _filter([seed, 2])
    return world, est, run_experiment(world, planner, GOAL, mean_params=PRIOR.mean(), estimator=est)


@given(st.floats(-0.05, 0.05), st.floats(-0.05, 0.05), st.floats(-3.0, 3.0))
@settings(max_examples=50, deadline=None)
def test_tracker_likelihood_is_the_student_t_density_up_to_a_constant(dx, dy, dtheta):
    model = TrackerErrorModel((0.005, 0.015, math.radians(3.0)), nu=6.0)
    poses = np.array([[0.0, 0.0, 0.0], [dx, dy, dtheta]])
    seen = np.zeros(3)
    ours = model.log_likelihood(poses, seen)
    ref = [sum(stats.t.logpdf(-p[i], model.nu, scale=model.scale[i]) for i in range(3)) for p in poses]
    assert ours[1] - ours[0] == pytest.approx(ref[1] - ref[0], abs=1e-9)


def test_tracker_error_model_is_not_narrower_than_the_measured_tracker():
    # benchmarks/tracker_error.py measured sd x 5.0-5.7 mm, y 15.8-16.2 mm, theta 2.9-3.0 deg.
    sd = np.sqrt(TRACKER_ERROR.nu / (TRACKER_ERROR.nu - 2.0)) * np.asarray(TRACKER_ERROR.scale)
    assert sd[0] >= 0.0057 and sd[1] >= 0.0162 and sd[2] >= math.radians(3.0)


@given(st.lists(st.floats(0.01, 1.0), min_size=2, max_size=30), st.integers(0, 2**31))
@settings(max_examples=50, deadline=None)
def test_systematic_resampling_keeps_each_share_within_one_draw(raw, seed):
    w = np.asarray(raw) / np.sum(raw)
    n = 200
    counts = np.bincount(_systematic(w, n, np.random.default_rng(seed)), minlength=len(w))
    assert counts.sum() == n and np.all(np.abs(counts - n * w) <= 1.0 + 1e-9)


@given(st.lists(st.floats(-10, 10), min_size=1, max_size=20))
@settings(max_examples=50, deadline=None)
def test_reflection_lands_in_bounds_and_keeps_values_inside(values):
    v = np.asarray(values)[:, None]
    out = _reflect(v, np.array([-1.0]), np.array([2.0]))
    assert np.all((out >= -1.0) & (out <= 2.0))
    inside = (v >= -1.0) & (v <= 2.0)
    assert np.allclose(out[inside], v[inside])


@given(st.floats(-0.04, 0.04), st.floats(-0.06, 0.06), st.floats(-1.0, 1.0), st.floats(0.0, 0.06))
@settings(max_examples=60, deadline=None)
def test_run_up_starts_clear_the_object_on_the_same_line(px, py, theta, depth):
    # A tip placed `depth` inside the box's left face, pushing along +x in the object frame.
    pose = np.array([[0.02, -0.01, theta]])
    local = np.array([-0.05 + depth, py])
    start = Pose(*pose[0]).to_world(local)[None]
    dirs = np.array([theta])
    starts, dists = run_up_starts(BOX, pose, start, dirs, np.array([0.05]), 0.005)
    gap = BOX.signed_distance(Pose(*pose[0]).to_object(starts[0]))
    assert gap >= 0.005 - 1e-9
    unit = np.array([math.cos(theta), math.sin(theta)])
    end_before, end_after = start[0] + 0.05 * unit, starts[0] + dists[0] * unit
    assert np.allclose(end_before, end_after, atol=1e-12)  # the stroke ends where it did


def test_motion_update_matches_the_scalar_reference_without_noise():
    est = _filter(3, particles=40, start_noise=0.0, direction_noise=0.0, model_xy=0.0, model_xy_frac=0.0,
                  model_theta=0.0, model_theta_frac=0.0)
    est.initialize(Pose(0.0, 0.0, 0.0))
    before, params, offsets = est.poses.copy(), est.particle_params(), est.states[:, -2:].copy()
    push = Push((-0.08, 0.01), 0.05, 0.06)
    est.predict(push)
    for i in range(len(before)):
        start = np.asarray(push.start) + offsets[i]
        s, d = run_up_starts(BOX, before[i:i + 1], start[None], np.array([push.direction]),
                             np.array([push.distance]), est.tip_radius)
        p = params.take(i)
        ref = rollout_one(BOX.vertices, before[i], s[0], push.direction, float(d[0]), float(p.mu_s),
                          float(p.mu_p), float(p.tau), float(p.mass), float(p.cof_x), float(p.cof_y),
                          est.tip_radius)
        assert np.allclose(est.poses[i], ref[0], atol=1e-9)


def test_measurement_update_pulls_the_mean_toward_the_scan_and_shrinks_the_spread():
    est = _filter(4)
    est.initialize(Pose(0.05, 0.0, 0.0))
    sd0 = est.pose_sd()
    for _ in range(4):
        est.update(Pose(0.06, 0.01, 0.0))
    mean = est.mean_pose()
    assert mean.x > 0.055 and mean.y > 0.005
    assert np.all(est.pose_sd()[:2] < sd0[:2])


def test_belief_record_names_every_state():
    est = _filter(5)
    est.initialize(Pose(0.0, 0.0, 0.0))
    s = est.summary()
    assert set(s["params"]) == set(STATE_NAMES) == set(s["params_sd"])
    assert len(s["pose"]) == 3 and len(s["pose_sd"]) == 3
    assert all(v >= 0 for v in s["params_sd"].values())


def test_filter_needs_a_first_scan_and_sane_settings():
    with pytest.raises(PushlabError, match="initialize"):
        _filter().predict(Push((-0.08, 0.0), 0.0, 0.05))
    with pytest.raises(PushlabError, match="stop probability"):
        FilterConfig(stop_probability=1.0)
    with pytest.raises(PushlabError, match="belief"):
        Planner(BOX, PRIOR, PlannerConfig(method="belief")).plan(Pose(0, 0, 0), GOAL)


def test_posterior_is_calibrated_on_the_model_world():
    """The truth lies within 2 posterior sds per axis about as often as it should, over 12 trials."""
    inside, total, errors = 0, 0, []
    for seed in range(12):
        world, est, record = _belief_trial(seed)
        true = world.true_pose().as_array()
        z = np.abs(est.mean_pose().as_array() - true) / est.pose_sd()
        inside += int(np.sum(z < 2.0))
        total += 3
        errors.append(pose_distance(est.mean_pose(), world.true_pose()))
    assert inside / total >= 0.8, inside / total
    assert np.mean(errors) < 0.015


def test_belief_loop_reaches_the_goal_and_estimates_a_calibration_offset():
    results = [_belief_trial(seed, offset=(0.01, 0.0)) for seed in range(10)]
    reached = [r.reached and r.final_true_distance < 0.03 for _, _, r in results]
    assert sum(reached) >= 9
    offset_x = np.array([est.summary()["params"]["offset_x"] for _, est, _ in results])
    assert np.mean(np.abs(offset_x - 0.01) < 0.005) >= 0.7, offset_x
    _, _, record = results[0]
    assert record.termination_rule.startswith("posterior P(distance < 0.03) >= ")
    assert all(p.belief is not None for p in record.pushes)


def test_degenerate_belief_plans_as_the_prior_samples_do():
    """A belief with every particle at one pose, no offset, and the prior's draws as its parameters
    gives the sampling planner's costs exactly."""
    pose = Pose(0.01, -0.005, 0.03)
    sampling = Planner(BOX, PRIOR, PlannerConfig(samples=30), rng=np.random.default_rng(9))
    plan_s = sampling.plan(pose, GOAL)
    draws = PRIOR.sample(np.random.default_rng(9), 30)

    class Fixed:
        def sample(self, n, rng):
            from pushlab.estimation import BeliefSamples
            return BeliefSamples(np.tile(pose.as_array(), (n, 1)), draws, np.zeros((n, 2)))

    belief = Planner(BOX, PRIOR, replace(PlannerConfig(samples=30), method="belief"))
    plan_b = belief.plan(pose, GOAL, Fixed())
    assert np.allclose(plan_s.costs, plan_b.costs, atol=1e-12) and plan_s.push == plan_b.push


def test_same_seed_same_belief():
    a = without_timings(_belief_trial(3)[2].to_dict())
    b = without_timings(_belief_trial(3)[2].to_dict())
    assert a == b


def test_headings_are_compared_modulo_the_symmetry():
    poses = np.array([[0.0, 0.0, 0.1], [0.0, 0.0, 0.1 + math.pi / 3], [0.0, 0.0, 0.1 + math.pi / 6]])
    seen = np.array([0.0, 0.0, 0.1])
    hexagon = TRACKER_ERROR.log_likelihood(poses, seen, order=6)
    assert hexagon[0] == pytest.approx(hexagon[1]) and hexagon[2] < hexagon[0]
    plain = TRACKER_ERROR.log_likelihood(poses, seen)
    assert plain[1] < plain[0]


def _torque_learning_run(learning: bool, seed: int = 5):
    """Off-centre pushes of a box that resists turning (truth: the limit surface with c = 0.9 R, the rubber
    box's corner feet) watched by a filter on the planning model of `planning_prior_and_model`; the filter's
    tau after the pushes and its predicted heading's error (rad) at each push, before the scan."""
    from pushlab.models.limit_surface import LimitSurfaceModel
    from pushlab.planning.prior import planning_prior_and_model

    truth = PRIOR.mean().with_values(tau=0.9)
    world = ModelWorld(BOX, Pose(0.0, 0.0, 0.0), truth, np.random.default_rng(seed),
                       model=LimitSurfaceModel(torque_from="tau"), sigma_xy=0.003, sigma_theta=math.radians(2))
    prior, model = planning_prior_and_model(PRIOR, "limit-surface", learning=learning)
    est = ParticleFilter(BOX, prior, model, FilterConfig(particles=500), np.random.default_rng([seed, 2]))
    est.initialize(world.observe())
    errors = []
    for k in range(6):
        pose = world.true_pose()
        side = 0.04 if k % 2 == 0 else -0.04  # alternate sides: the box turns, and turns back
        push = Push(tuple(pose.to_world([-0.05 - 0.015, side])), pose.theta, 0.04)
        world.execute(push)
        est.predict(push)
        errors.append(abs(est.mean_pose().theta - world.true_pose().theta))
        est.update(world.observe())
    return est.summary()["params"]["tau"], np.array(errors)


def test_a_learning_filter_learns_the_torque_ratio_the_pressure_model_cannot():
    """With `learning` the filter's model reads tau, so off-centre pushes teach it how hard the box is to turn;
    with c from uniform pressure tau does nothing and stays at the prior's mean."""
    tau, errors = _torque_learning_run(learning=True)
    tau_fixed, errors_fixed = _torque_learning_run(learning=False)
    assert abs(tau - 0.9) < 0.12, tau
    assert abs(tau_fixed - PRIOR.mean().tau) < 0.12, tau_fixed
    assert np.mean(errors[2:]) < 0.5 * np.mean(errors_fixed[2:]), (errors, errors_fixed)
