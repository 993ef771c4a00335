"""The exact limit-surface model: its contact solve against independent solutions, analytic cases, symmetry."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq, minimize_scalar

from pushlab.errors import PushlabError
from pushlab.geometry import Polygon, Pose
from pushlab.models import predict
from pushlab.models.base import SLIDING_LEFT, SLIDING_RIGHT, STICKING
from pushlab.models.exact_limit_surface import ExactLimitSurfaceModel, uniform_support
from pushlab.models.exact_limit_surface_kernel import contact_twist_exact
from pushlab.params import PhysicalParams
from pushlab.push import Push

BOX = Polygon.box(0.09, 0.12)
PTS, W = uniform_support(BOX.vertices, 300)
R = 0.005


def _wrench(xi, pts=PTS, w=W):
    """Friction wrench (Fx, Fy, M) of twist xi = (vx, vy, omega) about the object origin (numpy, no floor)."""
    v = np.stack([xi[0] - xi[2] * pts[:, 1], xi[1] + xi[2] * pts[:, 0]], axis=1)
    hat = v / np.linalg.norm(v, axis=1, keepdims=True)
    f = (w[:, None] * hat).sum(0)
    return np.array([f[0], f[1], float(np.sum(w * (pts[:, 0] * hat[:, 1] - pts[:, 1] * hat[:, 0])))])


def _dissipation(xi):
    v = np.stack([xi[0] - xi[2] * PTS[:, 1], xi[1] + xi[2] * PTS[:, 0]], axis=1)
    return float(np.sum(W * np.linalg.norm(v, axis=1)))


def _contact(y, angle):
    """A contact on the box's -x face at height y, the tip moving at `angle` from the inward normal."""
    p = np.array([-0.045, y])
    n = np.array([1.0, 0.0])
    u = np.array([math.cos(angle), math.sin(angle)])
    return p, n, u


def _twist(p, n, u, mu):
    return contact_twist_exact(PTS[:, 0].copy(), PTS[:, 1].copy(), W, p[0], p[1], n[0], n[1], u[0], u[1], mu,
                               0.0, 0.0, 1.0 / 0.075)


def test_uniform_support_is_the_outline_area_evenly_weighted():
    pts, w = uniform_support(BOX.vertices, 400)
    assert 300 < len(pts) < 500 and w.sum() == pytest.approx(1.0)
    assert np.all(np.abs(pts[:, 0]) < 0.045) and np.all(np.abs(pts[:, 1]) < 0.06)
    np.testing.assert_allclose(pts.mean(axis=0), [0.0, 0.0], atol=1e-12)
    # The second moment tends to the rectangle's: integral x^2 dA / A = W^2 / 12.
    assert np.mean(pts[:, 0] ** 2) == pytest.approx(0.09**2 / 12, rel=0.01)


@settings(max_examples=40, deadline=None)
@given(st.floats(-0.055, 0.055), st.floats(-0.3, 0.3))
def test_sticking_turn_minimises_the_dissipation_as_an_independent_solve_finds(y, angle):
    # With the contact stuck the twist is xi(w) = (u - w perp(p), w); the quasi-static one minimises the
    # (convex) dissipation over w, i.e. the friction wrench is a pure force through p.
    p, n, u = _contact(y, angle)
    vx, vy, w, sigma, mode, fx, fy = _twist(p, n, u, 10.0)  # a wide cone: always sticking
    assert mode == STICKING and sigma == 0.0
    best = minimize_scalar(lambda om: _dissipation(np.array([u[0] + om * p[1], u[1] - om * p[0], om])),
                           bracket=(-50.0, 50.0), tol=1e-12)
    assert w == pytest.approx(best.x, abs=1e-5)
    # The contact point moves with the tip, and the wrench's moment about p vanishes.
    np.testing.assert_allclose([vx - w * p[1], vy + w * p[0]], u, atol=1e-12)
    wrench = _wrench(np.array([vx, vy, w]))
    assert wrench[2] - (p[0] * wrench[1] - p[1] * wrench[0]) == pytest.approx(0.0, abs=1e-9)
    np.testing.assert_allclose([fx, fy], wrench[:2], atol=1e-9)


@settings(max_examples=40, deadline=None)
@given(st.floats(-0.055, 0.055), st.floats(-0.9, 0.9), st.floats(0.05, 0.6))
def test_sliding_force_lies_on_the_cone_edge_and_the_tip_keeps_contact(y, angle, mu):
    p, n, u = _contact(y, angle)
    vx, vy, w, sigma, mode, fx, fy = _twist(p, n, u, mu)
    wrench = _wrench(np.array([vx, vy, w]))
    f = wrench[:2]
    fn, ft = f @ n, f @ np.array([-n[1], n[0]])
    assert fn > 0
    assert wrench[2] - (p[0] * f[1] - p[1] * f[0]) == pytest.approx(0.0, abs=1e-9)  # a force through p
    contact_velocity = np.array([vx - w * p[1], vy + w * p[0]])
    assert contact_velocity @ n == pytest.approx(u @ n, abs=1e-12)  # no separation, no penetration
    if mode == STICKING:
        assert abs(ft) <= mu * fn + 1e-12 and sigma == 0.0
    else:
        side = 1.0 if mode == SLIDING_LEFT else -1.0
        assert ft == pytest.approx(side * mu * fn, abs=1e-9)  # on the edge it would have left
        assert sigma * side < 0.0  # the object's contact point slides back against the force's side
        # The same slip found by an independent root search over sigma, w by minimising D for each.
        def g2(sg):
            a = u + sg * np.array([-n[1], n[0]])
            om = minimize_scalar(lambda o: _dissipation(np.array([a[0] + o * p[1], a[1] - o * p[0], o])),
                                 bracket=(-50.0, 50.0), tol=1e-12).x
            fw = _wrench(np.array([a[0] + om * p[1], a[1] - om * p[0], om]))[:2]
            return fw @ np.array([-n[1], n[0]]) - side * mu * (fw @ n)
        lo, hi = (sigma - 0.5, sigma + 0.5)
        assert brentq(g2, lo, hi, xtol=1e-12) == pytest.approx(sigma, abs=1e-5)


def test_sliding_side_names_the_way_the_tip_slides():
    p, n, u = _contact(0.0, 0.8)  # pushing up-right onto the -x face, slippery: the tip slides up (+y)
    assert _twist(p, n, u, 0.1)[4] == SLIDING_LEFT
    p, n, u = _contact(0.0, -0.8)
    assert _twist(p, n, u, 0.1)[4] == SLIDING_RIGHT


def test_centre_push_translates_by_the_push_after_contact():
    model = ExactLimitSurfaceModel()
    params = PhysicalParams(0.3, 0.3, 0.5, 0.2, 0.0, 0.0)
    pose, modes = predict(model, BOX, Pose(0, 0, 0), Push((-0.07, 0.0), 0.0, 0.06), params, R)
    np.testing.assert_allclose(pose.as_array(), [0.06 - (0.07 - 0.045 - R), 0.0, 0.0], atol=1e-9)
    assert modes == ["NO_CONTACT", "STICKING"]


@pytest.mark.parametrize("offset", [0.02, -0.035])
def test_mirror_push_mirrors_and_off_centre_pushes_turn_away_from_the_push(offset):
    model = ExactLimitSurfaceModel()
    params = PhysicalParams(0.3, 0.4, 0.5, 0.2, 0.0, 0.0)
    a, _ = predict(model, BOX, Pose(0, 0, 0), Push((-0.07, offset), 0.1, 0.08), params, R)
    b, _ = predict(model, BOX, Pose(0, 0, 0), Push((-0.07, -offset), -0.1, 0.08), params, R)
    np.testing.assert_allclose([a.x, a.y, a.theta], [b.x, -b.y, -b.theta], atol=1e-9)
    assert a.theta * offset < 0  # pushed above the centre along +x: clockwise


def test_a_uniform_disc_turns_as_its_exact_surface_says_near_translation():
    # A stuck push along x at the disc's rim (contact p = (-R, d), d small). Near pure translation the
    # support resists a turn with integral (r . x^)^2 = R^2 / 4 for a uniform disc, where the ellipsoid
    # (c = 2R/3) says c^2 = 4/9 R^2; with the contact point's own arm R the turn per metre is
    # -d / (k + R^2), k = R^2 / 4 exact, 4/9 R^2 ellipsoidal: ratio (4/9 + 1) / (1/4 + 1) = 52/45.
    from pushlab.models.limit_surface import LimitSurfaceModel

    disc = Polygon([[0.05 * math.cos(a), 0.05 * math.sin(a)] for a in np.linspace(0, 2 * math.pi, 361)[:-1]])
    params = PhysicalParams(0.3, 2.0, 0.5, 0.2, 0.0, 0.0)
    push = Push((-0.06, 0.002), 0.0, 0.006)  # contact after 0.005 m: 1 mm pushed, 2 mm off the centre line
    exact, _ = predict(ExactLimitSurfaceModel(support_points=4000, step=0.0005), disc, Pose(0, 0, 0), push,
                       params, 0.005)
    ellipsoid, _ = predict(LimitSurfaceModel(), disc, Pose(0, 0, 0), push, params, 0.005)
    assert exact.theta / ellipsoid.theta == pytest.approx(52 / 45, rel=0.01)
    # The contact sits on the line of centres (arm d R / (R + r)) after sqrt((R + r)^2 - d^2) of free travel.
    arm = 0.002 * 0.05 / 0.055
    pushed = 0.006 - (0.06 - math.sqrt(0.055**2 - 0.002**2))
    assert exact.theta == pytest.approx(-arm * pushed / (1.25 * 0.05**2), rel=0.02)


def test_results_converge_with_finer_steps_and_support():
    rng = np.random.default_rng(0)
    n = 30
    starts = np.stack([np.full(n, -0.07), rng.uniform(-0.06, 0.06, n)], 1)
    dirs = rng.uniform(-0.5, 0.5, n)
    params = PhysicalParams(0.3, 0.3, 0.5, 0.2, 0.0, 0.0).as_arrays(n)
    args = (BOX, np.zeros((n, 3)), starts, dirs, np.full(n, 0.08), params, R)
    coarse = ExactLimitSurfaceModel().rollout(*args).poses
    fine = ExactLimitSurfaceModel(step=0.0005, support_points=1600).rollout(*args).poses
    assert np.max(np.hypot(*(coarse[:, :2] - fine[:, :2]).T)) < 1e-3  # m
    assert np.max(np.abs(coarse[:, 2] - fine[:, 2])) < math.radians(1.0)
    assert np.max(np.abs(fine[:, 2])) > math.radians(10)  # the pushes do turn the box


def test_bad_input_is_refused_by_name_as_for_every_model():
    model = ExactLimitSurfaceModel()
    params = PhysicalParams(0.3, 0.3, 0.5, 0.2, 0.0, 0.0)
    with pytest.raises(PushlabError, match="push distance"):
        model.rollout(BOX, np.zeros((1, 3)), [[-0.07, 0.0]], [0.0], [2.0], params)
    with pytest.raises(PushlabError, match="starts"):
        model.rollout(BOX, np.zeros((1, 3)), [[np.nan, 0.0]], [0.0], [0.05], params)
    with pytest.raises(PushlabError, match="support_points"):
        ExactLimitSurfaceModel(support_points=0)
    out = model.rollout(BOX, np.zeros((2, 3)), [[-0.07, 0.0], [-0.045, 0.0]], [0.0, 0.0], [0.05, 0.05], params)
    assert out.starts_inside.tolist() == [False, True]


def test_pressure_cells_spread_each_cell_evenly_and_their_counts_give_uniform_pressure():
    from pushlab.models.exact_limit_surface import pressure_cells

    pts, basis = pressure_cells(BOX.vertices, 3, 90)
    np.testing.assert_allclose(pts, uniform_support(BOX.vertices, 90)[0])
    np.testing.assert_allclose(basis.sum(axis=0), 1.0)
    assert np.all(np.count_nonzero(basis, axis=1) == 1) and basis.shape[1] == 9  # each point in one cell
    counts = np.count_nonzero(basis, axis=0)
    np.testing.assert_allclose(basis @ counts, 1.0)  # q proportional to the counts: every point alike
    with pytest.raises(PushlabError, match="cell"):
        pressure_cells(BOX.vertices, 0, 90)


def test_a_given_pressure_replaces_the_support_and_a_mirrored_one_mirrors_the_push():
    params = PhysicalParams(0.3, 0.3, 0.5, 0.2, 0.0, 0.0)
    pts, w = uniform_support(BOX.vertices, 200)
    push = Push((-0.07, 0.01), 0.05, 0.06)
    same, _ = predict(ExactLimitSurfaceModel(pressure=(pts, 3.0 * w), support_points=200), BOX, Pose(0, 0, 0), push,
                      params, R)
    base, _ = predict(ExactLimitSurfaceModel(support_points=200), BOX, Pose(0, 0, 0), push, params, R)
    np.testing.assert_allclose(same.as_array(), base.as_array(), atol=1e-12)  # the weights' scale drops out
    heavy = np.where(pts[:, 1] > 0, 3.0, 1.0) * w  # more pressure on the +y half
    mirror = pts * [1.0, -1.0]
    a, _ = predict(ExactLimitSurfaceModel(pressure=(pts, heavy)), BOX, Pose(0, 0, 0), push, params, R)
    b, _ = predict(ExactLimitSurfaceModel(pressure=(mirror, heavy)), BOX, Pose(0, 0, 0),
                   Push((-0.07, -0.01), -0.05, 0.06), params, R)
    np.testing.assert_allclose([a.x, a.y, a.theta], [b.x, -b.y, -b.theta], atol=1e-9)
    assert abs(a.theta - base.theta) > math.radians(0.5)  # the pressure changes the turn
    with pytest.raises(PushlabError, match="pressure"):
        ExactLimitSurfaceModel(pressure=(pts, -w))
