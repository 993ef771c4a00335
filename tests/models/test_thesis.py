"""Physics checks of the thesis model: analytic cases, symmetry, voting theorem, robustness."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pushlab.geometry import Polygon, Pose
from pushlab.models import get_model, predict
from pushlab.models.base import RESTING, ROTATION_ONLY, TRANSLATION_AND_ROTATION, TRANSLATION_ONLY
from pushlab.models.reference import contact_force_state
from pushlab.params import ParamPrior, PhysicalParams
from pushlab.push import Push

BOX = Polygon.box(0.10, 0.15)
PRIOR = ParamPrior.table_4_2(0.10)
MODEL = get_model("thesis")
R = 0.005


def centred_params(rng, n):
    p = PRIOR.sample(rng, n)
    return p.with_values(cof_x=np.zeros(n), cof_y=np.zeros(n))


def random_pushes(rng, n, reach=0.06):
    """Pushes starting on a ring around the box, aimed roughly at it."""
    ang = rng.uniform(-math.pi, math.pi, n)
    starts = np.stack([0.13 * np.cos(ang), 0.13 * np.sin(ang)], 1)
    dirs = ang + math.pi + rng.uniform(-1.0, 1.0, n)
    dists = rng.uniform(0.0, 0.07 + reach, n)
    return starts, dirs, dists


def test_centre_push_translates_by_the_distance_after_contact():
    rng = np.random.default_rng(1)
    n = 200
    params = centred_params(rng, n)
    starts = np.tile([-0.10, 0.0], (n, 1))
    dists = rng.uniform(0.046, 0.12, n)
    out = MODEL.rollout(BOX, np.zeros((n, 3)), starts, np.zeros(n), dists, params, R)
    # Contact when the tip centre reaches x = -0.055: the box moves by the rest of the push.
    assert np.allclose(out.poses[:, 0], dists - 0.045, atol=1e-9)
    assert np.allclose(out.poses[:, 1:], 0.0, atol=1e-12)


def test_contact_is_found_exactly_not_to_the_nearest_step():
    params = PRIOR.mean().with_values(cof_x=0.0, cof_y=0.0)
    for extra in (0.0, 1e-4, 3.3e-4):
        pose, _ = predict(MODEL, BOX, Pose(0, 0, 0), Push((-0.10, 0.0), 0.0, 0.045 + extra), params, R)
        assert pose.x == pytest.approx(extra, abs=1e-12)


def test_a_push_that_misses_leaves_the_box_where_it_was():
    pose, modes = predict(MODEL, BOX, Pose(0.01, 0.02, 0.3), Push((-0.2, 0.3), 0.0, 0.4), PRIOR.mean(), R)
    assert pose.as_array() == pytest.approx([0.01, 0.02, 0.3], abs=1e-15) and modes == ["NO_CONTACT"]


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_mirror_pushes_give_mirror_results(seed):
    rng = np.random.default_rng(seed)
    n = 50
    params = PRIOR.sample(rng, n)
    starts, dirs, dists = random_pushes(rng, n)
    poses = np.stack([rng.uniform(-0.02, 0.02, n), rng.uniform(-0.02, 0.02, n), rng.uniform(-0.5, 0.5, n)], 1)
    out = MODEL.rollout(BOX, poses, starts, dirs, dists, params, R)
    mirror = poses * [1, -1, -1]
    out_m = MODEL.rollout(BOX, mirror, starts * [1, -1], -dirs, dists, params.with_values(cof_y=-params.cof_y), R)
    assert np.allclose(out_m.poses, out.poses * [1, -1, -1], atol=1e-9)


@settings(max_examples=30, deadline=None)
@given(st.floats(0.01, 0.07), st.sampled_from([-1.0, 1.0]), st.integers(0, 2**32 - 1))
def test_off_centre_push_turns_the_way_the_voting_theorem_says(offset, side, seed):
    # Pushing the -x face along +x at y > 0: the push line and the cone edges pass above G, so
    # all votes (or the majority) are clockwise; below G, counter-clockwise. Near the centre line
    # the torque may be too small to turn the box at all (TRANSLATION_ONLY).
    params = centred_params(np.random.default_rng(seed), 1).take(0)
    y = side * offset
    pose, modes = predict(MODEL, BOX, Pose(0, 0, 0), Push((-0.07, y), 0.0, 0.05), params, R)
    assert pose.theta * side <= 1e-12
    assert (abs(pose.theta) > 1e-6) == (modes != ["NO_CONTACT", "TRANSLATION_ONLY"])


def test_mean_parameters_turn_an_off_centre_push_clockwise():
    pose, _ = predict(MODEL, BOX, Pose(0, 0, 0), Push((-0.07, 0.04), 0.0, 0.05), PRIOR.mean(), R)
    assert pose.theta < -0.05


@settings(max_examples=10, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_no_nan_and_the_tip_never_ends_inside(seed):
    # 10 examples x 1000 pushes = 10^4 random valid inputs, parameters over the prior and its edges.
    rng = np.random.default_rng(seed)
    n = 1000
    params = PRIOR.sample(rng, n)
    edge_cases = rng.random(n) < 0.2
    params = params.with_values(tau=np.where(edge_cases, 0.0, params.tau), mu_p=np.where(rng.random(n) < 0.1, 0.0,
                                                                                         params.mu_p))
    starts, dirs, dists = random_pushes(rng, n, reach=0.1)
    poses = np.zeros((n, 3))
    out = MODEL.rollout(BOX, poses, starts, dirs, dists, params, R)
    assert np.all(np.isfinite(out.poses))
    tips = starts + dists[:, None] * np.stack([np.cos(dirs), np.sin(dirs)], 1)
    for i in range(n):
        local = Pose.from_array(out.poses[i]).to_object(tips[i])
        assert float(BOX.signed_distance(local)) >= R - 1e-9


def test_degenerate_contacts_take_defined_branches():
    n_in, cc = (1.0, 0.0), (1e-3, 0.0)
    # No frictional torque and a force outside the cone: turning costs nothing.
    assert contact_force_state((0.0, -1.0), (0.0, 0.0), (1e-3, 1e-3), n_in, 0.5) == ROTATION_ONLY
    # A torque the cone cannot oppose, sliding it can: translation only.
    assert contact_force_state((-1.0, 0.0), (0.0, 10.0), cc, n_in, 0.1) == TRANSLATION_ONLY
    # Both frictions inside the cone: translation and rotation.
    assert contact_force_state((-1.0, 0.0), (0.0, 0.1), cc, n_in, 0.5) == TRANSLATION_AND_ROTATION
    # tau = 0, a push along a cone edge, a frictionless pusher: finite results.
    params = PhysicalParams(0.3, 0.0, 0.0, 0.2, 0.0, 0.0)
    edge = math.atan(0.6)
    for p, d in ((params, 0.0), (params.with_values(mu_p=0.6), edge), (params, 0.4)):
        pose, modes = predict(MODEL, BOX, Pose(0, 0, 0), Push((-0.07, 0.03), d, 0.06), p, R)
        assert np.all(np.isfinite(pose.as_array())) and modes


def test_resting_rule_keeps_the_tip_out_and_is_counted():
    # Where Alg 2.1 says RESTING while the tip moves on (oblique pushes near corners), the box gives
    # way along the normal and the tip slips: such pushes count the rule (all but those whose
    # RESTING step was a last sliver of travel, too short to move the box measurably).
    rng = np.random.default_rng(0)
    n = 3000
    starts, dirs, _ = random_pushes(rng, n)
    out = MODEL.rollout(BOX, np.zeros((n, 3)), starts, dirs, np.full(n, 0.12), PRIOR.sample(rng, n), R,
                        record_modes=True)
    resting = np.any(out.modes == RESTING, axis=1)
    assert resting.sum() > 10
    assert np.mean(out.slip_rule_steps[resting] > 0) > 0.9


@pytest.mark.parametrize("travel", [0.01, 0.03, 0.05])
def test_translation_and_rotation_follows_the_analytic_tractrix(travel):
    # Stuck contact (wide cone, little torque): G is dragged at constant distance L from the tip,
    # tan(psi/2) = tan(psi0/2) exp(s/L), psi the angle from the push to tip->G.
    params = PhysicalParams(0.3, 0.8, 0.05, 0.3, 0.0, 0.0)
    pose, modes = predict(MODEL, BOX, Pose(0, 0, 0), Push((-0.07, 0.03), 0.0, 0.015 + travel), params, R)
    assert modes == ["NO_CONTACT", "TRANSLATION_AND_ROTATION"]
    psi0, length = math.atan2(0.03, 0.055), math.hypot(0.055, 0.03)
    psi = 2.0 * math.atan(math.tan(psi0 / 2) * math.exp(travel / length))
    tip = np.array([-0.055 + travel, 0.03])
    centre = tip + length * np.array([math.cos(psi), -math.sin(psi)])
    assert pose.theta == pytest.approx(-(psi - psi0), abs=1e-12)
    assert pose.as_array()[:2] == pytest.approx(centre, abs=1e-12)


@pytest.mark.parametrize("travel", [0.005, 0.02, 0.04])
def test_translation_only_slips_along_the_edge_and_moves_the_box_along_cg(travel):
    # thesis (slip reading): a push along +x onto the -x face 1 cm off G, with all the torque the
    # contact can oppose (tau = 1), is TRANSLATION_ONLY with its force outside the cone, so the
    # contact slips: the box moves along CG as far as keeps the tip on the face, dx = ds,
    # dy = -y_c ds / (W / 2), y_c the contact's offset from G along the face, so (the exact segment)
    # y_c = 0.01 e^(2 s / W) while the tip's line stays at y = 0.01.
    params = PhysicalParams(0.4, 0.6, 1.0, 0.2, 0.0, 0.0)
    pose, modes = predict(MODEL, BOX, Pose(0, 0, 0), Push((-0.07, 0.01), 0.0, 0.015 + travel), params, R)
    assert modes == ["NO_CONTACT", "TRANSLATION_ONLY"]
    y_c = 0.01 * math.exp(2.0 * travel / 0.10)
    assert pose.as_array() == pytest.approx([travel, 0.01 - y_c, 0.0], abs=1e-12)
    literal, literal_modes = predict(get_model("thesis-literal"), BOX, Pose(0, 0, 0),
                                     Push((-0.07, 0.01), 0.0, 0.015 + travel), params, R)
    assert literal_modes == modes
    assert literal.as_array() == pytest.approx([travel, 0.0, 0.0], abs=1e-12)


def test_slipping_contact_reaches_rotation_once_it_has_slid_far_enough():
    # The same push, longer: the contact slides away from G until Alg 2.1 finds a rotating state.
    params = PhysicalParams(0.4, 0.6, 1.0, 0.2, 0.0, 0.0)
    pose, modes = predict(MODEL, BOX, Pose(0, 0, 0), Push((-0.07, 0.01), 0.0, 0.1), params, R)
    assert modes == ["NO_CONTACT", "TRANSLATION_ONLY", "TRANSLATION_AND_ROTATION"]
    assert pose.theta < -0.1  # pushed left of G along +x: clockwise
