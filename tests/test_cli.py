"""The command-line contract: predict's numbers and JSON, one-line errors with exit code 2."""

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from pushlab.cli import main


def test_predict_the_issue_example(capsys):
    code = main(["predict", "--model", "thesis", "--shape", "box:0.10x0.15", "--pose", "0,0,0",
                 "--from", "-0.10,0", "--to", "-0.01,0", "--json"])
    assert code == 0
    out = json.loads(capsys.readouterr().out)
    assert out["pose"][0] == pytest.approx(0.045, abs=1e-3)
    assert out["pose"][1] == pytest.approx(0.0, abs=1e-3)
    assert math.degrees(out["pose"][2]) == pytest.approx(0.0, abs=0.1)
    assert out["modes"][0] == "NO_CONTACT" and len(out["modes"]) >= 2


def test_predict_partial_params_and_degrees(capsys):
    assert main(["predict", "--model", "thesis", "--shape", "box:0.10x0.15", "--pose", "0,0,90",
                 "--from", "0,-0.2", "--to", "0,0", "--params", "mu_s=0.3,tau=0.2", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    # The box stands rotated by 90 degrees and is pushed along +y through its centre.
    assert out["pose"][2] == pytest.approx(math.pi / 2, abs=1e-9)
    assert out["pose"][1] == pytest.approx(0.055, abs=1e-9)


@pytest.mark.parametrize("argv, needle", [
    (["--model", "newton"], "unknown model 'newton'"),
    (["--from", "-0.01,0"], "push starts inside the object"),
    (["--pose", "0,0,x"], "malformed number"),
    (["--params", "mass=-1"], "mass must be"),
    (["--params", "mu_x=1"], "unknown parameter 'mu_x'"),
    (["--shape", "disc:0.1"], "unknown shape"),
    (["--shape", "polygon:0,0,0.1,0.1,0.1,0,0,0.1"], "not a simple polygon"),
    (["--shape", "polygon:0,0,0.1,0,0.2,0"], "degenerate"),
])
def test_bad_input_is_one_line_and_exit_2(argv, needle):
    base = {"--model": "thesis", "--shape": "box:0.10x0.15", "--pose": "0,0,0", "--from": "-0.10,0",
            "--to": "-0.01,0"}
    for flag, value in zip(argv[::2], argv[1::2], strict=True):
        base[flag] = value
    args = [sys.executable, "-m", "pushlab.cli", "predict"] + [f"{k}={v}" for k, v in base.items()]
    proc = subprocess.run(args, capture_output=True, text=True)
    assert proc.returncode == 2
    assert needle in proc.stderr and len(proc.stderr.strip().splitlines()) == 1


SLOT = "polygon:-0.05,-0.05,0.05,-0.05,0.05,-0.01,0,-0.01,0,0.01,0.05,0.01,0.05,0.05,-0.05,0.05"  # m, a U


@pytest.mark.parametrize("model", ["thesis", "limit-surface"])
def test_predict_a_tip_in_a_concavity_pushes_its_bottom_not_the_hull(capsys, model):
    # The tip enters the 2 cm wide slot along -x and first touches the slot's bottom (x = 0) with its
    # surface, at centre x = 0.005: of the 0.13 m stroke, 0.035 m push the U. On the hull (x = 0.05) it would
    # be 0.075 m.
    assert main(["predict", "--model", model, "--shape", SLOT, "--pose", "0,0,0", "--from", "0.10,0",
                 "--to", "-0.03,0", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["pose"][0] == pytest.approx(-0.035, abs=2e-4)
    assert out["pose"][1] == pytest.approx(0.0, abs=1e-6) and out["pose"][2] == pytest.approx(0.0, abs=1e-6)


MIT_SHAPES = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "mit-push" / "shapes.json"


@pytest.mark.skipif(not MIT_SHAPES.is_file(), reason=f"MIT shapes.json not found at {MIT_SHAPES}")
@pytest.mark.parametrize("model", ["thesis", "limit-surface"])
def test_predict_butter_is_pushed_on_its_concave_edge(capsys, model):
    # Along y = 0 butter's outline is at x = +-0.02746 m, its hull at +-0.04767: a tip coming from x = 0.10
    # touches the concave edge after 0.10 - 0.02746 - 0.005 m, so the 0.10 m stroke pushes butter 0.0325 m.
    assert main(["predict", "--model", model, "--shape", "butter", "--shapes-file", str(MIT_SHAPES),
                 "--pose", "0,0,0", "--from", "0.10,0", "--to", "0,0", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["pose"][0] == pytest.approx(-(0.10 - (0.10 - 0.02746 - 0.005)), abs=5e-4)
    assert "NO_CONTACT" != out["modes"][-1]
