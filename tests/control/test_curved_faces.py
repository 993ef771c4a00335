"""Curved pushed faces: found on smooth outlines, the pusher-slider on them against its plain form and analytic
cases (its Jacobians: test_pusher_slider), their goal paths, and the loop closed on the model world pushing
butter's waist."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pushlab.control.contact_curves import ARM_TOL, MAX_TURN, START_RATIO, arc_displacement, smoothed_outline
from pushlab.control.pusher_slider import PusherSlider
from pushlab.control.references import make_reference, parse_path
from pushlab.geometry import Polygon, Pose, pose_distance
from pushlab.models.limit_surface import torque_ratio
from pushlab.params import ParamPrior
from pushlab.shapes import parse_shape

BUTTER = parse_shape("butter")
ELLIPSE = parse_shape("ellip3")  # semi-axes 0.052 (x) and 0.078 (y) m
MEAN = ParamPrior.for_shape(BUTTER).mean()
FACES = PusherSlider.curved(BUTTER, MEAN)
WAIST = next(f for f in FACES if f.n[0] > 0.9)  # the left waist, pushed along +x


def test_polygons_have_no_curved_faces_and_smooth_outlines_do():
    for name in ("box:0.10x0.15", "tri1", "hex"):
        shape = parse_shape(name)
        assert PusherSlider.curved(shape, ParamPrior.for_shape(shape).mean()) == []
    assert len(FACES) >= 2
    sides = sorted(round(float(f.n[0])) for f in FACES if abs(f.n[0]) > 0.9)
    assert sides == [-1, 1]  # both waists, their normals along -x and +x


def test_a_disc_has_no_curved_face_every_normal_passes_through_its_centre():
    """A circle's pushes all point at its centre: none turns it, so no face has a moment arm to steer with."""
    disc = Polygon(0.05 * np.column_stack([np.cos(a := np.linspace(0, 2 * np.pi, 200, endpoint=False)), np.sin(a)]))
    assert PusherSlider.curved(disc, ParamPrior.for_shape(disc).mean()) == []


def test_an_ellipses_faces_have_its_analytic_curvature_at_their_centres():
    """At the end of semi-axis b (the other a) an ellipse's curvature is b / a^2."""
    faces = PusherSlider.curved(ELLIPSE, ParamPrior.for_shape(ELLIPSE).mean())
    a, b = 0.052, 0.078
    for face in faces:
        k = face.frame(0.0)[3][0]
        expected = b / a**2 if abs(face.foot[1]) > abs(face.foot[0]) else a / b**2
        assert k == pytest.approx(expected, rel=0.1), (face.foot, k)


def test_the_smoothed_outline_of_a_convex_shape_has_a_positive_curvature_turning_once_round():
    points, angle, curvature = smoothed_outline(ELLIPSE)
    spacing = float(np.mean(np.hypot(*np.diff(points, axis=0).T)))
    assert curvature.min() > 0
    assert float(np.sum(curvature) * spacing) == pytest.approx(2 * math.pi, rel=0.02)


@pytest.mark.parametrize("face", FACES, ids=lambda f: f"vertex{f.edge}")
def test_every_face_faces_the_centre_of_friction_and_steers_more_further_out(face):
    s = np.linspace(*face.s_range, 101)
    p, n, _, _ = face.frame(s)
    assert np.all(np.einsum("ij,ij->i", face.cof - p, n) > 0)
    arm, _ = face.moment_arms(s)
    assert abs(float(face.moment_arms(0.0)[0][0])) < 2e-3  # a push at the centre goes (nearly) straight
    rising = np.sign(arm[-1] - arm[0])
    assert np.all(rising * np.diff(arm) > -ARM_TOL)
    turn = np.abs(np.angle(np.exp(1j * (face.heading_at(s) - face.heading_offset))))
    assert turn.max() <= MAX_TURN + 0.05
    assert face.c == pytest.approx(START_RATIO * float(torque_ratio(BUTTER.vertices, face.cof[None])[0]))


def test_a_faces_samples_lie_on_the_arcs_between_them():
    curve = WAIST.curve
    steps = arc_displacement(curve.psi[:-1], curve.psi[1:], np.diff(curve.s))
    np.testing.assert_allclose(np.diff(curve.p, axis=0), steps, atol=1e-12)


places = st.floats(-0.04, 0.04)


@settings(max_examples=30, deadline=None)
@given(places, st.floats(-math.pi, math.pi))
def test_the_place_of_a_touching_tip_is_its_own_place_with_no_gap(s, theta):
    pose = Pose(0.02, -0.01, theta)
    z = np.array([pose.x, pose.y, pose.theta, s])
    place, gap = WAIST.place_of(pose, WAIST.tip_position(z))
    assert place == pytest.approx(s, abs=1e-6) and abs(gap) < 1e-6


@settings(max_examples=30, deadline=None)
@given(places, st.floats(0.0, 0.1), st.floats(-0.05, 0.05), st.floats(-0.05, 0.05))
def test_a_tip_moved_as_the_model_says_stays_on_the_curved_face_at_the_models_place(s, fn, ft, slip):
    """The tip's velocity (`tip_velocity`) and the state's rate (`dynamics`) agree: after a short step the tip is
    still touching, at the place the model moved the contact to (the disc rolling, slipping, the face curving)."""
    z = np.array([0.0, 0.0, 0.3, s])
    u = np.array([fn, ft, slip])
    dt = 1e-4
    z_next = z + dt * WAIST.dynamics(z, u)
    tip_next = WAIST.tip_position(z) + dt * WAIST.tip_velocity(z, u)
    place, gap = WAIST.place_of(Pose(*z_next[:3]), tip_next)
    assert place == pytest.approx(z_next[3], abs=2e-6) and abs(gap) < 2e-7


def test_a_push_at_the_waists_centre_goes_straight_and_one_below_it_turns_the_object_left():
    straight = WAIST.dynamics(np.array([0, 0, 0, 0.0]), np.array([0.05, 0, 0]))
    below = WAIST.dynamics(np.array([0, 0, 0, -0.02]), np.array([0.05, 0, 0]))
    assert abs(straight[2]) < 0.1 * abs(below[2]) and below[2] > 0
    # The waist is hollow: the contact below its centre is pushed along a normal turned towards -y.
    assert WAIST.normal(-0.02)[1] < -0.2


@pytest.mark.parametrize("seed", [0, 3])
def test_a_curved_goal_path_starts_at_the_start_and_ends_at_the_goal(seed):
    from pushlab.experiments.tracking import TrackConfig, _start

    start = _start(TrackConfig(path="goal:0.10,0.10,90", shape="butter", seed=seed))
    ref = make_reference("goal:0.10,0.10,90", WAIST, start, 0.05)
    z, _ = ref.states([0.0, ref.duration + 1.0])
    assert pose_distance(Pose(*z[0, :3]), start) < 1e-6
    goal = Pose(*parse_path("goal:0.10,0.10,90")[1][:2], math.radians(90.0))
    assert math.hypot(z[1, 0] - goal.x, z[1, 1] - goal.y) < 1e-6
    assert abs(math.remainder(z[1, 2] - goal.theta, 2 * math.pi)) < 1e-6
    theta = ref.states(np.linspace(0, ref.duration, 400))[0][:, 2]
    assert np.max(np.abs(np.diff(theta))) < 0.05  # the object's heading turns smoothly; the COF's may jump


def test_the_loop_turns_butter_on_its_waist_to_the_goal_on_the_model_world():
    from pushlab.experiments.tracking import TrackConfig, run

    _, out, _ = run(TrackConfig(path="goal:0.10,0.10,90", shape="butter", seed=0, world="model",
                                perception="perfect"))
    assert out["reached"] and out["final_position_error"] < 0.005, out
