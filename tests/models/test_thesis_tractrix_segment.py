"""TRANSLATION_AND_ROTATION as one exact segment.

While the contact sticks, the tip keeps its place on the box, so in the box's frame only the push
direction turns; Alg 2.1 sees it only through the signs of u.GC, u x GC and u.n. The state therefore
holds until the turning box brings GC along or across the push, or its normal across it, and the model
runs the tractrix to the first of those turns (TURN_TOL past it) in one segment.
"""

from __future__ import annotations

import math

import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from pushlab.models.base import TRANSLATION_AND_ROTATION
from pushlab.models.reference import contact_state, turn_to_line
from pushlab.models.thesis_kernel import turn_to_line as turn_to_line_kernel

angles = st.floats(-math.pi, math.pi, allow_nan=False)
senses = st.sampled_from([1.0, -1.0])


def _unit(a):
    return (math.cos(a), math.sin(a))


def _turned(v, a):
    c, s = math.cos(a), math.sin(a)
    return (c * v[0] - s * v[1], s * v[0] + c * v[1])


def _cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


@given(angles, angles, senses)
def test_turn_to_line_finds_the_first_crossing(a_v, a_d, sense):
    v, d = _unit(a_v), _unit(a_d)
    delta = turn_to_line(v, d, sense)
    assert 0.0 <= delta <= math.pi
    assert abs(_cross(_turned(v, sense * delta), d)) < 2e-12  # on the line
    side = [_cross(_turned(v, sense * delta * f), d) for f in (0.01, 0.25, 0.5, 0.75, 0.99)]
    assert all(x > 0 for x in side) or all(x < 0 for x in side) or delta == 0.0  # and not before
    # The kernel's half-angle tangent of the same turn (no trig call there).
    tangent = turn_to_line_kernel(v[0], v[1], d[0], d[1], sense)
    if delta < math.pi - 1e-6:
        assert tangent == pytest.approx(math.tan(delta / 2.0), rel=1e-9, abs=1e-12)
    else:  # half a turn less round-off: the tangent is huge
        assert tangent > 1e5


def test_turn_to_line_is_zero_on_the_line_and_a_quarter_across():
    assert turn_to_line((1.0, 0.0), (-1.0, 0.0), 1.0) == 0.0
    assert turn_to_line((1.0, 0.0), (0.0, 1.0), 1.0) == pytest.approx(math.pi / 2)
    assert turn_to_line((1.0, 0.0), (0.0, 1.0), -1.0) == pytest.approx(math.pi / 2)
    assert turn_to_line((1.0, 0.0), _unit(0.3), -1.0) == pytest.approx(math.pi - 0.3)


@given(angles, st.floats(0.005, 0.1), angles, st.floats(-1.4, 1.4), st.floats(0.1, 4.0),
       st.floats(0.0, 0.02), st.floats(0.05, 1.2), st.floats(0.0, 0.999), senses)
def test_the_state_holds_until_a_sign_flips(a_n, l_gc, a_gc, a_u, weight, torque, mu_p, fraction, sense):
    """Turning the box's GC and normal together (as a sticking contact does) by any part of the turn to the
    first sign flip leaves Alg 2.1's state TRANSLATION_AND_ROTATION. (A frictionless contact, mu_p = 0, is left
    out: its cone is a line, on which f_0 sits to round-off.)"""
    n = _unit(a_n)
    gc = _turned(n, a_gc)
    gc = (-l_gc * gc[0], -l_gc * gc[1])  # G inside, towards -n
    u = _turned((-n[0], -n[1]), a_u)  # into the box
    assume(contact_state(gc, n, u, weight, torque, mu_p) == TRANSLATION_AND_ROTATION)
    g_hat = (gc[0] / l_gc, gc[1] / l_gc)
    across = (-u[1], u[0])
    turn = min(turn_to_line(g_hat, u, sense), turn_to_line(g_hat, across, sense), turn_to_line(n, across, sense))
    a = sense * turn * fraction
    n_a, gc_a = _turned(n, a), _turned(gc, a)
    assume(n_a[0] * u[0] + n_a[1] * u[1] < 0.0)  # still pushing in (true before the normal's flip)
    assert contact_state(gc_a, n_a, u, weight, torque, mu_p) == TRANSLATION_AND_ROTATION
