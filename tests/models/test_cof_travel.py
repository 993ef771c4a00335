"""How far the thesis model moves the centre of friction G, against how far the tip travels.

Fuzzing found G moving farther than the tip's travel d (20 mm tip, 1-4 cm polygons, G just inside a
vertex). Two causes, both checked here on a seeded batch of such pushes:
- a tip that starts overlapping the object: the no-penetration rule shoves the box out by the depth,
  whatever d is (now flagged by `Rollout.starts_inside`);
- a disc tip at a vertex: TRANSLATION_AND_ROTATION drags G towards the contact point C (a tractrix, so
  G travels no farther than C does), and C sits on the disc's rim, not at its centre: while the box
  turns the vertex rolls round the rim, so C travels up to d plus r times the turn. A point tip
  (r = 0) starting outside never moves G farther than d.
Both hold for the stuck reading (`thesis-literal`), checked here. The slip reading (`thesis`) moves the
box along CG while the contact slides, at the speed that keeps the tip on the edge: when CG is more
oblique to the edge than the push, G outruns the tip (3 of 17,577 of these pushes, up to 1.4 mm).
"""

import numpy as np
import pytest

from pushlab.geometry import MIN_AREA, Polygon, convex_hull, wrap_angle
from pushlab.models.thesis import ThesisModel
from pushlab.params import PhysicalParams

SHAPES, PER_SHAPE = 40, 600
STUCK = ThesisModel(slip=False)  # the stuck reading, `thesis-literal`


def _area(v: np.ndarray) -> float:
    return 0.5 * abs(float(np.sum(v[:, 0] * np.roll(v[:, 1], -1) - v[:, 1] * np.roll(v[:, 0], -1))))


def _batches(seed: int, tip_radius: float):
    rng = np.random.default_rng(seed)
    for _ in range(SHAPES):
        hull = np.zeros((3, 2))
        while _area(hull) < MIN_AREA:  # no sliver: outlines need an area (1 cm^2)
            k = rng.integers(3, 8)
            ang, rad = np.sort(rng.uniform(0, 2 * np.pi, k)), rng.uniform(0.01, 0.04, k)
            hull = convex_hull(np.stack([rad * np.cos(ang), rad * np.sin(ang)], 1))
        shape = Polygon(hull)
        n = PER_SHAPE
        vertex = shape.vertices[rng.integers(0, len(shape), n)]
        cof = vertex + (shape.centroid - vertex) * rng.uniform(0.001, 0.05, n)[:, None]  # just inside a vertex
        poses = np.column_stack([rng.uniform(-0.05, 0.05, (n, 2)), rng.uniform(-np.pi, np.pi, n)])
        bearing = rng.uniform(-np.pi, np.pi, n)
        reach = rng.uniform(0.0, shape.max_radius() + tip_radius + 0.01, n)  # some starts overlap the box
        starts = poses[:, :2] + reach[:, None] * np.column_stack([np.cos(bearing), np.sin(bearing)])
        dirs = bearing + np.pi + rng.uniform(-0.6, 0.6, n)
        dist = rng.uniform(0.0, 0.1, n)
        params = PhysicalParams(rng.uniform(0.2, 0.5, n), rng.uniform(0.0, 1.0, n), rng.uniform(0.0, 1.0, n),
                                rng.uniform(0.1, 0.5, n), cof[:, 0], cof[:, 1])
        out = STUCK.rollout(shape, poses, starts, dirs, dist, params, tip_radius)
        yield cof, poses, dist, out


def _cof_travel(cof, before, after):
    def world(p):
        c, s = np.cos(p[:, 2]), np.sin(p[:, 2])
        return np.column_stack([p[:, 0] + c * cof[:, 0] - s * cof[:, 1], p[:, 1] + s * cof[:, 0] + c * cof[:, 1]])
    return np.linalg.norm(world(after) - world(before), axis=1)


def test_a_point_tip_starting_outside_never_moves_g_farther_than_it_travels():
    shoved = 0
    for cof, poses, dist, out in _batches(1, 0.0):
        over = _cof_travel(cof, poses, out.poses) - dist
        assert np.all(over[~out.starts_inside] <= 1e-9)
        shoved += int(np.sum(over[out.starts_inside] > 1e-9))
    assert shoved > 0  # the overlapping starts are what moved G farther


@pytest.mark.parametrize("seed", [2, 3])
def test_a_disc_tip_moves_g_at_most_r_times_the_turn_farther(seed):
    r = 0.02
    beyond = 0
    for cof, poses, dist, out in _batches(seed, r):
        outside = ~out.starts_inside
        over = (_cof_travel(cof, poses, out.poses) - dist)[outside]
        turn = np.abs(wrap_angle(out.poses[outside, 2] - poses[outside, 2]))
        assert np.all(over <= r * turn + 1e-9)
        beyond += int(np.sum(over > 1e-9))
    assert beyond > 0  # it does happen: the contact rolls round the rim
