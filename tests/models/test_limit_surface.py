"""The ellipsoidal limit-surface model: contact solution, identities, symmetries, robustness."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize

from pushlab.errors import PushlabError
from pushlab.geometry import Polygon, convex_hull
from pushlab.models import get_model
from pushlab.models.base import NO_CONTACT, SLIDING_LEFT, SLIDING_RIGHT, STICKING, starts_inside
from pushlab.models.limit_surface import LimitSurfaceModel, contact_twist, torque_ratio
from pushlab.models.limit_surface_kernel import contact_twist_scalar
from pushlab.params import PhysicalParams, distinct_points

R_TIP = 0.005


def _params(n, mu_p=0.3, tau=0.5, cof=(0.0, 0.0)):
    return PhysicalParams(0.4, mu_p, tau, 0.2, cof[0], cof[1]).as_arrays(n)


# --- the ellipsoid ratio ------------------------------------------------------------------------------

def test_torque_ratio_of_square_matches_closed_form():
    # Uniform square of side a about its centre: integral |r| dA / A = a (sqrt2 + asinh 1) / 6.
    a = 0.1
    c = torque_ratio(Polygon.box(a, a).vertices, np.zeros((1, 2)))[0]
    assert c == pytest.approx(a * (np.sqrt(2) + np.arcsinh(1.0)) / 6.0, rel=1e-6)


def test_torque_ratio_of_disc_and_off_centre_point():
    # Disc of radius R: 2R/3 about the centre; and a Monte Carlo check about an off-centre point.
    k = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    disc = 0.05 * np.stack([np.cos(k), np.sin(k)], 1)
    assert torque_ratio(disc, np.zeros((1, 2)))[0] == pytest.approx(2 * 0.05 / 3, rel=1e-4)
    rng = np.random.default_rng(3)
    box = Polygon.box(0.1, 0.06)
    pts = rng.uniform([-0.05, -0.03], [0.05, 0.03], (400_000, 2))
    about = np.array([0.02, -0.01])
    mc = np.mean(np.linalg.norm(pts - about, axis=1))
    assert torque_ratio(box.vertices, about[None])[0] == pytest.approx(mc, rel=3e-3)


def test_torque_ratio_with_pressure_function_matches_uniform_and_rim():
    box = Polygon.box(0.1, 0.15).vertices
    uniform = torque_ratio(box, np.zeros((1, 2)))[0]
    assert torque_ratio(box, np.zeros((1, 2)), pressure=lambda p: np.ones(p.shape[:-1]))[0] == pytest.approx(
        uniform, rel=1e-9)
    # Pressure growing with |r| moves the weight outwards: a larger ratio.
    assert torque_ratio(box, np.zeros((1, 2)), pressure=lambda p: np.linalg.norm(p, axis=-1))[0] > uniform


@settings(max_examples=40, deadline=None)
@given(block=st.lists(st.tuples(st.sampled_from([0.0, -0.0, 0.01, -0.02]), st.sampled_from([0.0, 0.03, -0.01])),
                      min_size=1, max_size=6),
       repeats=st.integers(1, 4), tail=st.lists(st.tuples(st.just(0.01), st.just(0.03)), max_size=2))
def test_distinct_points_groups_as_numpy_unique(block, repeats, tail):
    """Repeated blocks (the planner's samples per candidate), with or without a tail that breaks the period,
    give the same groups as np.unique over rows."""
    points = np.array(block * repeats + tail, float)
    unique, inverse = distinct_points(points)
    np.testing.assert_array_equal(unique[inverse], points + 0.0)  # -0.0 and 0.0 are one point
    expected = np.unique(points + 0.0, axis=0)
    assert len(unique) == len(expected)


# --- one contact: closed form against an optimisation ---------------------------------------------------

def _lcp_contact(p, n_in, u, mu, c):
    """The same contact solved as Coulomb's complementarity problem (Stewart-Trinkle) with SLSQP."""
    tang = np.array([-n_in[1], n_in[0]])
    q = np.array([-p[1], p[0]])
    m_mat = np.eye(2) + np.outer(q, q) / c**2  # contact velocity per unit contact force
    basis = np.stack([n_in, tang], 1)
    mm = basis.T @ m_mat @ basis
    un, ut = u @ n_in, u @ tang
    a = np.array([[mm[0, 0], mm[0, 1], -mm[0, 1], 0.0],
                  [mm[1, 0], mm[1, 1], -mm[1, 1], 1.0],
                  [-mm[1, 0], -mm[1, 1], mm[1, 1], 1.0],
                  [mu, -1.0, -1.0, 0.0]])
    b = np.array([-un, -ut, ut, 0.0])
    best = None
    for z0 in ([1.0, 0.0, 0.0, 0.0], [1.0, mu, 0.0, 1.0], [1.0, 0.0, mu, 1.0], [0.5, 0.1, 0.1, 0.1]):
        res = minimize(lambda z: z @ (a @ z + b), np.array(z0) * abs(un), method="SLSQP",
                       bounds=[(0, None)] * 4,
                       constraints=[{"type": "ineq", "fun": lambda z: a @ z + b}],
                       options={"ftol": 1e-16, "maxiter": 500})
        if best is None or res.fun < best.fun:
            best = res
    z = best.x
    force = z[0] * n_in + (z[1] - z[2]) * tang
    return np.array([force[0], force[1], (p[0] * force[1] - p[1] * force[0]) / c**2]), best.fun


@settings(max_examples=40, deadline=None)
@given(angle=st.floats(-np.pi, np.pi), px=st.floats(-0.06, 0.06), push=st.floats(-1.2, 1.2),
       mu=st.floats(0.05, 1.0), c=st.floats(0.01, 0.06))
@example(angle=0.125, px=0.033203125, push=0.953125, mu=1.0, c=0.012622050756006833)  # a fast turn
def test_closed_form_matches_complementarity_solution(angle, px, push, mu, c):
    n_in = np.array([np.cos(angle), np.sin(angle)])
    p = -0.05 * n_in + px * np.array([-n_in[1], n_in[0]])  # a contact on a face whose normal is n_in
    u = 0.001 * np.array([np.cos(angle + push), np.sin(angle + push)])
    twist, _, mode = contact_twist(p[None], n_in[None], u[None], np.array([mu]), np.array([c]))
    expected, residual = _lcp_contact(p, n_in, u, mu, c)
    assert residual < 1e-12
    scale = np.linalg.norm(u)
    # SLSQP's own accuracy is about 1e-5 of the twist (a 16 rad/m turn rate came out 2.8e-4 off).
    np.testing.assert_allclose(twist[0] / scale, expected / scale, rtol=1e-4, atol=2e-4)
    assert mode[0] in (STICKING, SLIDING_LEFT, SLIDING_RIGHT)
    # The compiled kernel's scalar solution is the same one.
    *scalar, scalar_mode = contact_twist_scalar(p[0], p[1], n_in[0], n_in[1], u[0], u[1], mu, c * c)
    np.testing.assert_allclose(scalar, twist[0], rtol=1e-12, atol=1e-18)
    assert scalar_mode == mode[0]


@settings(max_examples=60, deadline=None)
@given(angle=st.floats(-np.pi, np.pi), px=st.floats(-0.06, 0.06), push=st.floats(-1.5, 1.5),
       mu=st.floats(0.0, 1.0), c=st.floats(0.01, 0.06))
@example(angle=0.0, px=-0.03125, push=-1.5, mu=1.0, c=0.015625)  # behind both motion-cone edges
def test_twist_satisfies_limit_surface_identity(angle, px, push, mu, c):
    """The twist is normal to the ellipsoid at the contact wrench, the wrench is in the friction
    cone (on its edge when sliding), and the contact point keeps up with the pusher along the normal."""
    n_in = np.array([np.cos(angle), np.sin(angle)])
    tang = np.array([-n_in[1], n_in[0]])
    p = -0.05 * n_in + px * tang
    u = 0.001 * np.array([np.cos(angle + push), np.sin(angle + push)])
    twist, force, mode = contact_twist(p[None], n_in[None], u[None], np.array([mu]), np.array([c]))
    twist, force = twist[0], force[0]
    wrench = np.array([force[0], force[1], p[0] * force[1] - p[1] * force[0]])
    gradient = wrench * np.array([1.0, 1.0, 1.0 / c**2])  # grad of fx^2 + fy^2 + m^2 / c^2, up to 2
    assert np.linalg.norm(np.cross(twist, gradient)) <= 1e-9 * max(1e-12, np.linalg.norm(twist) ** 2) + 1e-15
    fn, ft = force @ n_in, force @ tang
    if mode[0] == NO_CONTACT:
        assert u @ n_in <= 0 and np.allclose(twist, 0)
        return
    assert fn > 0 and abs(ft) <= mu * fn * (1 + 1e-9) + 1e-15
    v_contact = twist[:2] + twist[2] * np.array([-p[1], p[0]])
    assert v_contact @ n_in == pytest.approx(u @ n_in, rel=1e-9, abs=1e-15)
    if mode[0] == STICKING:
        np.testing.assert_allclose(v_contact, u, atol=1e-12)
    else:
        assert abs(ft) == pytest.approx(mu * fn, rel=1e-9)
        slip = (u - v_contact) @ tang  # the pusher's slip along the object, left positive
        # (non-strict: with mu = 0 or a push along the cone edge the slip can be exactly zero)
        assert slip * (1 if mode[0] == SLIDING_LEFT else -1) >= -1e-15
        assert ft * slip >= -1e-18  # friction on the object is dragged along with the slipping pusher


# --- whole pushes -----------------------------------------------------------------------------------

def test_registered_under_its_name():
    model = get_model("limit-surface")
    assert isinstance(model, LimitSurfaceModel) and model.name == "limit-surface"


def test_centre_push_translates_by_the_push_after_contact():
    box = Polygon.box(0.10, 0.15)
    model = LimitSurfaceModel()
    starts = np.array([[-0.08, 0.0], [0.0, -0.11]])
    out = model.rollout(box, np.zeros((2, 3)), starts, np.array([0.0, np.pi / 2]), np.array([0.06, 0.05]),
                        _params(2), R_TIP, record_modes=True)
    gap = np.array([0.08 - 0.05 - R_TIP, 0.11 - 0.075 - R_TIP])
    np.testing.assert_allclose(out.poses[:, 2], 0.0, atol=1e-12)
    np.testing.assert_allclose(out.poses[0, :2], [0.06 - gap[0], 0.0], atol=1e-9)
    np.testing.assert_allclose(out.poses[1, :2], [0.0, 0.05 - gap[1]], atol=1e-9)
    assert out.mode_sequence(0) == ["NO_CONTACT", "STICKING"]


def test_off_centre_push_turns_as_the_torque_says():
    box = Polygon.box(0.10, 0.10)
    out = LimitSurfaceModel().rollout(box, np.zeros((2, 3)), np.array([[-0.07, 0.03], [-0.07, -0.03]]),
                                      np.zeros(2), np.full(2, 0.05), _params(2), R_TIP)
    assert out.poses[0, 2] < -0.05 and out.poses[1, 2] > 0.05  # above the COF turns clockwise


@settings(max_examples=25, deadline=None)
@given(offset=st.floats(-0.07, 0.07), angle=st.floats(-0.6, 0.6), theta=st.floats(-np.pi, np.pi),
       mu=st.floats(0.0, 0.9), tau=st.floats(0.1, 1.0))
def test_mirror_push_mirrors(offset, angle, theta, mu, tau):
    """Mirroring the world about the x axis (a box symmetric about its own x axis) mirrors the result."""
    box = Polygon.box(0.10, 0.15)
    model = LimitSurfaceModel(step=0.001, torque_from="tau")
    pose = np.array([[0.02, 0.01, theta], [0.02, -0.01, -theta]])
    local = np.array([-0.09, offset])
    c, s = np.cos(theta), np.sin(theta)
    start = pose[0, :2] + [c * local[0] - s * local[1], s * local[0] + c * local[1]]
    starts = np.array([start, [start[0], -start[1]]])
    dirs = np.array([theta + angle, -(theta + angle)])
    out = model.rollout(box, pose, starts, dirs, np.full(2, 0.06), _params(2, mu, tau), R_TIP, record_modes=True)
    a, b = out.poses
    np.testing.assert_allclose([b[0], -b[1]], a[:2], atol=1e-9)
    assert float(np.angle(np.exp(1j * (a[2] + b[2])))) == pytest.approx(0.0, abs=1e-9)
    swap = {SLIDING_LEFT: SLIDING_RIGHT, SLIDING_RIGHT: SLIDING_LEFT}
    assert [swap.get(m, m) for m in out.modes[0]] == list(out.modes[1])


def test_tip_meets_the_contact_exactly_and_goes_round_a_corner():
    box = Polygon.box(0.10, 0.10)
    # Off-centre with low friction: the box turns until the contact leaves the face round a corner.
    out = LimitSurfaceModel().rollout(box, np.zeros((1, 3)), np.array([[-0.08, 0.045]]), np.zeros(1),
                                      np.array([0.15]), _params(1, mu_p=0.0), R_TIP, record_modes=True)
    assert out.poses[0, 2] < -0.3
    assert "SLIDING_RIGHT" in out.mode_sequence(0) or "SLIDING_LEFT" in out.mode_sequence(0)


def _cof_inside(shape, rng, n):
    """(n, 2) centres of friction within 5 mm of the origin, those outside the outline (refused) moved to the
    centroid."""
    cof = np.column_stack([rng.uniform(-0.005, 0.005, n), rng.uniform(-0.005, 0.005, n)])
    cof[shape.signed_distance(cof) >= 0] = shape.centroid
    return cof


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_random_valid_pushes_give_finite_poses_and_the_tip_never_ends_inside(seed):
    rng = np.random.default_rng(seed)
    n = 16
    shape = _random_convex(rng)
    poses = np.column_stack([rng.uniform(-0.1, 0.1, (n, 2)), rng.uniform(-np.pi, np.pi, n)])
    bearing = rng.uniform(-np.pi, np.pi, n)
    starts = poses[:, :2] + 0.2 * np.column_stack([np.cos(bearing), np.sin(bearing)])
    dirs = bearing + np.pi + rng.uniform(-0.4, 0.4, n)
    dist = rng.uniform(0.0, 0.3, n)
    mu_s, mu_p, tau, mass = (rng.uniform(0.2, 0.5, n), rng.uniform(0.0, 1.0, n), rng.uniform(0.05, 1.0, n),
                             rng.uniform(0.1, 0.5, n))
    cof = _cof_inside(shape, rng, n)
    params = PhysicalParams(mu_s, mu_p, tau, mass, cof[:, 0], cof[:, 1])
    model = LimitSurfaceModel(step=0.002, torque_from="tau" if seed % 2 else "pressure")
    out = model.rollout(shape, poses, starts, dirs, dist, params, R_TIP)
    assert np.all(np.isfinite(out.poses))
    end = starts + dist[:, None] * np.column_stack([np.cos(dirs), np.sin(dirs)])
    c, s = np.cos(out.poses[:, 2]), np.sin(out.poses[:, 2])
    rel = end - out.poses[:, :2]
    local = np.column_stack([c * rel[:, 0] + s * rel[:, 1], -s * rel[:, 0] + c * rel[:, 1]])
    assert np.all(shape.signed_distance(local) >= R_TIP - 1e-7)


def test_the_kernels_start_check_is_starts_inside():
    """The compiled loop flags tip discs that start overlapping the object as `starts_inside` does."""
    rng = np.random.default_rng(3)
    n = 400
    shape = Polygon.box(0.10, 0.15)
    poses = np.column_stack([rng.uniform(-0.05, 0.05, (n, 2)), rng.uniform(-np.pi, np.pi, n)])
    starts = poses[:, :2] + rng.uniform(-0.09, 0.09, (n, 2))
    out = LimitSurfaceModel().rollout(shape, poses, starts, rng.uniform(-np.pi, np.pi, n), np.full(n, 0.02),
                                      _params(n), R_TIP)
    expected = starts_inside(shape, poses, starts, R_TIP)
    assert 0 < expected.sum() < n
    np.testing.assert_array_equal(out.starts_inside, expected)


def test_same_input_same_numbers_and_batch_independence():
    box = Polygon.box(0.1, 0.15)
    starts = np.array([[-0.08, 0.02], [-0.08, -0.05]])
    model = LimitSurfaceModel()
    both = model.rollout(box, np.zeros((2, 3)), starts, np.zeros(2), np.full(2, 0.05), _params(2), R_TIP)
    one = model.rollout(box, np.zeros((1, 3)), starts[1:], np.zeros(1), np.full(1, 0.05), _params(1), R_TIP)
    np.testing.assert_array_equal(both.poses[1], one.poses[0])


def test_bad_input_is_refused_by_name():
    box = Polygon.box(0.1, 0.1)
    with pytest.raises(PushlabError, match="step"):
        LimitSurfaceModel(step=0.0)
    with pytest.raises(PushlabError, match="torque_from"):
        LimitSurfaceModel(torque_from="magic")
    with pytest.raises(PushlabError, match="starts"):
        LimitSurfaceModel().rollout(box, np.zeros((2, 3)), np.zeros((3, 2)), np.zeros(2), np.ones(2), _params(2))
    with pytest.raises(PushlabError, match="tau"):
        LimitSurfaceModel(torque_from="tau").rollout(box, np.zeros((1, 3)), [[-0.1, 0]], [0.0], [0.1],
                                                     _params(1, tau=0.0))


# --- the compiled kernel against the numpy oracle -------------------------------------------------------

def _random_convex(rng):
    """A random convex polygon of 3-8 vertices 3-8 cm from the origin, redrawn while it is a sliver
    (which Polygon refuses)."""
    while True:
        k = rng.integers(3, 9)
        ang = np.sort(rng.uniform(0, 2 * np.pi, k))
        radius = rng.uniform(0.03, 0.08, k)
        hull = convex_hull(np.stack([radius * np.cos(ang), radius * np.sin(ang)], 1))
        x, y = hull[:, 0], hull[:, 1]
        if len(hull) >= 3 and 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))) > 1e-4:
            return Polygon(hull)


def _random_batch(seed, n=24):
    rng = np.random.default_rng(seed)
    shape = _random_convex(rng)
    poses = np.column_stack([rng.uniform(-0.1, 0.1, (n, 2)), rng.uniform(-np.pi, np.pi, n)])
    bearing = rng.uniform(-np.pi, np.pi, n)
    starts = poses[:, :2] + 0.12 * np.column_stack([np.cos(bearing), np.sin(bearing)])
    dirs = bearing + np.pi + rng.uniform(-0.4, 0.4, n)
    dist = rng.uniform(0.0, 0.12, n)
    mu_p, tau = rng.uniform(0.0, 1.0, n), rng.uniform(0.05, 1.0, n)
    cof = _cof_inside(shape, rng, n)
    params = PhysicalParams(0.3, mu_p, tau, 0.2, cof[:, 0], cof[:, 1])
    return shape, poses, starts, dirs, dist, params


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), torque=st.sampled_from(["tau", "pressure"]))
def test_fixed_step_kernel_matches_the_numpy_oracle_to_1e9(seed, torque):
    shape, poses, starts, dirs, dist, params = _random_batch(seed)
    model = LimitSurfaceModel(step=0.001, exact=False, torque_from=torque)
    fast = model.rollout(shape, poses, starts, dirs, dist, params, R_TIP, record_modes=True)
    slow = model.rollout_numpy(shape, poses, starts, dirs, dist, params, R_TIP, record_modes=True)
    np.testing.assert_allclose(fast.poses, slow.poses, atol=1e-9, rtol=0)
    np.testing.assert_array_equal(fast.slip_rule_steps, slow.slip_rule_steps)
    for i in range(len(poses)):  # the numpy oracle steps through free motion; the kernel jumps
        assert [m for m in fast.mode_sequence(i) if m != "NO_CONTACT"] == [
            m for m in slow.mode_sequence(i) if m != "NO_CONTACT"]


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_closed_form_sticking_converges_to_fine_fixed_steps(seed):
    """The default (closed-form sticking, 0.5 mm sliding steps) is as close to a 0.05 mm integration
    as 0.5 mm fixed steps are."""
    shape, poses, starts, dirs, dist, params = _random_batch(seed, n=60)
    fine = LimitSurfaceModel(step=0.00005, exact=False).rollout(shape, poses, starts, dirs, dist, params, R_TIP)
    fixed = LimitSurfaceModel(exact=False).rollout(shape, poses, starts, dirs, dist, params, R_TIP)
    exact = LimitSurfaceModel().rollout(shape, poses, starts, dirs, dist, params, R_TIP, record_modes=True)
    assert np.any(exact.modes == STICKING)

    def err(out):
        d = out.poses - fine.poses
        return np.hypot(d[:, 0], d[:, 1]), np.abs(np.angle(np.exp(1j * d[:, 2])))

    (pe, ae), (pf, af) = err(exact), err(fixed)
    # Worst push: within 0.05 mm and 0.15 degrees of the fixed steps' worst (seed 1 with the centres of
    # friction kept inside the outline: 0.26 against 0.15 degrees).
    assert pe.max() <= pf.max() + 5e-5 and ae.max() <= af.max() + np.radians(0.15)
    assert pe.mean() <= 1.5 * pf.mean() + 1e-6 and ae.mean() <= 1.5 * af.mean() + 1e-5


@pytest.mark.parametrize("seed", [0, 2])
def test_stiff_turns_of_a_small_torque_ratio_stay_close_to_fine_steps(seed):
    """Small tau (c of 4-15 mm): the object's turn settles within a few mm of travel, stiff for long
    Runge-Kutta segments; the exact integration must stay near fine fixed steps over 20 cm pushes."""
    rng = np.random.default_rng(seed)
    n = 64
    box = Polygon.box(0.10, 0.15)
    starts = np.column_stack([np.full(n, -0.07), rng.uniform(-0.06, 0.06, n)])
    params = PhysicalParams(np.full(n, 0.4), rng.uniform(0.1, 0.8, n), rng.uniform(0.05, 0.2, n), np.full(n, 0.2),
                            rng.uniform(-0.01, 0.01, n), rng.uniform(-0.01, 0.01, n))
    args = (box, np.zeros((n, 3)), starts, rng.uniform(-0.5, 0.5, n), np.full(n, 0.2), params, R_TIP)
    fine = LimitSurfaceModel(step=0.0001, exact=False, torque_from="tau").rollout(*args).poses
    fixed = LimitSurfaceModel(exact=False, torque_from="tau").rollout(*args).poses
    exact = LimitSurfaceModel(torque_from="tau").rollout(*args).poses
    err = [np.hypot(*(p[:, :2] - fine[:, :2]).T) for p in (exact, fixed)]
    assert err[0].mean() < 5 * err[1].mean() and err[0].mean() < 5e-4


def test_closed_form_sticking_of_a_point_pusher_is_one_segment_and_matches_fine_steps():
    # r = 0, high friction, off-centre: the contact sticks and the object turns towards the push line.
    box = Polygon.box(0.10, 0.10)
    args = (box, np.zeros((1, 3)), np.array([[-0.06, 0.02]]), np.zeros(1), np.array([0.05]),
            _params(1, mu_p=1.5))
    exact = LimitSurfaceModel().rollout(*args, 0.0, record_modes=True)
    fixed = [LimitSurfaceModel(step=h, exact=False).rollout(*args, 0.0).poses for h in (2e-5, 5e-6)]
    assert exact.mode_sequence(0) == ["NO_CONTACT", "STICKING"]
    assert exact.poses[0, 2] < -0.05
    # Fixed steps converge (first order) onto the closed form.
    gaps = [np.abs(f - exact.poses).max() for f in fixed]
    assert gaps[1] < 0.4 * gaps[0] and gaps[1] < 1e-5
