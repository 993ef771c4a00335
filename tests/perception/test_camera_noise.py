"""The mocap sensor's noise model: the camera's stored measurement, interpolated over the tag's side."""

import importlib.util
import json
import math
from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from pushlab.perception.camera_noise import MEASURED
from pushlab.perception.stream_sensors import camera_noise
from pushlab.perception.tag import tag_side
from pushlab.shapes import parse_shape

ROOT = Path(__file__).resolve().parents[2]
STORED = ROOT / "benchmarks" / "control-runs" / "camera_error.jsonl"


def test_the_noise_table_is_the_rendering_of_the_stored_camera_run():
    spec = importlib.util.spec_from_file_location("camera_error", ROOT / "benchmarks" / "camera_error.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    rows = [json.loads(line) for line in STORED.read_text().splitlines() if line.strip()]
    committed = ROOT / "src" / "pushlab" / "perception" / "camera_noise.py"
    assert committed.read_text() == script.noise_module(rows, "benchmarks/control-runs/camera_error.jsonl"), \
        "camera_noise.py differs: python benchmarks/camera_error.py --noise-model " + str(STORED)


def test_each_measured_shape_gets_its_own_measured_noise():
    for name, side, *_ in MEASURED:
        shape = parse_shape("polygon:-0.045,-0.045,0.045,-0.045,0.045,0.045,-0.045,0.045"
                            if name == "square:0.09" else name)
        assert math.isclose(tag_side(shape), side, abs_tol=5e-6)
        mean, model = camera_noise(shape)
        assert mean == (0.0, 0.0, 0.0)
        # tags of one side share the largest sd measured at it
        tied = [row[2:] for row in MEASURED if abs(row[1] - side) < 1e-4]
        np.testing.assert_allclose(model, np.max(tied, axis=0), rtol=1e-3)  # the sides are stored to 10 um


@settings(max_examples=30, deadline=None)
@given(st.floats(0.04, 0.16), st.floats(0.04, 0.16))
def test_a_box_of_any_size_gets_a_heading_noise_within_the_measured_range(w, h):
    _, sd = camera_noise(parse_shape(f"box:{w:.3f}x{h:.3f}"))
    heading = [row[4] for row in MEASURED]
    assert min(heading) - 1e-12 <= sd[2] <= max(heading) + 1e-12
