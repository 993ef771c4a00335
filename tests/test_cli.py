"""The command-line contract: predict's numbers and JSON, one-line errors with exit code 2."""

import json
import math
import subprocess
import sys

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
