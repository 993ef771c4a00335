"""Pointing a sweep by the known obstacles: the geometry against analytic cases, and the offsets of synthetic
sweeps (cast analytically against the obstacles and the table, then reported along the nominal directions as
the scanner's driver does) recovered, with an object the layout does not know standing in the way."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pushlab.experiments.obstacle_tasks import OBSTACLE_TASKS
from pushlab.obstacles import Layout, Obstacle
from pushlab.perception.scan_registration import pointing_offset, predicted_ranges, registered
from pushlab.perception.scanner import LaserScanner, beam_angles, beam_directions

SCANNER = LaserScanner()
ORIGIN = SCANNER.position


@settings(max_examples=60, deadline=None)
@given(st.floats(0.05, 1.4), st.floats(-1.2, 1.2))
def test_beam_angles_invert_beam_directions(tilt, pan):
    d = beam_directions(np.array([tilt]), np.array([pan]))
    assert np.linalg.norm(d[0]) == pytest.approx(1.0)
    t, p = beam_angles(d)
    assert t[0] == pytest.approx(tilt, abs=1e-9) and p[0] == pytest.approx(pan, abs=1e-9)


def test_scanner_directions_are_beam_directions():
    d = SCANNER.directions(0.3, 0.01, 0.02).reshape(SCANNER.n_lines, SCANNER.n_beams, 3)
    t, p = beam_angles(d.reshape(-1, 3))
    again = beam_directions(t, p).reshape(d.shape)
    assert np.allclose(again, d, atol=1e-12)


def test_predicted_range_is_the_table_or_the_nearer_obstacle():
    origin = np.array([0.0, 0.0, 1.0])
    layout = Layout([Obstacle("box", (0.0, 0.0), (0.1, 0.1), 0.0, 0.05)])
    down = np.array([[0.0, 0.0, -1.0]])
    assert predicted_ranges(origin, down, layout)[0] == pytest.approx(0.95)  # the obstacle's top
    slant = np.array([[0.6, 0.0, -0.8]])  # lands at x = 0.75: the table, past the obstacle
    assert predicted_ranges(origin, slant, layout)[0] == pytest.approx(1.25)
    up = np.array([[0.0, 0.0, 1.0]])
    assert math.isinf(predicted_ranges(origin, up, layout)[0])


def _sweep(layout: Layout, truth: Layout, tilt: float, pan: float, rng, line_sd: float = 0.0) -> np.ndarray:
    """A sweep whose beams really point `tilt` and `pan` (rad; plus per-line offsets of sd `line_sd`) off the
    nominal, cast against `truth` (obstacles and anything else standing there) and the table, ranges with the
    scanner's noise, reported along the nominal directions."""
    phase = float(rng.uniform())
    lines = pan + line_sd * rng.normal(0.0, 1.0, SCANNER.n_lines)
    nominal = SCANNER.directions(phase)
    true = SCANNER.directions(phase, tilt, lines)
    r = predicted_ranges(ORIGIN, true, truth)
    hit = np.isfinite(r) & (r < 5.0)
    r = r[hit] + rng.normal(0.0, SCANNER.range_noise, int(hit.sum()))
    return ORIGIN + r[:, None] * nominal[hit]


@pytest.mark.parametrize("task", ["around", "gap", "wall", "corner"])
def test_the_sweep_offsets_are_recovered_beside_each_preset(task):
    layout = OBSTACLE_TASKS[task].layout
    # the object, unknown to the layout, standing in front of the obstacles
    truth = Layout([*layout.obstacles, Obstacle("box", (0.05, 0.0), (0.10, 0.15), 0.2, 0.05)])
    rng = np.random.default_rng(3)
    errors = []
    for _ in range(6):
        tilt, pan = rng.normal(0.0, 1.0, 2) * [SCANNER.tilt_jitter, SCANNER.pan_jitter]
        est_tilt, est_pan = pointing_offset(_sweep(layout, truth, tilt, pan, rng), ORIGIN, layout,
                                            SCANNER.range_noise)
        errors.append((est_tilt - tilt, est_pan - pan))
    errors = np.degrees(np.abs(errors))
    assert errors[:, 0].max() < 0.1, errors  # deg
    assert errors[:, 1].max() < 0.3, errors


def test_registered_points_land_where_the_beams_hit():
    layout = OBSTACLE_TASKS["gap"].layout
    tilt, pan = math.radians(0.5), math.radians(3.0)
    phase = 0.4
    nominal = SCANNER.directions(phase)
    true = SCANNER.directions(phase, tilt, pan)
    r = predicted_ranges(ORIGIN, true, layout)
    hit = np.isfinite(r) & (r < 5.0)
    where = ORIGIN + r[hit, None] * true[hit]  # the beams' true hit points (noise-free ranges)
    reported = ORIGIN + r[hit, None] * nominal[hit]
    fixed = registered(reported, ORIGIN, layout, SCANNER.range_noise)
    before = np.median(np.linalg.norm(reported - where, axis=1))
    after = np.median(np.linalg.norm(fixed - where, axis=1))
    assert before > 0.03 and after < 0.1 * before, (before, after)


def test_without_obstacles_a_sweep_is_left_as_it_is():
    points = np.random.default_rng(0).normal(0.0, 0.1, (50, 3)) + [0.2, 0.0, 0.0]
    assert np.array_equal(registered(points, ORIGIN, Layout(), SCANNER.range_noise), points)
