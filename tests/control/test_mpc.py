"""The mode-scheduled MPC: each family's first input obeys its mode's constraints; edge bounds stay solvable."""

import numpy as np
import pytest

from pushlab.control.mpc import MPC, SLIP_MAX, V_MAX, MPCConfig
from pushlab.control.pusher_slider import MODES, SLIDE_LEFT, SLIDE_RIGHT, STICK, PusherSlider
from pushlab.control.references import make_reference
from pushlab.geometry import Polygon, Pose
from pushlab.params import ParamPrior

BOX = Polygon.box(0.10, 0.15)
SLIDER = PusherSlider.for_edge(BOX, 3, ParamPrior.for_shape(BOX).mean())
TOL = 1e-3  # m/s: OSQP's absolute tolerance on the constraint rows (eps_abs)


def _mpc():
    ref = make_reference("circle:0.10", SLIDER, Pose(0, 0, 0), 0.05)
    return MPC(SLIDER, ref, MPCConfig(horizon=10)), ref


@pytest.mark.parametrize("deviation", [(0.0, 0.0, 0.0, 0.0), (0.002, -0.003, 0.05, 0.004),
                                       (-0.004, 0.002, -0.08, -0.006)])
def test_each_familys_first_input_obeys_its_mode(deviation):
    mpc, ref = _mpc()
    z_ref, _ = ref.states([1.0])
    step = mpc.step(1.0, z_ref[0] + np.array(deviation))
    assert set(step.inputs) == set(MODES), step.costs
    mu = SLIDER.mu
    for family, (fn, ft, slip) in step.inputs.items():
        assert fn >= -TOL
        if family == STICK:
            assert abs(ft) <= mu * fn + TOL and abs(slip) <= TOL
        elif family == SLIDE_LEFT:
            assert abs(ft - mu * fn) <= TOL and -TOL <= slip <= SLIP_MAX + TOL
        else:
            assert family == SLIDE_RIGHT and abs(ft + mu * fn) <= TOL and -SLIP_MAX - TOL <= slip <= TOL
        assert np.hypot(*SLIDER.tip_velocity(z_ref[0], step.inputs[family])) <= V_MAX + TOL
    assert step.mode == min(step.costs, key=step.costs.get)
    np.testing.assert_allclose(step.u, step.inputs[step.mode])


def test_a_state_on_the_reference_gets_about_the_references_input():
    mpc, ref = _mpc()
    z_ref, u_ref = ref.states([2.0])
    step = mpc.step(2.0, z_ref[0])
    np.testing.assert_allclose(step.u, u_ref[0], atol=5e-3)


def test_a_contact_past_the_edge_bound_is_still_solvable_and_is_brought_back():
    mpc, ref = _mpc()
    z_ref, _ = ref.states([1.0])
    z = z_ref[0].copy()
    z[3] = SLIDER.s_range[1] - 0.001  # beyond the bound's margin, near the edge's end
    step = mpc.step(1.0, z)
    assert step.mode is not None
    assert step.u[2] + SLIDER.tip_radius * SLIDER.omega(z, step.u) < 0  # s' < 0: back towards the middle


def test_the_terminal_cost_is_the_sticking_riccati_solution_at_every_heading():
    """Q_N's pose block solves the DARE of the sticking linearisation at the horizon's end, whatever the heading
    (solved once in the reference's frame and turned), and s keeps `terminal` times its weight."""
    import scipy.linalg as la

    mpc, ref = _mpc()
    q, r = np.array(mpc.config.q), np.array(mpc.config.r)
    for now in (1.0, 4.0, 9.0):  # headings 0.5, 2 and 4.5 rad round the circle
        z_ref, u_ref = ref.states(now + mpc.config.period * np.arange(mpc.config.horizon + 1))
        ad, bd, _, _ = mpc._linearise(z_ref, u_ref[:-1])
        p = mpc.terminal_cost(ad[-1], bd[-1], float(z_ref[-2, 2]))
        want = la.solve_discrete_are(ad[-1][:3, :3], bd[-1][:3, :2], np.diag(q[:3]), np.diag(r[:2]))
        np.testing.assert_allclose(p[:3, :3], want, rtol=1e-6, atol=1e-6 * np.abs(want).max())
        assert p[3, 3] == q[3] * mpc.config.terminal and not p[3, :3].any()


def test_where_the_reference_leans_on_the_cone_the_terminal_cost_is_terminal_times_q():
    from dataclasses import replace

    feet = replace(SLIDER, c=0.085)  # the rubber box's torque ratio: circle:0.10 needs the lean
    ref = make_reference("circle:0.10", feet, Pose(0, 0, 0), 0.05)
    mpc = MPC(feet, ref)
    n = mpc.config.horizon
    z_ref, u_ref = ref.states(2.0 + mpc.config.period * np.arange(n + 1))
    assert abs(u_ref[n - 1, 1]) > 0.0  # it leans
    ad, bd, _, _ = mpc._linearise(z_ref, u_ref[:n])
    fallback = np.diag(np.asarray(mpc.config.q) * mpc.config.terminal)
    np.testing.assert_array_equal(mpc.terminal_cost(ad[-1], bd[-1], float(z_ref[n - 1, 2]), leaning=True), fallback)
    assert not np.allclose(mpc.terminal_cost(ad[-1], bd[-1], float(z_ref[n - 1, 2])), fallback)
