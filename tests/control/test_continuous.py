"""The continuous loop closed on the limit-surface model world; the references' lean and consistency."""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from pushlab.control.continuous import OpenLoop, run_tracking, summary
from pushlab.control.mpc import MPC, MPCConfig
from pushlab.control.pusher_slider import PusherSlider
from pushlab.control.references import make_reference, usable_place
from pushlab.geometry import Polygon, Pose
from pushlab.params import ParamPrior, PhysicalParams
from pushlab.perception.stream_sensors import PerfectSensor
from pushlab.world.stream import ContinuousModelWorld

BOX = Polygon.box(0.10, 0.15)
MEAN = ParamPrior.for_shape(BOX).mean()
SLIDER = PusherSlider.for_edge(BOX, 3, MEAN)
TRUTH = PhysicalParams(0.22, 0.32, 0.549, 0.5, 0.0, 0.0)  # paper-like friction; the controller assumes mu_p 0.6


def _run(controller_kind):
    ref = make_reference("circle:0.10", SLIDER, Pose(0, 0, 0), 0.05)
    world = ContinuousModelWorld(BOX, Pose(0.0, 0.003, math.radians(2.0)), TRUTH, step=0.01)  # 3 mm, 2 deg off
    controller = MPC(SLIDER, ref, MPCConfig(horizon=10)) if controller_kind == "mpc" else OpenLoop(SLIDER, ref)
    record = run_tracking(world, PerfectSensor(), SLIDER, ref, controller, 0.02, duration=1.0)
    return record, summary(record, ref, skip=0.8)


def test_the_mpc_closes_the_loop_on_the_model_world_where_open_loop_drifts():
    record, mpc = _run("mpc")
    _, open_loop = _run("open-loop")
    assert mpc["pos_err_max_mm"] < 2.0 and mpc["contact_lost_max_s"] <= 0.1, mpc
    assert open_loop["pos_err_mean_mm"] > 4.0, open_loop
    assert all(m is not None for m in record.mode)


@settings(max_examples=25, deadline=None)
@given(st.floats(0.04, 0.09))
def test_a_reference_beyond_the_edge_leans_the_push_to_give_the_turn(c):
    """d sin(beta) + s cos(beta) = -c^2 kappa where the contact alone cannot turn the object, within the cone."""
    from dataclasses import replace

    slider = replace(SLIDER, c=c)  # as the loop retargets to an estimated torque ratio
    ref = make_reference("circle:0.10", SLIDER, Pose(0, 0, 0), 0.05).for_slider(slider)
    z, u = ref.states([3.0])
    lo, hi = usable_place(slider)
    want = -c**2 / 0.10
    if lo <= want <= hi:
        assert u[0, 1] == 0.0 and math.isclose(z[0, 3], want)
    else:
        beta = math.atan2(u[0, 1], u[0, 0])
        assert math.isclose(z[0, 3], lo) and abs(math.tan(beta)) <= 0.8 * slider.mu + 1e-12
        turn = slider.d * math.sin(beta) + z[0, 3] * math.cos(beta)
        capped = math.isclose(abs(math.tan(beta)), 0.8 * slider.mu)
        assert abs(turn) <= abs(want) + 1e-12 and (capped or math.isclose(turn, want, rel_tol=1e-9))


def test_the_reference_is_a_solution_of_the_model_along_a_circle():
    ref = make_reference("circle:0.10", SLIDER, Pose(0, 0, 0), 0.05)
    times = np.arange(0.0, 5.0, 0.01)
    z, u = ref.states(times)
    rates = np.array([SLIDER.dynamics(zk, uk) for zk, uk in zip(z[:-1], u[:-1], strict=True)])
    np.testing.assert_allclose(np.diff(z, axis=0), 0.01 * rates, atol=2e-5)


def test_a_shove_of_2_cm_and_10_degrees_is_corrected_within_1_4_s():
    """The issue's disturbance on the model world: 2 cm outwards across the circle and 10 degrees at 1 s; back
    within 5 mm for good in 1.4 s. The Riccati terminal cost's doing: here the earlier controller (`terminal`
    times Q, R a thirtieth) took 1.72 s, and these weights with `terminal` times Q took 2.0 s."""
    from pushlab.control.continuous import Shove
    from pushlab.experiments.tracking import shove_recovery

    ref = make_reference("circle:0.10", SLIDER, Pose(0, 0, 0), 0.05)
    world = ContinuousModelWorld(BOX, Pose(0.0, 0.0, 0.0), TRUTH)
    phi = 0.05 * 1.0 / 0.10  # the path's turn at 1 s: outwards is (sin phi, -cos phi)
    shove = Shove(1.0, 0.02 * math.sin(phi), -0.02 * math.cos(phi), math.radians(10.0))
    record = run_tracking(world, PerfectSensor(), SLIDER, ref, MPC(SLIDER, ref), 0.02, duration=4.5, shove=shove)
    back = shove_recovery(record, shove)
    assert back is not None and back <= 1.4, back
    assert max(np.hypot(*(np.array(record.true)[:, :2] - np.array(record.reference)[:, :2]).T)) > 0.015


def test_a_goal_path_longer_than_the_time_limit_is_given_its_time_even_when_planned_again():
    """A first plan of 32 s (1.6 m at 0.05 m/s, accepted: under MAX_LENGTH) and a shove 3 cm aside at 5 s, so the
    path is planned again: the run still lasts past GOAL_TIME_LIMIT to the first plan's end and reaches the goal
    (it was cut at GOAL_TIME_LIMIT, short of it, once a new plan had come)."""
    from pushlab.control.continuous import GOAL_TIME_LIMIT, Shove

    ref = make_reference("goal:1.6,0,0", SLIDER, Pose(0, 0, 0), 0.05)
    assert ref.duration > GOAL_TIME_LIMIT
    world = ContinuousModelWorld(BOX, Pose(0.0, 0.0, 0.0), TRUTH, step=0.01)
    record = run_tracking(world, PerfectSensor(), SLIDER, ref, MPC(SLIDER, ref, MPCConfig(horizon=10)), 0.02,
                          shove=Shove(5.0, 0.0, 0.03, 0.0), replan=True)
    assert record.replans and record.replans[0] >= 5.0
    assert record.time[-1] > GOAL_TIME_LIMIT
    assert summary(record, ref)["reached"]
