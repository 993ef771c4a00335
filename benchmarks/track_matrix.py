"""The continuous loop's acceptance matrix: `pushlab track` runs over 4 materials x 5 seeds, printed as tables.

MuJoCo world, kinematic velocity-stream tip, the controller knowing only the prior's mean (the world's truth is
the material's, as in the campaign); the camera (rendered, tag detected) for seed 0 of each material and the
mocap model of the camera's measured error for seeds 1-4. Parts:

- circle: `circle:0.10` at 0.05 m/s, one lap, on the 0.10 x 0.15 box and a 0.09 m square, the MPC and the
  open-loop controller (open loop never looks, so its perception is irrelevant: it runs with mocap);
- eight: `eight:0.10` at 0.05 m/s on the box, the MPC;
- shove: the circle on the box with a shove of 2 cm across the path (world +y, outwards) and 10 degrees at
  half a lap; the time back within 5 mm (for good) must be at most 3 s.

Each run is one JSON line in --out (appended; a run already there is not run again), then the tables are
printed from that file: per (part, shape, controller, material; and over all materials) the mean over seeds of
the mean position error, the worst max, the mean heading error, the longest contact loss and the controller's
step time (median and p99 over every step; wall clock on this machine, shared, so an upper bound), and the share
of runs meeting the issue's bounds.

    MUJOCO_GL=egl python benchmarks/track_matrix.py --out track_matrix.jsonl [--parts circle,eight,shove]
        [--seeds 5] [--perception camera|mocap|both] [--materials paper,acrylic,...] [--table-only]
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

import numpy as np

from pushlab.experiments.tracking import TrackConfig, run
from pushlab.world.materials import MATERIALS

BOX, SQUARE = "box:0.10x0.15", "polygon:-0.045,-0.045,0.045,-0.045,0.045,0.045,-0.045,0.045"
LAP = 2 * math.pi * 0.10 / 0.05  # s, one lap of circle:0.10 at 0.05 m/s
SHOVE = (LAP / 2, 0.0, 0.02, math.radians(10.0))  # at half a lap the path runs along -x: 2 cm sideways (outwards)
BOUNDS = {"circle": (3.0, 10.0), "eight": (5.0, 15.0), "shove": (None, None)}  # mean, max position error (mm)


def configs(parts, seeds: int, perception: str, materials=MATERIALS):
    for seed in range(seeds):
        seen = "camera" if seed == 0 else "mocap"
        if perception != "both" and seen != perception:
            continue
        for material in (m for m in MATERIALS if m in materials):
            common = dict(speed=0.05, material=material, seed=seed)
            if "circle" in parts:
                for shape in (BOX, SQUARE):
                    yield "circle", TrackConfig(path="circle:0.10", shape=shape, perception=seen, **common)
                    yield "circle", TrackConfig(path="circle:0.10", shape=shape, perception="mocap",
                                                controller="open-loop", **common)
            if "eight" in parts:
                yield "eight", TrackConfig(path="eight:0.10", shape=BOX, perception=seen, **common)
            if "shove" in parts:
                yield "shove", TrackConfig(path="circle:0.10", shape=BOX, perception=seen, shove=SHOVE, **common)


def key(part: str, config: TrackConfig) -> str:
    return json.dumps([part, config.path, config.shape, config.material, config.perception, config.controller,
                       config.seed, config.shove])


def measure(out: Path, parts, seeds: int, perception: str, materials=MATERIALS) -> None:
    done = set()
    if out.exists():
        done = {json.loads(line)["key"] for line in out.read_text().splitlines() if line.strip()}
    for part, config in configs(parts, seeds, perception, materials):
        k = key(part, config)
        if k in done:
            continue
        t0 = time.perf_counter()
        record, summary, _ = run(config)
        row = {"key": k, "part": part, **{n: summary[n] for n in ("pos_err_mean_mm", "pos_err_max_mm",
                                                                 "heading_err_mean_deg", "contact_lost_max_s",
                                                                 "shove_recovery_s")},
               "shape": "square:0.09" if config.shape == SQUARE else config.shape, "material": config.material,
               "perception": config.perception, "controller": config.controller, "seed": config.seed,
               "solve_ms": [1000 * s for s in record.solve_s], "wall_s": time.perf_counter() - t0}
        with out.open("a") as f:
            f.write(json.dumps(row) + "\n")
        print(f"{part} {row['shape']} {config.material} {config.controller} {config.perception} seed {config.seed}: "
              f"mean {row['pos_err_mean_mm']:.2f} max {row['pos_err_max_mm']:.2f} mm, "
              f"{row['wall_s']:.0f} s", flush=True)


def _meets(row: dict) -> bool:
    if row["part"] == "shove":
        return row["shove_recovery_s"] is not None and row["shove_recovery_s"] <= 3.0
    mean, worst = BOUNDS[row["part"]]
    ok = row["pos_err_mean_mm"] <= mean and row["pos_err_max_mm"] <= worst
    if row["part"] == "circle":
        ok = ok and row["heading_err_mean_deg"] <= 3.0 and row["contact_lost_max_s"] <= 0.2
    return ok


def table(out: Path) -> str:
    """The Markdown tables of the runs stored in `out` (module docstring)."""
    rows = [json.loads(line) for line in out.read_text().splitlines() if line.strip()]
    groups: dict[tuple, list] = {}
    for r in rows:
        for material in (r["material"], "all"):
            groups.setdefault((r["part"], r["shape"], r["controller"], material), []).append(r)
    lines = ["| part | shape | controller | material | runs (camera) | pos err mean mm | max mm | heading deg | "
             "contact lost max s | shove back s (max) | step ms median / p99 | meets |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    order = sorted(groups.items(), key=lambda g: (*g[0][:3], g[0][3] == "all", g[0][3]))  # "all" last
    for (part, shape, controller, material), rs in order:
        solve = np.concatenate([r["solve_ms"] for r in rs])
        back = [r["shove_recovery_s"] for r in rs] if part == "shove" else []
        back_text = ("-" if not back else "never" if any(b is None for b in back) else f"{max(back):.2f}")
        step = "-" if controller != "mpc" else f"{np.median(solve):.1f} / {np.percentile(solve, 99):.1f}"
        camera = sum(r["perception"] == "camera" for r in rs)
        worst = max(r["pos_err_max_mm"] for r in rs)
        lines.append(f"| {part} | {shape} | {controller} | {material} | {len(rs)} ({camera}) | "
                     f"{np.mean([r['pos_err_mean_mm'] for r in rs]):.2f} | {worst:.2f} | "
                     f"{np.mean([r['heading_err_mean_deg'] for r in rs]):.2f} | "
                     f"{max(r['contact_lost_max_s'] for r in rs):.2f} | {back_text} | {step} | "
                     f"{sum(_meets(r) for r in rs)}/{len(rs)} |")
    mpc = np.concatenate([r["solve_ms"] for r in rows if r["controller"] == "mpc"] or [np.zeros(0)])
    if len(mpc):
        lines.append(f"\nMPC step over all runs: median {np.median(mpc):.1f} ms, p99 {np.percentile(mpc, 99):.1f} ms "
                     f"(wall clock) against a 20 ms period ({len(mpc)} steps)")
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("track_matrix.jsonl"))
    ap.add_argument("--parts", default="circle,eight,shove")
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--perception", choices=("camera", "mocap", "both"), default="both")
    ap.add_argument("--materials", default=",".join(MATERIALS), help="a comma-separated subset of the materials")
    ap.add_argument("--table-only", action="store_true")
    args = ap.parse_args()
    if not args.table_only:
        materials = args.materials.split(",")
        unknown = sorted(set(materials) - set(MATERIALS))
        if unknown:
            ap.error(f"--materials: unknown {', '.join(unknown)} (allowed {', '.join(MATERIALS)})")
        measure(args.out, set(args.parts.split(",")), args.seeds, args.perception, materials)
    print(table(args.out))


if __name__ == "__main__":
    main()
