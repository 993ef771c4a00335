"""The slip reading's exact TRANSLATION_ONLY segments: the analytic offset w(s) and the limit of fine steps.

While the contact slips the box translates along CG by as much as keeps the tip on the edge; with the
contact at offset w along the edge's tangent t from G's foot and G at depth d, dw/ds = a + b w
(a = u.t, b = u.n_in / d), so w(s) = (w0 + a / b) e^(b s) - a / b. The model takes a slipping stretch as one
such segment, to the edge's end, the push's end or the change of state. On a convex outline only: a
non-convex one keeps the step-by-step slip, which is what the fine-step comparison below uses.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from pushlab.geometry import Polygon, Pose
from pushlab.models import get_model, predict
from pushlab.models.base import TRANSLATION_ONLY, starts_inside
from pushlab.models.reference import contact_state
from pushlab.models.thesis import ThesisModel
from pushlab.params import PhysicalParams
from pushlab.push import Push

BOX = Polygon.box(0.10, 0.15)
# The same box with a shallow notch in its +x face: not convex, so its slips are stepped, and far from
# every push below, which meets the -x face and travels too little to reach it.
NOTCHED = Polygon([[-0.05, -0.075], [0.05, -0.075], [0.05, -0.01], [0.045, 0.0], [0.05, 0.01], [0.05, 0.075],
                   [-0.05, 0.075]])
R = 0.005


@pytest.mark.parametrize("angle,travel", [(0.1, 0.02), (-0.15, 0.03), (0.2, 0.01)])
def test_slip_offset_follows_the_exponential(angle, travel):
    """An oblique push onto the -x face 1 cm off G, all the torque the contact can oppose (tau = 1): the
    contact slips the whole way; x advances with the tip, the contact's offset y_c from G obeys
    dy_c/ds = u_y + (u_x / d) y_c (d = W / 2), y_c(s) = (y0 + u_y d / u_x) e^(u_x s / d) - u_y d / u_x."""
    params = PhysicalParams(0.4, 0.6, 1.0, 0.2, 0.0, 0.0)
    ux, uy = math.cos(angle), math.sin(angle)
    gap = 0.015 / ux  # tip travel from x = -0.07 to the face's offset line x = -0.055
    start = (-0.07, 0.01 - uy * gap)
    pose, modes = predict(get_model("thesis"), BOX, Pose(0, 0, 0), Push(start, angle, gap + travel), params, R)
    assert modes == ["NO_CONTACT", "TRANSLATION_ONLY"]
    d, y0 = 0.05, 0.01
    y_c = (y0 + uy * d / ux) * math.exp(ux * travel / d) - uy * d / ux
    tip_y = 0.01 + uy * travel
    assert pose.as_array() == pytest.approx([ux * travel, tip_y - y_c, 0.0], abs=1e-12)


def _face_pushes(n, seed):
    """n pushes onto the -x face of the box at the origin, random offsets, directions and parameters."""
    rng = np.random.default_rng(seed)
    starts = np.column_stack([np.full(n, -0.07), rng.uniform(-0.06, 0.06, n)])
    dirs = rng.uniform(-0.6, 0.6, n)
    dists = rng.uniform(0.02, 0.08, n)
    params = PhysicalParams(mu_s=rng.uniform(0.1, 0.8, n), mu_p=rng.uniform(0.0, 1.2, n),
                            tau=rng.uniform(0.05, 1.0, n), mass=rng.uniform(0.1, 0.6, n),
                            cof_x=rng.uniform(-0.02, 0.02, n), cof_y=rng.uniform(-0.02, 0.02, n))
    return np.zeros((n, 3)), starts, dirs, dists, params


def _pose_error(a, b):
    pos = np.hypot(a[:, 0] - b[:, 0], a[:, 1] - b[:, 1])
    ang = np.abs((a[:, 2] - b[:, 2] + math.pi) % (2 * math.pi) - math.pi)
    return pos, ang


def test_exact_slip_segments_are_the_limit_of_fine_steps():
    """The exact segments against 0.01 mm steps of the slip (the notched box, every state at 0.01 mm):
    within 0.03 mm and 0.03 deg on every push, 0.002 mm on average (measured: 0.008 mm, 0.011 deg,
    0.0005 mm), a third of the pushes slipping and many of those changing state after the slip; 1 mm
    steps of the slip are ten times further off."""
    poses, starts, dirs, dists, params = _face_pushes(300, 11)
    exact = ThesisModel(step=1e-5).rollout(BOX, poses, starts, dirs, dists, params, R, record_modes=True)
    stepped = ThesisModel(step=1e-5).rollout(NOTCHED, poses, starts, dirs, dists, params, R)
    slipped = np.any(exact.modes == TRANSLATION_ONLY, axis=1)
    last = np.array([row[row >= 0][-1] for row in exact.modes])
    assert slipped.mean() > 0.25
    assert np.sum(slipped & (last != TRANSLATION_ONLY)) > 20  # slips that end in a change of state
    pos, ang = _pose_error(exact.poses, stepped.poses)
    assert pos.max() < 3e-5 and np.degrees(ang).max() < 0.03
    assert pos.mean() < 2e-6
    coarse = ThesisModel(step=1e-3).rollout(NOTCHED, poses, starts, dirs, dists, params, R)
    exact_coarse = ThesisModel(step=1e-3).rollout(BOX, poses, starts, dirs, dists, params, R)
    assert _pose_error(exact_coarse.poses, coarse.poses)[0].mean() > 10 * pos.mean()


def test_translation_only_holds_on_one_interval_of_the_offset():
    """What the segment's bisection relies on: along a slipping contact's edge (u, n, d fixed), the offsets w
    where Alg 2.1 decides TRANSLATION_ONLY form one interval (or none), on random contacts and parameters."""
    rng = np.random.default_rng(5)
    n = (0.0, -1.0)  # outward normal of an edge along x; G at depth d above it
    widths = 0
    for _ in range(150):
        d, phi = rng.uniform(0.005, 0.08), rng.uniform(0.05, math.pi - 0.05)
        u = (math.cos(phi), math.sin(phi))
        weight, r_max = rng.uniform(0.1, 5.0), rng.uniform(d, 0.12)
        torque, mu_p = rng.uniform(0.01, 1.0) * weight * r_max, rng.uniform(0.0, 1.2)
        ws = np.linspace(-0.1, 0.1, 801)
        inside = np.array([contact_state((w, -d), n, u, weight, torque, mu_p) == TRANSLATION_ONLY for w in ws])
        assert np.sum(np.diff(inside.astype(int)) == 1) + inside[0] <= 1
        widths += inside.any()
    assert widths > 50  # most draws do slip somewhere


@pytest.mark.parametrize("shape", [BOX, NOTCHED], ids=["box", "notched"])
def test_kernel_reports_the_starts_inside_as_the_outline_does(shape):
    """The kernel's own start query (it tells which tip discs start overlapping) agrees with
    `starts_inside` (shapely's signed distance), near the outline and far from it."""
    rng = np.random.default_rng(3)
    n = 2000
    poses = np.column_stack([rng.uniform(-0.05, 0.05, n), rng.uniform(-0.05, 0.05, n), rng.uniform(-3, 3, n)])
    starts = poses[:, :2] + rng.uniform(-0.12, 0.12, (n, 2))
    out = ThesisModel().rollout(shape, poses, starts, np.zeros(n), np.zeros(n),
                                PhysicalParams(0.4, 0.5, 0.3, 0.2, 0.0, 0.0), R)
    expected = starts_inside(shape, poses, starts, R)
    assert 0.2 * n < expected.sum() < 0.8 * n
    np.testing.assert_array_equal(out.starts_inside, expected)
