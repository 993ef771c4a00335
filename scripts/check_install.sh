#!/usr/bin/env bash
# pushlab as a library: `pip install .` (not editable, no constraints file) into a fresh venv that already
# holds the oldest numpy and scipy pyproject's ranges allow, then `pushlab demo` from another folder.
# Passes when pip keeps those versions (the ranges admit them) and the installed package runs the demo.
set -euo pipefail
project="$(cd "$(dirname "$0")/.." && pwd)"
numpy_floor="$(grep -o '"numpy>=[0-9.]*' "$project/pyproject.toml" | cut -d= -f2)"
scipy_floor="$(grep -o '"scipy>=[0-9.]*' "$project/pyproject.toml" | cut -d= -f2)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
python3 -m venv "$work/venv"
pip="$work/venv/bin/pip"
"$pip" install -q --upgrade pip
"$pip" install -q "numpy==${numpy_floor}.*" "scipy==${scipy_floor}.*"
before="$("$work/venv/bin/python" -c 'import numpy, scipy; print(numpy.__version__, scipy.__version__)')"
"$pip" install -q "$project"
after="$("$work/venv/bin/python" -c 'import numpy, scipy; print(numpy.__version__, scipy.__version__)')"
if [ "$before" != "$after" ]; then
  echo "check_install: pip replaced numpy/scipy $before with $after: the ranges do not admit them" >&2
  exit 1
fi
mkdir "$work/elsewhere"
cd "$work/elsewhere"
MUJOCO_GL="${MUJOCO_GL:-egl}" "$work/venv/bin/pushlab" demo --out demo
test -s demo/experiment.png && test -s demo/experiment.json
echo "check_install: pushlab installed beside numpy/scipy $after and ran its demo from $work/elsewhere"
