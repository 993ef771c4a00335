"""PyBullet replay of real pushes: the same object, support and tip as the MuJoCo world."""

from __future__ import annotations

import numpy as np
import pytest

from pushlab.errors import PushlabError
from pushlab.realdata.evaluate import MIT_TIP_RADIUS
from pushlab.realdata.pybullet_replay import replay

SQUARE = np.array([[0.045, 0.045], [-0.045, 0.045], [-0.045, -0.045], [0.045, -0.045]])
# The same square as a five-vertex outline: not a box, so it is built from its convex mesh piece.
PENTAGON = np.array([[0.045, 0.045], [-0.045, 0.045], [-0.045, 0.0], [-0.045, -0.045], [0.045, -0.045]])


def _world(pose, local):
    c, s = np.cos(pose[2]), np.sin(pose[2])
    return np.array(pose[:2]) + [c * local[0] - s * local[1], s * local[0] + c * local[1]]


def test_a_centre_push_moves_the_box_straight_by_the_push_after_contact():
    # Tip 5 mm clear of the left face, 30 mm push through the centre: the box moves ~25 mm along x.
    pose = [0.3, -0.2, 0.4]  # off the origin: the replay moves it there and back
    start = _world(pose, [-0.045 - MIT_TIP_RADIUS - 0.005, 0.0])
    out = replay(SQUARE, [pose], [start], [pose[2]], [0.03], 0.02)
    moved = out[0, :2] - pose[:2]
    c, s = np.cos(pose[2]), np.sin(pose[2])
    assert moved @ [c, s] == pytest.approx(0.025, abs=0.002)
    assert abs(moved @ [-s, c]) < 0.001 and abs(out[0, 2] - pose[2]) < np.radians(1.0)


def test_off_centre_pushes_turn_away_mirrored_and_the_mesh_outline_pushes_like_the_box():
    start = -0.045 - MIT_TIP_RADIUS - 0.003
    starts = [[start, 0.03], [start, -0.03]]
    box = replay(SQUARE, np.zeros((2, 3)), starts, [0.0, 0.0], [0.03, 0.03], 0.02)
    assert box[0, 2] < -np.radians(5)  # pushed above the centre along +x: clockwise
    # Mirrored within Bullet's own asymmetry (its solver visits the contacts in order): 1 mm, 2 deg.
    np.testing.assert_allclose(box[1, :2], box[0, :2] * [1, -1], atol=1e-3)
    assert box[1, 2] == pytest.approx(-box[0, 2], abs=np.radians(2))
    mesh = replay(PENTAGON, np.zeros((1, 3)), starts[:1], [0.0], [0.03], 0.02)
    np.testing.assert_allclose(mesh[0, :2], box[0, :2], atol=2e-3)
    assert mesh[0, 2] == pytest.approx(box[0, 2], abs=np.radians(3))


def test_bad_pushes_are_refused():
    with pytest.raises(PushlabError, match="finite"):
        replay(SQUARE, [[0, 0, 0]], [[np.nan, 0.0]], [0.0], [0.03], 0.02)
    with pytest.raises(PushlabError, match="speed"):
        replay(SQUARE, [[0, 0, 0]], [[-0.06, 0.0]], [0.0], [0.03], 0.0)


def test_the_engine_prints_nothing_on_stdout(capfd):
    replay(SQUARE, np.zeros((1, 3)), [[-0.06, 0.0]], [0.0], [0.0], 0.02)  # a zero-length stroke
    assert capfd.readouterr().out == ""  # `evaluate --json` prints one JSON object
