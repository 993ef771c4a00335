"""The compiled batched thesis model against the scalar reference (`rollout_one`), push by push.

Pushes are drawn with a fixed seed: aimed at a random point of the box (most
hit, obliquely), at a vertex (corner pushes), and beside the box (misses), with
random poses and random parameters over and beyond Table 4.2's ranges.
Agreement: final pose within 1e-9 (m, rad), the same slip-rule count, the same
mode codes step by step.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from pushlab.geometry import Polygon
from pushlab.models.base import (
    NO_CONTACT,
    ROTATION_ONLY,
    TRANSLATION_AND_ROTATION,
    TRANSLATION_ONLY,
)
from pushlab.models.reference import rollout_one
from pushlab.models.thesis import ThesisModel
from pushlab.params import PhysicalParams

TOL = 1e-9
TIP = 0.005


def _pushes(shape: Polygon, n: int, seed: int):
    """n pushes (world frame) on `shape`: a third aimed inside, a third at corners, a third beside it."""
    rng = np.random.default_rng(seed)
    verts = shape.vertices
    reach = float(np.max(np.linalg.norm(verts, axis=1)))
    poses = np.column_stack([rng.uniform(-0.2, 0.2, n), rng.uniform(-0.2, 0.2, n), rng.uniform(-np.pi, np.pi, n)])
    kind = np.arange(n) % 3
    targets = np.empty((n, 2))
    inside = kind == 0
    lo, hi = verts.min(axis=0), verts.max(axis=0)
    targets[inside] = rng.uniform(lo * 0.95, hi * 0.95, (int(inside.sum()), 2))
    corner = kind == 1
    n_corner = int(corner.sum())
    targets[corner] = verts[rng.integers(0, len(verts), n_corner)] + rng.normal(0, 0.002, (n_corner, 2))
    beside = kind == 2
    side_ang = rng.uniform(-np.pi, np.pi, int(beside.sum()))
    targets[beside] = (reach + TIP + rng.uniform(0.0, 0.02, len(side_ang)))[:, None] * np.column_stack(
        [np.cos(side_ang), np.sin(side_ang)])
    approach = rng.uniform(-np.pi, np.pi, n)
    back = 2 * reach + TIP + 0.02  # every start clear of the box
    local_start = targets - back * np.column_stack([np.cos(approach), np.sin(approach)])
    local_start[beside] = targets[beside] - (reach + TIP + 0.02) * np.column_stack(
        [-np.sin(side_ang), np.cos(side_ang)])  # tangent to the circle round the box: passes beside it
    local_dir = approach.copy()
    local_dir[beside] = side_ang + np.pi / 2
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    starts = np.column_stack([poses[:, 0] + c * local_start[:, 0] - s * local_start[:, 1],
                              poses[:, 1] + s * local_start[:, 0] + c * local_start[:, 1]])
    dirs = local_dir + poses[:, 2]
    dists = rng.uniform(0.0, 0.25, n)
    params = PhysicalParams(
        mu_s=rng.uniform(0.1, 0.8, n), mu_p=rng.uniform(0.0, 1.2, n),
        tau=np.where(rng.random(n) < 0.1, 0.0, rng.uniform(0.0, 1.0, n)), mass=rng.uniform(0.1, 0.6, n),
        cof_x=rng.uniform(-0.02, 0.02, n), cof_y=rng.uniform(-0.02, 0.02, n))
    # A centre of friction outside the outline is refused: those drawn outside move to the centroid.
    cof = np.column_stack([params.cof_x, params.cof_y])
    cof[shape.signed_distance(cof) >= 0] = shape.centroid
    return poses, starts, dirs, dists, params.with_values(cof_x=cof[:, 0], cof_y=cof[:, 1])


def _reference(shape, poses, starts, dirs, dists, params, step=None, slip=True):
    out, modes, slips = [], [], []
    for i in range(len(poses)):
        p = params.take(i)
        kw = {"slip": slip} if step is None else {"step": step, "slip": slip}
        pose, m, k = rollout_one(shape.vertices, poses[i], starts[i], float(dirs[i]), float(dists[i]),
                                 float(p.mu_s), float(p.mu_p), float(p.tau), float(p.mass), float(p.cof_x),
                                 float(p.cof_y), TIP, **kw)
        out.append(pose)
        modes.append(m)
        slips.append(k)
    return np.array(out), modes, np.array(slips)


def _pose_error(a, b):
    d = np.abs(a - b)
    d[:, 2] = np.abs((a[:, 2] - b[:, 2] + math.pi) % (2 * math.pi) - math.pi)
    return d.max(axis=1)


SHAPES = {
    "box": Polygon.box(0.10, 0.15),
    "pentagon": Polygon([[0.05 * math.cos(a), 0.05 * math.sin(a)] for a in np.linspace(0, 2 * math.pi, 6)[:-1]]),
    "triangle": Polygon([[-0.04, -0.03], [0.06, -0.02], [0.0, 0.05]]),
}


@pytest.mark.parametrize("slip", [True, False], ids=["thesis", "thesis-literal"])
@pytest.mark.parametrize("name,n,seed", [("box", 240, 1), ("pentagon", 150, 2), ("triangle", 90, 3)])
def test_batched_matches_reference(name, n, seed, slip):
    shape = SHAPES[name]
    poses, starts, dirs, dists, params = _pushes(shape, n, seed)
    out = ThesisModel(slip=slip).rollout(shape, poses, starts, dirs, dists, params, TIP, record_modes=True)
    ref, ref_modes, ref_slips = _reference(shape, poses, starts, dirs, dists, params, slip=slip)
    err = _pose_error(out.poses, ref)
    assert err.max() < TOL, f"push {int(np.argmax(err))} differs by {err.max():.3g}"
    np.testing.assert_array_equal(out.slip_rule_steps, ref_slips)
    for i in range(n):
        row = out.modes[i]
        assert row[row >= 0].tolist() == ref_modes[i], f"modes of push {i}"
        assert np.all(row[len(ref_modes[i]):] == -1)
    # The sample exercises what it claims: misses, moved boxes, and every contact state.
    moved = _pose_error(ref, poses) > 1e-6
    assert 0.2 * n < moved.sum() < 0.9 * n
    seen = set(np.unique(out.modes).tolist())
    assert {NO_CONTACT, TRANSLATION_AND_ROTATION, ROTATION_ONLY}.issubset(seen)
    if name == "box":
        assert TRANSLATION_ONLY in seen


@pytest.mark.parametrize("slip", [True, False], ids=["thesis", "thesis-literal"])
def test_batched_matches_reference_other_step(slip):
    shape = SHAPES["box"]
    poses, starts, dirs, dists, params = _pushes(shape, 60, 7)
    out = ThesisModel(step=0.0025, slip=slip).rollout(shape, poses, starts, dirs, dists, params, TIP)
    ref, _, ref_slips = _reference(shape, poses, starts, dirs, dists, params, step=0.0025, slip=slip)
    assert _pose_error(out.poses, ref).max() < TOL
    np.testing.assert_array_equal(out.slip_rule_steps, ref_slips)


@pytest.mark.parametrize("slip", [True, False], ids=["thesis", "thesis-literal"])
def test_comparison_is_sensitive(slip):
    """A 1% change of one parameter moves the result far beyond the tolerance: the agreement is not vacuous."""
    shape = SHAPES["box"]
    poses, starts, dirs, dists, params = _pushes(shape, 60, 4)
    out = ThesisModel(slip=slip).rollout(shape, poses, starts, dirs, dists, params, TIP)
    bumped = params.with_values(cof_x=np.asarray(params.cof_x) + 0.001)
    ref, _, _ = _reference(shape, poses, starts, dirs, dists, bumped, slip=slip)
    assert _pose_error(out.poses, ref).max() > 1e3 * TOL


def test_the_two_readings_differ_only_where_translation_only_occurs():
    """The readings part exactly at TRANSLATION_ONLY: pushes that never reach it agree to round-off,
    and most that do end elsewhere."""
    shape = SHAPES["box"]
    poses, starts, dirs, dists, params = _pushes(shape, 240, 1)
    literal = ThesisModel(slip=False).rollout(shape, poses, starts, dirs, dists, params, TIP, record_modes=True)
    slipping = ThesisModel(slip=True).rollout(shape, poses, starts, dirs, dists, params, TIP)
    reached = np.any(literal.modes == TRANSLATION_ONLY, axis=1)
    err = _pose_error(literal.poses, slipping.poses)
    assert reached.sum() >= 5
    assert err[~reached].max() < TOL
    assert np.mean(err[reached] > 1e-4) > 0.5


def test_translation_segment_records_one_mode_per_step():
    """thesis-literal: a push along +x 1 cm off G with all the torque it can oppose (tau = 1) translates
    stuck: one exact segment, still recorded as one TRANSLATION_ONLY per 1 mm step, and the reference agrees."""
    shape = SHAPES["box"]
    params = PhysicalParams(0.4, 0.6, 1.0, 0.2, 0.0, 0.0)
    start, dist = np.array([[-0.07, 0.01]]), np.full(1, 0.055)
    out = ThesisModel(slip=False).rollout(shape, np.zeros((1, 3)), start, np.zeros(1), dist, params.as_arrays(1),
                                          TIP, record_modes=True)
    modes = out.modes[0].tolist()
    assert modes == [NO_CONTACT] + [TRANSLATION_ONLY] * 40  # 0.055 m minus the 0.015 m gap, in 1 mm steps
    np.testing.assert_allclose(out.poses[0], [0.04, 0.0, 0.0], atol=1e-12)
    ref, ref_modes, _ = _reference(shape, np.zeros((1, 3)), start, np.zeros(1), dist, params.as_arrays(1),
                                   slip=False)
    assert ref_modes[0] == modes
    assert _pose_error(out.poses, ref).max() < TOL


def test_batch_order_and_size_do_not_matter():
    shape = SHAPES["box"]
    poses, starts, dirs, dists, params = _pushes(shape, 50, 5)
    whole = ThesisModel().rollout(shape, poses, starts, dirs, dists, params, TIP).poses
    order = np.random.default_rng(0).permutation(50)
    shuffled = ThesisModel().rollout(shape, poses[order], starts[order], dirs[order], dists[order],
                                     params.take(order), TIP).poses
    np.testing.assert_array_equal(shuffled, whole[order])
    single = ThesisModel().rollout(shape, poses[3:4], starts[3:4], dirs[3:4], dists[3:4], params.take([3]), TIP)
    np.testing.assert_array_equal(single.poses[0], whole[3])
    assert ThesisModel().rollout(shape, poses[:0], starts[:0], dirs[:0], dists[:0], params.take([]), TIP,
                                 record_modes=True).modes.shape == (0, 0)
