"""`demo --mcap FILE`: the run as MCAP with Foxglove's schemas, read back with the mcap library (every message
decoded): each channel there with the schema and the message count the run implies."""

import json

import numpy as np
import pytest

from pushlab.experiments.mcap_log import read_counts
from pushlab.geometry import Polygon, Pose
from tests.experiments.helpers import run_cli


def test_demo_writes_every_channel_with_its_count(tmp_path, capsys):
    out, mcap = tmp_path / "demo", tmp_path / "run.mcap"
    # a goal 5 cm ahead: a few pushes; the filter so the belief channel is there too
    assert run_cli("demo", "--out", str(out), "--goal", "0.05,0,0", "--estimator", "filter", "--method", "belief",
                   "--mcap", str(mcap)) == 0
    assert f"wrote {mcap}" in capsys.readouterr().out
    n = len(json.loads((out / "experiment.json").read_text())["pushes"])
    assert n >= 1
    assert read_counts(mcap) == {
        "/belief": ("foxglove.PosesInFrame", n), "/goal": ("foxglove.PoseInFrame", 1),
        "/object/perceived": ("foxglove.PoseInFrame", n + 1), "/object/predicted": ("foxglove.PoseInFrame", n),
        "/object/true": ("foxglove.PoseInFrame", n + 1), "/outlines": ("foxglove.SceneUpdate", n + 1),
        "/scan": ("foxglove.PointCloud", n), "/tip": ("foxglove.PosesInFrame", n)}


def test_messages_carry_the_poses_and_points_written(tmp_path):
    from mcap.reader import make_reader
    from mcap_protobuf.decoder import DecoderFactory

    from pushlab.experiments.mcap_log import McapLog

    path = tmp_path / "one.mcap"
    log = McapLog(path, Polygon.box(0.10, 0.15), Pose(0.2, 0.0, 0.0))
    log.start(0, Pose(0.0, 0.01, 0.1), Pose(0.002, 0.01, 0.12))
    scan = np.array([[0.1, 0.0, 0.07], [0.12, 0.01, 0.07]])
    log.push(10**9, {"start": [-0.07, 0.0], "direction": 0.0, "distance": 0.05}, Pose(0.04, 0.0, 0.2),
             Pose(0.041, 0.0, 0.21), Pose(0.045, 0.0, 0.0), scan=scan)
    log.close()
    with open(path, "rb") as f:
        messages = {(c.topic, m.log_time): d for _, c, m, d in
                    make_reader(f, decoder_factories=[DecoderFactory()]).iter_decoded_messages()}
    true = messages[("/object/true", 10**9)].pose
    assert (true.position.x, true.position.y) == (0.04, 0.0)
    assert 2 * np.arctan2(true.orientation.z, true.orientation.w) == pytest.approx(0.2)
    tip = messages[("/tip", 10**9)].poses
    assert [(p.position.x, p.position.y) for p in tip] == [(-0.07, 0.0), (pytest.approx(-0.02), 0.0)]
    cloud = messages[("/scan", 10**9)]
    assert np.frombuffer(cloud.data, np.float32).reshape(-1, 3) == pytest.approx(scan.astype(np.float32))
    assert [f.name for f in cloud.fields] == ["x", "y", "z"] and cloud.point_stride == 12
    assert "/belief" not in {t for t, _ in messages}  # no estimator, no belief channel


def test_an_mcap_path_that_is_a_folder_is_refused_before_any_work(tmp_path, capsys):
    out = tmp_path / "demo"
    assert run_cli("demo", "--out", str(out), "--mcap", str(tmp_path)) == 2
    err = capsys.readouterr().err
    assert "--mcap" in err and "is a folder: expected a file path" in err and len(err.strip().splitlines()) == 1
    assert not out.exists()
