"""Every script in examples/ runs and prints exactly the output the documentation shows beside it
(examples/output/NAME.txt; `make examples` rewrites those after a deliberate change)."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
SCRIPTS = sorted(EXAMPLES.glob("*.py"))


def test_every_example_has_its_output():
    assert SCRIPTS, "no examples found"
    assert {p.stem for p in SCRIPTS} == {p.stem for p in (EXAMPLES / "output").glob("*.txt")}


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: p.stem)
def test_example_prints_its_documented_output(script, tmp_path):
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, cwd=tmp_path, env=env,
                         timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout == (EXAMPLES / "output" / f"{script.stem}.txt").read_text()
