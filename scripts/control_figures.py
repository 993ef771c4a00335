"""docs/control.md's figures, from the stored runs in benchmarks/control-runs/.

    python scripts/control_figures.py mpc        # time the MPC step on one core: benchmarks/control-runs/mpc_ms.json
    python scripts/control_figures.py render     # write the tables between the markers in docs/control.md

The runs themselves are the benchmarks' (their JSON lines kept in benchmarks/control-runs/):

    python benchmarks/track_matrix.py --out benchmarks/control-runs/track_matrix.jsonl
    python benchmarks/goal_tasks.py --stop-and-look 5 --out benchmarks/control-runs/goal_tasks.jsonl
    python benchmarks/goal_tasks.py --rerun-continuous --out benchmarks/control-runs/goal_tasks.jsonl  # after a change
    python benchmarks/camera_error.py --n 30 --seed 0 --json > benchmarks/control-runs/camera_error.jsonl
    python benchmarks/turning_authority.py --out benchmarks/control-runs/turning_authority.jsonl
    python benchmarks/edge_switching.py --out benchmarks/control-runs/edge_switching.jsonl
    python benchmarks/panda_stream.py --out benchmarks/control-runs/panda_stream.jsonl
    python benchmarks/curved_faces.py --out benchmarks/control-runs/curved_faces.jsonl
    python benchmarks/every_outline.py --out benchmarks/control-runs/every_outline.jsonl

`render` writes only what those files hold (a missing file leaves its table out and says so), so a number on
the page is one a stored run printed; tests/test_docs.py checks the committed page is the rendering.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import sys
import time
from datetime import UTC, datetime
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RUNS = ROOT / "benchmarks" / "control-runs"
PAGE = ROOT / "docs" / "control.md"
BEGIN = "<!-- figures: written by scripts/control_figures.py from benchmarks/control-runs/; do not edit -->"
END = "<!-- end of figures -->"
MPC_STEPS = 1000
MPC_ROUNDS = 3

sys.path.insert(0, str(ROOT / "benchmarks"))  # the benchmarks loaded below import stored_runs by name
import stored_runs  # noqa: E402


def _benchmark(name: str):
    spec = importlib.util.spec_from_file_location(f"control_{name}", ROOT / "benchmarks" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def measure_mpc() -> Path:
    """`pushlab bench`'s `mpc_ms` over MPC_STEPS steps, MPC_ROUNDS times, pinned to one core, with the machine and its
    load: the round with the middle CPU-time median is the figure, and every round is kept (on this shared machine
    one round's median has ranged from 3 to 5 ms as other jobs came and went)."""
    from pushlab.experiments.bench import machine, mpc_step_ms, pin_one_core, unpin

    pin_one_core()
    t0 = time.perf_counter()
    rounds = sorted((mpc_step_ms(steps=MPC_STEPS) for _ in range(MPC_ROUNDS)), key=lambda r: r["cpu_median"])
    result = dict(rounds[len(rounds) // 2])
    result.update(steps=MPC_STEPS, rounds=rounds, wall_s=time.perf_counter() - t0, machine=machine(),
                  load_average=list(os.getloadavg()), date=datetime.now(UTC).isoformat(timespec="seconds"))
    unpin()
    out = RUNS / "mpc_ms.json"
    out.write_text(json.dumps(result, indent=1) + "\n")
    return out


def _section(name: str, title: str, caption: str) -> list[str]:
    """The page's lines for benchmark `name`'s stored run (benchmarks/control-runs/NAME.jsonl, drawn by
    benchmarks/NAME.py's `table`) under `title`, or none when it was not run."""
    path = RUNS / f"{name}.jsonl"
    if not path.exists():
        return []
    return ["", f"### {title}", f"`benchmarks/control-runs/{name}.jsonl`: {caption}", "",
            _benchmark(name).table(stored_runs.read(path))]


def figures() -> str:
    """The Markdown of the figures section from the stored runs."""
    from pushlab.perception.stream_sensors import CAMERA_RATE

    parts = []
    matrix = RUNS / "track_matrix.jsonl"
    if matrix.exists():
        rows = stored_runs.read(matrix)
        seeds = sorted({r["seed"] for r in rows})
        parts += ["### Paths: circle, eight, shove",
                  f"`benchmarks/control-runs/track_matrix.jsonl`: {len(rows)} runs, seeds {seeds}; runs (camera) "
                  "counts the runs and those of them with the rendered camera (the rest mocap). Errors after the "
                  "first second, against the true pose; *meets* counts the runs within the issue's bounds (circle: "
                  "mean <= 3 mm, max <= 10 mm, heading <= 3 deg, contact lost <= 0.2 s; eight: mean <= 5 mm, max "
                  "<= 15 mm; shove: back within 5 mm in <= 3 s). Step times are wall clock on the shared machine.",
                  "", _benchmark("track_matrix").table(matrix)]
    else:
        parts.append("(no stored track matrix)")
    goals = RUNS / "goal_tasks.jsonl"
    if goals.exists():
        rows = stored_runs.read(goals)
        parts += ["", "### Goals: Chapter 4's task and the turn task",
                  f"`benchmarks/control-runs/goal_tasks.jsonl`: {len(rows)} trials (mocap), seeds "
                  f"{sorted({r['seed'] for r in rows})}; the stop-and-look column is the belief loop on the starts "
                  f"of seeds {sorted({r['seed'] for r in rows if 'stop_and_look' in r})} only, and the ratio is "
                  "over those starts. Simulated seconds.", "", _benchmark("goal_tasks").table(rows)]
    else:
        parts.append("\n(no stored goal tasks)")
    parts += _section("every_outline", "Goals on every outline",
                      "Chapter 4's task and the turn task on the box and the dataset's 11 outlines, paper, mocap, "
                      "Chapter 4's starts of seeds 0-2; the first edge's goal path length (a Dubins path: a goal the "
                      "pushed edge cannot turn to directly is reached round a loop). Simulated seconds.")
    parts += _section("edge_switching", "Edge switching after a shove",
                      "the box pushed to (0.10 m, 0, 0), shoved 10 cm on at 1.5 s, mocap, with and without switching; "
                      "final true pose, simulated seconds.")
    parts += _section("panda_stream", "The Panda on the stream",
                      "circle:0.10 at 0.05 m/s, one lap, the box, paper, mocap, seed 0, the MPC; the Panda (`--pusher "
                      "panda`) and the kinematic tip on the same run. Errors after the first second against the true "
                      "pose; the lag is the push point's behind its target.")
    parts += _section("turning_authority", "How tightly each box can be turned",
                      "the box's long edge pushed open loop at 0.05 m/s in the MuJoCo world, from the reference's "
                      "largest usable place and from the edge's end, straight and leaning by the reference's largest "
                      "lean (0.8 of the true friction cone), and at the end leaning past the cone (1.4 of it: the tip "
                      "slides, the force on the cone's edge, the most one point contact gives); the curvature of the "
                      "centre of friction's path after the first second, and the place the tip held. The last column "
                      "is the share of the largest curvature circle:0.10 needs: what is left is all the feedback has "
                      "to correct with.")
    parts += _section("curved_faces", "Butter's curved waist",
                      "butter's left waist (a hollow, its normal along +x) pushed open loop at 0.05 m/s along the "
                      "face's normal at the tip's place, from three places below its centre; the curvature of the "
                      "centre of friction's path after 0.5 s in the MuJoCo world and in the limit-surface model world "
                      "(paper), and the model's with uniform pressure's c at the place MuJoCo's tip held.")
    mpc = RUNS / "mpc_ms.json"
    if mpc.exists():
        m = json.loads(mpc.read_text())
        load = ", ".join(f"{v:.1f}" for v in m["load_average"])
        parts += ["", "### The controller's step on one core",
                  f"`pushlab bench`'s `mpc_ms` ({m['steps']} steps, the middle of {len(m.get('rounds', [m]))} rounds "
                  f"by CPU-time median, pinned to core {m['machine']['pinned_to_core']} "
                  f"of {m['machine']['cores']}, {m['machine']['cpu']}, load average {load}):", "",
                  "| clock | median ms | p99 ms | period ms | median / period | p99 < period |",
                  "|---|---|---|---|---|---|"]
        for clock, key in (("thread CPU time", "cpu_"), ("wall clock", "")):
            med, p99 = m[f"{key}median"], m[f"{key}p99"]
            parts.append(f"| {clock} | {med:.2f} | {p99:.2f} | {m['period']:.0f} | {100 * med / m['period']:.0f} % | "
                         f"{'yes' if p99 < m['period'] else 'no'} |")
    else:
        parts.append("\n(no stored MPC timing)")
    camera = RUNS / "camera_error.jsonl"
    if camera.exists():
        rows = stored_runs.read(camera)
        cam = _benchmark("camera_error")
        parts += ["", "### The camera's error per shape",
                  f"`benchmarks/control-runs/camera_error.jsonl`: {rows[0]['n']} frames a shape at random poses; the "
                  f"latency is one frame at {CAMERA_RATE:.0f} Hz ({1000 / CAMERA_RATE:.0f} ms) for every shape, by "
                  "construction. *ms a frame* is the wall time to render and detect on the shared machine.", "",
                  cam.HEADER, *(cam.row(r) for r in rows)]
    else:
        parts.append("\n(no stored camera error)")
    return "\n".join(parts)


def render(page: Path = PAGE) -> str:
    """`page`'s text with the figures between BEGIN and END (the placeholder line TABLES the first time)."""
    text = page.read_text()
    section = f"{BEGIN}\n{figures()}\n{END}"
    if BEGIN in text:
        head, rest = text.split(BEGIN, 1)
        return head + section + rest.split(END, 1)[1]
    if "\nTABLES\n" not in text:
        raise SystemExit(f"{page}: neither the markers nor the TABLES line")
    return text.replace("\nTABLES\n", f"\n{section}\n", 1)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("what", choices=("mpc", "render"))
    args = ap.parse_args()
    if args.what == "mpc":
        print(f"wrote {measure_mpc()}")
    else:
        PAGE.write_text(render())
        print(f"wrote {PAGE}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
