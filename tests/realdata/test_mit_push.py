"""Readers of the MIT push dataset: the real files (when present) and clear errors on bad ones."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

from pushlab.errors import PushlabError
from pushlab.geometry import DISC_ORDER, Polygon
from pushlab.realdata import load_eval_dir, read_eval, read_trial
from pushlab.shapes import named_shape, read_shapes, shape_polygon

DATA = Path(os.environ.get("PUSHLAB_MIT_PUSH", Path(__file__).resolve().parents[2] / ".." / "shared" / "data"
                           / "mit-push"))
needs_data = pytest.mark.skipif(not (DATA / "eval").is_dir(),
                                reason=f"MIT push data not found at {DATA} (set PUSHLAB_MIT_PUSH)")


@needs_data
def test_eval_file_fields_and_baseline_error_match_the_readme():
    f = read_eval(DATA / "eval" / "abs_rect1_quadratic_v10.mat")
    assert (f.surface, f.shape, f.ls_type, f.vel, f.mu) == ("abs", "rect1", "quadratic", 10, 0.25)
    assert f.init_pose.shape == (len(f), 3) and f.init_tip.shape == (len(f), 2)
    np.testing.assert_allclose(np.hypot(*(f.final_tip - f.init_tip).T), 0.05, atol=2e-3)
    d = f.final_pose_sim - f.final_pose
    pos = 1000 * np.mean(np.hypot(d[:, 0], d[:, 1]))
    ang = np.degrees(np.mean(np.abs((d[:, 2] + np.pi) % (2 * np.pi) - np.pi)))
    assert (round(pos, 2), round(ang, 2)) == (3.35, 4.14)  # the README's published numbers


@needs_data
def test_groups_pair_the_two_baselines_and_count_each_push_once():
    groups = load_eval_dir(DATA)
    keys = [(g.surface, g.shape, g.vel) for g in groups]
    assert len(keys) == len(set(keys)) == len(list((DATA / "eval").glob("*.mat"))) // 2
    rect1 = next(g for g in groups if (g.shape, g.vel) == ("rect1", 10))
    q = read_eval(DATA / "eval" / "abs_rect1_quadratic_v10.mat")
    p = read_eval(DATA / "eval" / "abs_rect1_poly4_v10.mat")
    assert len(rect1) == len(q)
    np.testing.assert_array_equal(rect1.baselines["quadratic"], q.final_pose_sim)
    np.testing.assert_array_equal(rect1.baselines["poly4"], p.final_pose_sim)


@needs_data
def test_shapes_become_polygons_butter_non_convex_and_tri_centroid_off_origin():
    shapes = read_shapes(DATA / "shapes.json")
    assert {"rect1", "tri1", "butter", "ellip1", "hex"} <= set(shapes)
    butter = shape_polygon("butter", shapes["butter"])
    assert len(butter) == len(shapes["butter"]) and not butter.is_convex
    assert butter.hull.area > 1.1 * butter.area
    assert np.linalg.norm(Polygon(shapes["tri3"]).centroid) > 0.01
    assert np.linalg.norm(Polygon(shapes["rect1"]).centroid) < 1e-12


@needs_data
def test_raw_trial_time_series():
    path = next((DATA / "trials").glob("*.json"))
    trial = read_trial(path)
    assert trial.tip_pose.shape[1] == trial.object_pose.shape[1] == trial.ft_wrench.shape[1] == 4
    assert np.all(np.diff(trial.tip_pose[:, 0]) > 0)
    assert trial.info["shape"] == "hex" and trial.info["v"] == 150.0


def test_outline_signed_distance_of_a_non_convex_outline():
    notch = np.array([[0, 0], [4, 0], [4, 4], [2, 1], [0, 4]], float)  # a notch cut from the top
    sd = Polygon(notch).signed_distance(np.array([[1.0, 0.5], [2.0, 3.0], [5.0, 0.0]]))
    assert sd[0] < 0 and sd[1] > 0 and sd[2] == pytest.approx(1.0)


@pytest.mark.parametrize("reader, name", [(read_eval, "abs_rect1_quadratic_v10.mat"),
                                          (read_shapes, "shapes.json"), (read_trial, "trial.json")])
def test_missing_file_is_named(tmp_path, reader, name):
    with pytest.raises(PushlabError, match=f"{name}.*not found.*expected"):
        reader(tmp_path / name)


@pytest.mark.parametrize("reader, name, content", [
    (read_eval, "abs_rect1_quadratic_v10.mat", b"MATLAB 5.0 MAT-file garbage" + bytes(200)),
    (read_shapes, "shapes.json", b'{"shapes": {"rect1": [[0, 0], [1]]}}'),
    (read_shapes, "shapes.json", b"{not json"),
    (read_trial, "trial.json", json.dumps({"tip_pose": [[0, 1, 2]], "object_pose": [], "ft_wrench": []}).encode()),
])
def test_corrupt_file_is_named_with_what_was_expected(tmp_path, reader, name, content):
    path = tmp_path / name
    path.write_bytes(content)
    with pytest.raises(PushlabError, match=f"{name}: not a valid .*"):
        reader(path)


def test_mat_file_without_pushes_is_corrupt(tmp_path):
    import scipy.io

    path = tmp_path / "abs_rect1_quadratic_v10.mat"
    scipy.io.savemat(path, {"mu": 0.25, "shape_id": "rect1"})
    with pytest.raises(PushlabError, match="record_all"):
        read_eval(path)


def test_eval_dir_without_files(tmp_path):
    with pytest.raises(PushlabError, match="no eval files"):
        load_eval_dir(tmp_path)
    with pytest.raises(PushlabError, match="no such directory"):
        load_eval_dir(tmp_path / "nope")


@needs_data
def test_named_shapes_and_their_symmetry():
    orders = {name: named_shape(name, DATA / "shapes.json").symmetry_order for name in
              ("rect1", "rect2", "tri1", "ellip1", "ellip2", "hex", "butter")}
    assert orders["rect1"] == 4 and orders["rect2"] == 2 and orders["ellip2"] == 2 and orders["hex"] == 6
    assert orders["tri1"] == 1 and orders["ellip1"] >= DISC_ORDER
    assert orders["butter"] == 2  # the outline in shapes.json is point-symmetric


def test_unknown_shape_name_names_the_choices(tmp_path):
    path = tmp_path / "shapes.json"
    path.write_text('{"shapes": {"sq": [[0, 0], [0.1, 0], [0.1, 0.1], [0, 0.1]]}}')
    assert named_shape("sq", path).area == pytest.approx(0.01)
    with pytest.raises(PushlabError, match="names in .*: sq"):
        named_shape("square", path)
