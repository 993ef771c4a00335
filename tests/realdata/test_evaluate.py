"""`pushlab evaluate`: replaying real pushes, the traps of the data, and the command line."""

from __future__ import annotations

import dataclasses
import json
import os
from pathlib import Path

import numpy as np
import pytest

from pushlab.cli import main
from pushlab.realdata import PushGroup
from pushlab.realdata.evaluate import (
    MIT_TIP_RADIUS,
    curve_subsets,
    default_params,
    errors,
    fit,
    predict,
    prepare,
    replay_model,
    score,
    split,
)

DATA = Path(os.environ.get("PUSHLAB_MIT_PUSH", Path(__file__).resolve().parents[2] / ".." / "shared" / "data"
                           / "mit-push"))
needs_data = pytest.mark.skipif(not (DATA / "eval").is_dir(),
                                reason=f"MIT push data not found at {DATA} (set PUSHLAB_MIT_PUSH)")
SQUARE = np.array([[0.045, 0.045], [-0.045, 0.045], [-0.045, -0.045], [0.045, -0.045]])


def _group(init_tip, final_tip, pose=(0.0, 0.0, 0.0)):
    n = len(init_tip)
    poses = np.tile(pose, (n, 1))
    return PushGroup("abs", "rect1", 10, 0.25, poses, poses, np.asarray(init_tip, float),
                     np.asarray(final_tip, float), {"quadratic": poses, "poly4": poses})


def test_angle_errors_wrap_at_pi():
    pred = np.array([[0.0, 0.0, np.pi - 0.01], [0.001, 0.0, -3.0]])
    truth = np.array([[0.0, 0.0, -np.pi + 0.01], [0.0, 0.0, 3.0]])
    pos, ang = errors(pred, truth)
    np.testing.assert_allclose(ang, np.degrees([0.02, 2 * np.pi - 6.0]), atol=1e-9)
    np.testing.assert_allclose(pos, [0.0, 1.0])


def test_tips_starting_inside_are_moved_out_along_the_normal_and_counted():
    depth = 0.0015
    starts = [[-0.045 - MIT_TIP_RADIUS + depth, 0.01], [-0.06, 0.0]]
    replay = prepare(_group(starts, np.array(starts) + [0.05, 0.0]), SQUARE)
    assert replay.moved_out.tolist() == [True, False]
    np.testing.assert_allclose(replay.starts[0], [-0.045 - MIT_TIP_RADIUS - 1e-7, 0.01], atol=1e-12)
    np.testing.assert_allclose(replay.starts[1], starts[1])
    np.testing.assert_allclose(replay.distances, 0.05)


def test_a_tip_in_a_concavity_stays_where_it_is():
    # A square with a 20 mm deep, 20 mm wide notch in its left side; the tip starts in the notch, clear of
    # the true outline: the models find contact on the notch's bottom themselves.
    notched = np.array([[0.045, 0.045], [-0.045, 0.045], [-0.045, 0.01], [-0.025, 0.01], [-0.025, -0.01],
                        [-0.045, -0.01], [-0.045, -0.045], [0.045, -0.045]])
    start = [-0.04, 0.0]
    replay = prepare(_group([start], [[0.01, 0.0]]), notched)
    assert not replay.moved_out[0]
    np.testing.assert_allclose(replay.starts[0], start, atol=1e-12)
    np.testing.assert_allclose(replay.distances[0], 0.05, atol=1e-12)


NOTCHED = np.array([[0.045, 0.045], [-0.045, 0.045], [-0.045, 0.01], [-0.025, 0.01], [-0.025, -0.01],
                    [-0.045, -0.01], [-0.045, -0.045], [0.045, -0.045]])


def test_a_push_into_the_notch_meets_its_floor_not_the_hull():
    # A centre push along +x into the notch: against the true outline the box stays still until the
    # tip touches the notch floor (x = -0.025 - r) and then moves by the rest of the stroke (the hull
    # would have been met 2 cm earlier, at x = -0.045 - r).
    replay = prepare(_group([[-0.08, 0.0]], [[0.0, 0.0]]), NOTCHED)
    np.testing.assert_allclose(replay.starts[0], [-0.08, 0.0])
    out = predict(replay_model("limit-surface"), replay, {}, [0])
    np.testing.assert_allclose(out[0], [0.025 + MIT_TIP_RADIUS, 0.0, 0.0], atol=1e-9)


def test_a_tip_overlapping_a_concave_outline_is_moved_out_of_it_not_out_of_the_hull():
    # The tip overlaps the notch floor by 1 mm: moved back along the floor's normal (-x) to touch it.
    start = [-0.025 - MIT_TIP_RADIUS + 0.001, 0.0]
    replay = prepare(_group([start], [[0.02, 0.0]]), NOTCHED)
    assert replay.moved_out[0]
    np.testing.assert_allclose(replay.starts[0], [-0.025 - MIT_TIP_RADIUS - 1e-7, 0.0], atol=1e-12)


def test_fit_recovers_the_parameters_that_made_the_pushes():
    # Pushes made by the model itself with mu_p 0.4, tau 0.3 and the COF 3 mm off the centroid:
    # the fit brings the training error near zero, far below the physics defaults'.
    rng = np.random.default_rng(3)
    n = 40
    y = rng.uniform(-0.03, 0.03, n)
    tips = np.stack([np.full(n, -0.06), y], 1)
    ends = tips + 0.05 * np.stack([np.cos(rng.uniform(-0.5, 0.5, n)), np.sin(rng.uniform(-0.5, 0.5, n))], 1)
    group = _group(tips, ends)
    replay = prepare(group, SQUARE)
    model = replay_model("limit-surface")
    truth = {"mu_p": 0.4, "tau": 0.3, "cof_x": 0.003, "cof_y": -0.002}
    made = predict(model, replay, truth)
    group = dataclasses.replace(group, final_pose=made)
    replay = dataclasses.replace(replay, group=group)
    every = np.arange(n)
    fitted = fit(model, replay, every)
    assert sum(score(model, replay, fitted, every)) < 0.1 * sum(score(model, replay, default_params(replay), every))
    assert fitted["mu_p"] == pytest.approx(0.4, abs=0.1)


def test_curve_subsets_are_seeded_nested_and_capped():
    train = np.arange(0, 300, 2)
    sets = curve_subsets(train, 0, "abs/rect1/10", (10, 25, 200))
    assert [len(v) for v in sets.values()] == [10, 25, 150]
    assert set(sets[10]) <= set(sets[25]) <= set(train)
    assert np.array_equal(sets[25], curve_subsets(train, 0, "abs/rect1/10", (25,))[25])
    assert not np.array_equal(sets[25], curve_subsets(train, 1, "abs/rect1/10", (25,))[25])


def test_centre_of_friction_is_the_outline_centroid_in_the_pose_frame():
    tri = np.array([[0.045, 0.045], [-0.1315, 0.045], [0.045, -0.08061]])
    replay = prepare(_group([[-0.2, 0.0]], [[-0.15, 0.0]]), tri)
    np.testing.assert_allclose(replay.cof, tri.mean(axis=0), atol=1e-12)
    assert 0.2 < replay.tau < 1.0


def test_split_is_seeded_disjoint_and_complete():
    a_train, a_test = split(101, 7, "abs/rect1/10")
    b_train, b_test = split(101, 7, "abs/rect1/10")
    np.testing.assert_array_equal(a_train, b_train)
    assert set(a_train).isdisjoint(a_test) and len(a_train) + len(a_test) == 101
    assert not np.array_equal(a_train, split(101, 8, "abs/rect1/10")[0])


def test_unknown_model_exits_2(tmp_path, capsys):
    assert main(["evaluate", "--data", str(tmp_path), "--model", "magic"]) == 2
    assert "magic" in capsys.readouterr().err


def _linked_data(tmp_path, shapes=("rect1",), vel=10):
    (tmp_path / "eval").mkdir()
    for shape in shapes:
        for ls in ("quadratic", "poly4"):
            name = f"abs_{shape}_{ls}_v{vel}.mat"
            (tmp_path / "eval" / name).symlink_to(DATA / "eval" / name)  # a link, never a copy
    (tmp_path / "shapes.json").symlink_to(DATA / "shapes.json")
    return tmp_path


@needs_data
def test_limit_surface_is_near_the_file_baseline_on_the_rectangles(tmp_path, capsys):
    """The issue's target: over rect1-3 at 10 mm/s, position <= 1.25x and angle <= 1.5x the quadratic file."""
    data = _linked_data(tmp_path, ("rect1", "rect2", "rect3"))
    assert main(["evaluate", "--data", str(data), "--model", "limit-surface", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)["rows"]
    cell = {(r["model"], r["shape"]): r for r in rows}
    assert {r["model"] for r in rows} == {"limit-surface", "file-baseline-quadratic", "file-baseline-poly4",
                                          "no-motion"}
    assert cell[("limit-surface", "all")]["pushes"] == 3 * 396
    ls, base, still = cell[("limit-surface", "all")], cell[("file-baseline-quadratic", "all")], cell[
        ("no-motion", "all")]
    assert ls["pos_mm"] <= 1.25 * base["pos_mm"] and ls["angle_deg"] <= 1.5 * base["angle_deg"]
    assert still["pos_mm"] > 15 and ls["pos_mm"] < 0.3 * still["pos_mm"]


@needs_data
def test_text_table_and_fit_report_on_the_held_out_half(tmp_path, capsys):
    data = _linked_data(tmp_path, ("rect3",))
    figure = tmp_path / "curve.png"
    assert main(["evaluate", "--data", str(data), "--model", "limit-surface", "--fit", "--json",
                 "--figure", str(figure)]) == 0
    out = json.loads(capsys.readouterr().out)
    rows = {(r["model"], r["shape"]): r for r in out["rows"]}
    assert rows[("limit-surface", "rect3")]["pushes"] == 198  # the test half of 396
    assert len(out["fits"]) == 1 and 0.0 <= out["fits"][0]["mu_p"] <= 1.0
    assert {"cof_x", "cof_y", "tau"} <= set(out["fits"][0])
    # The learning curve: one row per training size, on the same test half; more pushes fit better.
    curve = out["learning_curve"]
    assert curve["sizes"] == [10, 25, 50, 100, 200]
    assert [r["train_pushes"] for r in curve["rows"]] == curve["sizes"]
    assert all(r["pushes"] == 198 for r in curve["rows"])
    first, last = curve["rows"][0], curve["rows"][-1]
    assert last["pos_mm"] + last["angle_deg"] < first["pos_mm"] + first["angle_deg"]
    assert last["pos_mm"] == pytest.approx(rows[("limit-surface", "rect3")]["pos_mm"])  # 200 > 198: all of it
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert main(["evaluate", "--data", str(data), "--figure", str(figure)]) == 2
    assert "--fit" in capsys.readouterr().err
    assert main(["evaluate", "--data", str(data), "--model", "limit-surface"]) == 0
    text = capsys.readouterr().out
    assert "rect3" in text and "no-motion" in text and "moved out" in text


def test_mujoco_sample_is_seeded_sorted_and_capped():
    from pushlab.realdata.evaluate import mujoco_sample

    a = mujoco_sample(396, 50, 0, "abs/rect1/10")
    np.testing.assert_array_equal(a, mujoco_sample(396, 50, 0, "abs/rect1/10"))
    assert len(a) == 50 and np.all(np.diff(a) > 0) and a.max() < 396
    assert not np.array_equal(a, mujoco_sample(396, 50, 0, "abs/rect2/10"))
    assert len(mujoco_sample(7, 50, 0, "k")) == 7


def test_mujoco_replay_of_a_centre_push_moves_the_box_straight_by_the_push_after_contact():
    from pushlab.realdata.mit_replay import replay

    # Tip 5 mm clear of the left face, 30 mm push through the centre: the box moves ~25 mm along x.
    start = [-0.045 - MIT_TIP_RADIUS - 0.005, 0.0]
    pose = [0.3, -0.2, 0.4]  # off the table's centre: the replay moves it to the origin and back
    c, s = np.cos(pose[2]), np.sin(pose[2])
    world_start = np.array(pose[:2]) + [c * start[0] - s * start[1], s * start[0] + c * start[1]]
    out = replay(SQUARE, [pose], [world_start], [pose[2]], [0.03], 0.02)
    moved = out[0, :2] - pose[:2]
    along = moved @ [c, s]
    assert along == pytest.approx(0.025, abs=0.002)
    assert abs(moved @ [-s, c]) < 0.001 and abs(out[0, 2] - pose[2]) < np.radians(1.0)


def test_mujoco_replays_any_outline_a_five_vertex_square_as_its_box():
    from pushlab.realdata.mit_replay import replay

    pentagon = np.array([[0.045, 0.045], [-0.045, 0.045], [-0.045, 0.0], [-0.045, -0.045], [0.045, -0.045]])
    start = [[-0.045 - MIT_TIP_RADIUS - 0.003, 0.03]]
    box = replay(SQUARE, np.zeros((1, 3)), start, [0.0], [0.03], 0.02)
    mesh = replay(pentagon, np.zeros((1, 3)), start, [0.0], [0.03], 0.02)
    assert box[0, 2] < -np.radians(5)  # it does turn
    np.testing.assert_allclose(mesh[0, :2], box[0, :2], atol=1e-3)
    assert mesh[0, 2] == pytest.approx(box[0, 2], abs=np.radians(1))


@needs_data
def test_mujoco_rows_on_a_sample_beside_the_models(tmp_path, capsys):
    data = _linked_data(tmp_path, ("rect1",))
    assert main(["evaluate", "--data", str(data), "--model", "limit-surface,mujoco", "--mujoco-sample", "2",
                 "--json"]) == 0
    rows = {(r["model"], r["shape"]): r for r in json.loads(capsys.readouterr().out)["rows"]}
    assert rows[("mujoco", "rect1")]["pushes"] == 2 and rows[("limit-surface", "rect1")]["pushes"] == 2
    assert rows[("mujoco", "rect1")]["pos_mm"] < rows[("no-motion", "rect1")]["pos_mm"]
    assert main(["evaluate", "--data", str(data), "--model", "mujoco", "--mujoco-sample", "0"]) == 2
