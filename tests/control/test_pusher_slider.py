"""The pusher-slider model: closed-form Jacobians against finite differences (a straight edge and a curved
face), and analytic motions."""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from pushlab.control.pusher_slider import PusherSlider
from pushlab.geometry import Polygon
from pushlab.params import ParamPrior
from pushlab.shapes import parse_shape

BOX = Polygon.box(0.10, 0.15)
BUTTER = parse_shape("butter")
SLIDER = PusherSlider.for_edge(BOX, 3, ParamPrior.for_shape(BOX).mean())

finite = st.floats(-1.0, 1.0)


def _assert_jacobians_match(model, z, u, h, atol):
    z, u = np.array(z), np.array(u)
    a, b = model.jacobians(z, u)
    fd_a = np.column_stack([(model.dynamics(z + h * e, u) - model.dynamics(z - h * e, u)) / (2 * h)
                            for e in np.eye(4)])
    fd_b = np.column_stack([(model.dynamics(z, u + h * e) - model.dynamics(z, u - h * e)) / (2 * h)
                            for e in np.eye(3)])
    np.testing.assert_allclose(a, fd_a, atol=atol)
    np.testing.assert_allclose(b, fd_b, atol=atol)


inputs = st.tuples(st.floats(0.0, 0.1), st.floats(-0.05, 0.05), st.floats(-0.05, 0.05))


@settings(max_examples=40, deadline=None)
@given(st.tuples(finite, finite, st.floats(-math.pi, math.pi), st.floats(-0.06, 0.06)), inputs)
def test_jacobians_match_central_differences(z, u):
    _assert_jacobians_match(SLIDER, z, u, 1e-6, 1e-6)


# Butter's left waist (a hollow), at places between two samples: its curvature is constant there, jumps at them.
WAIST = next(f for f in PusherSlider.curved(BUTTER, ParamPrior.for_shape(BUTTER).mean()) if f.n[0] > 0.9)
mid_places = st.integers(0, len(WAIST.curve.s) - 2).map(lambda i: 0.5 * (WAIST.curve.s[i] + WAIST.curve.s[i + 1]))


@settings(max_examples=40, deadline=None)
@given(st.tuples(finite, finite, st.floats(-math.pi, math.pi), mid_places), inputs)
def test_a_curved_faces_jacobians_match_central_differences(z, u):
    _assert_jacobians_match(WAIST, z, u, 1e-7, 2e-5)


def test_the_batched_linearisation_is_the_one_point_methods_at_every_point():
    rng = np.random.default_rng(3)
    slider = PusherSlider.for_edge(BOX, 0, ParamPrior.for_shape(BOX).mean())  # another edge: n, t, foot differ
    for model in (SLIDER, slider, WAIST):  # the last a curved face
        z = np.column_stack([rng.uniform(-1, 1, (9, 2)), rng.uniform(-math.pi, math.pi, 9),
                             rng.uniform(-0.06, 0.06, 9)])
        u = np.column_stack([rng.uniform(0, 0.1, 9), rng.uniform(-0.05, 0.05, (9, 2))])
        f, a, b, g = model.linearised(z, u)
        for k in range(9):
            np.testing.assert_allclose(f[k], model.dynamics(z[k], u[k]), rtol=1e-12, atol=1e-15)
            one_a, one_b = model.jacobians(z[k], u[k])
            np.testing.assert_allclose(a[k], one_a, rtol=1e-12, atol=1e-15)
            np.testing.assert_allclose(b[k], one_b, rtol=1e-12, atol=1e-15)
            np.testing.assert_allclose(g[k], model.tip_velocity_map(z[k]), rtol=1e-12, atol=1e-15)

def test_a_push_through_the_centre_of_friction_goes_straight_without_turning():
    z = np.array([0.0, 0.0, 0.3, 0.0])  # contact at the COF's foot
    dz = SLIDER.dynamics(z, np.array([0.05, 0.0, 0.0]))
    assert dz[2] == 0.0 and dz[3] == 0.0
    heading = 0.3 + SLIDER.heading_offset
    np.testing.assert_allclose(dz[:2], 0.05 * np.array([math.cos(heading), math.sin(heading)]), atol=1e-12)


@given(st.floats(-0.06, -0.005))
def test_an_off_centre_sticking_push_turns_at_minus_s_fn_over_c2_and_rolls_the_tip(s):
    z = np.array([0.0, 0.0, 0.0, s])
    dz = SLIDER.dynamics(z, np.array([0.05, 0.0, 0.0]))
    assert math.isclose(dz[2], -s * 0.05 / SLIDER.c**2, rel_tol=1e-12) and dz[2] > 0
    assert math.isclose(dz[3], SLIDER.tip_radius * dz[2], rel_tol=1e-12)  # the disc rolls along the edge


@settings(max_examples=30, deadline=None)
@given(st.floats(-0.06, 0.06), st.floats(0.0, 0.1), st.floats(-0.05, 0.05))
def test_a_sticking_tip_moves_with_the_objects_contact_point(s, fn, ft):
    """With no slip the tip's velocity is the velocity of the object's material point at the contact."""
    z = np.array([0.01, -0.02, 0.4, s])
    u = np.array([fn, ft, 0.0])
    dz = SLIDER.dynamics(z, u)
    rot = np.array([[math.cos(0.4), -math.sin(0.4)], [math.sin(0.4), math.cos(0.4)]])
    point = rot @ SLIDER.contact_point(s)
    expected = dz[:2] + dz[2] * np.array([-point[1], point[0]])
    np.testing.assert_allclose(SLIDER.tip_velocity(z, u), expected, atol=1e-12)
