"""The overhead camera's error per shape: one frame (render, tag detection, pose) at random poses.

For each shape, poses x in [-0.15, 0.25] m, y in [-0.20, 0.20] m, any heading (world frame), the box at rest
there; the pose seen by `pushlab.perception.camera.OverheadCamera` minus the true one (the tag is not
symmetric, so headings compare in full). Prints one Markdown row per shape: mean and sd of x, y (mm) and theta
(deg), mean and max of the translation error, the share of frames with the tag found and the wall time of one
frame. The latency is the sensor's, by construction: one frame (33 ms at 30 Hz).

    MUJOCO_GL=egl python benchmarks/camera_error.py --n 100 --seed 0 [SHAPE ...]
    python benchmarks/camera_error.py --noise-model benchmarks/control-runs/camera_error.jsonl  # the mocap model
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

import numpy as np

from pushlab.geometry import Pose, angle_difference
from pushlab.perception.camera import OverheadCamera
from pushlab.shapes import parse_shape
from pushlab.world import World
from pushlab.world.tag_marker import add_camera_and_tag, tag_top

SHAPES = ("box:0.10x0.15", "polygon:-0.045,-0.045,0.045,-0.045,0.045,0.045,-0.045,0.045", "rect1", "rect2",
          "rect3", "tri1", "tri2", "tri3", "ellip1", "ellip2", "ellip3", "hex", "butter")


def measure(shape_text: str, n: int, seed: int) -> dict:
    """The camera's errors at n random poses of `shape_text` (see the module docstring)."""
    shape = parse_shape(shape_text)
    world = World("paper", seed=seed, actuation_noise=False, shape=shape, perception="perfect",
                  decorate=add_camera_and_tag)
    camera = OverheadCamera(world.sim.model, world.shape, tag_top(world.config))
    rng = np.random.default_rng(seed)
    errors, seconds = [], []
    for _ in range(n):
        true = Pose(rng.uniform(-0.15, 0.25), rng.uniform(-0.2, 0.2), rng.uniform(-math.pi, math.pi))
        world.sim.set_box_pose(true)
        t0 = time.perf_counter()
        seen = camera.see(world.sim.data)
        seconds.append(time.perf_counter() - t0)
        if seen is not None:
            errors.append([seen.x - true.x, seen.y - true.y, float(angle_difference(seen.theta - true.theta))])
    camera.close()
    e = np.array(errors).reshape(-1, 3)
    trans = np.hypot(e[:, 0], e[:, 1])
    return {"shape": shape_text, "n": n, "found": len(e) / n,
            "mean_mm_deg": [1000 * e[:, 0].mean(), 1000 * e[:, 1].mean(), math.degrees(e[:, 2].mean())],
            "sd_mm_deg": [1000 * e[:, 0].std(), 1000 * e[:, 1].std(), math.degrees(e[:, 2].std())],
            "translation_mm_mean": 1000 * trans.mean(), "translation_mm_max": 1000 * trans.max(),
            "frame_ms_median": 1000 * float(np.median(seconds))}


HEADER = ("| shape | x mm mean / sd | y mm mean / sd | theta deg mean / sd | translation mm mean (max) | found | "
          "ms a frame |\n|---|---|---|---|---|---|---|")


def row(r: dict) -> str:
    """One Markdown row of `measure`'s result `r`."""
    m, s = r["mean_mm_deg"], r["sd_mm_deg"]
    label = "square:0.09" if r["shape"].startswith("polygon:-0.045") else r["shape"]
    return (f"| {label} | {m[0]:+.2f} / {s[0]:.2f} | {m[1]:+.2f} / {s[1]:.2f} | {m[2]:+.2f} / {s[2]:.2f} | "
            f"{r['translation_mm_mean']:.2f} ({r['translation_mm_max']:.2f}) | {100 * r['found']:.0f} % | "
            f"{r['frame_ms_median']:.0f} |")


NOISE_MODULE = Path(__file__).resolve().parents[1] / "src" / "pushlab" / "perception" / "camera_noise.py"


def noise_module(rows: list[dict], source: str) -> str:
    """The text of `pushlab.perception.camera_noise`: each measured shape's tag side (m) and sd of x, y (m) and
    theta (rad), sorted by the side, from `measure`'s results `rows` (stored in the file named `source`)."""
    from pushlab.perception.tag import tag_side

    lines = ['"""The overhead camera\'s measured noise against the tag\'s side, for the `mocap` sensor\'s model.',
             "",
             "Written by `python benchmarks/camera_error.py --noise-model FILE` from the stored run in",
             f"{source} ({rows[0]['n']} frames a shape at random poses); do not edit.",
             'Each row: a shape, its tag\'s side (m), the sd of one frame\'s x, y (m) and theta (rad)."""', "",
             "MEASURED = ("]
    table = sorted(((tag_side(parse_shape(r["shape"])), r) for r in rows), key=lambda pair: pair[0])
    for side, r in table:
        sd = r["sd_mm_deg"]
        label = "square:0.09" if r["shape"].startswith("polygon:-0.045") else r["shape"]
        lines.append(f'    ("{label}", {side:.5f}, {sd[0] / 1000:.3e}, {sd[1] / 1000:.3e}, '
                     f"{math.radians(sd[2]):.3e}),")
    return "\n".join(lines + [")", ""])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=100)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", action="store_true", help="one JSON object per shape instead of the table")
    ap.add_argument("--noise-model", metavar="JSONL",
                    help="write pushlab/perception/camera_noise.py from this stored --json run, measure nothing")
    ap.add_argument("shapes", nargs="*", default=list(SHAPES))
    args = ap.parse_args()
    if args.noise_model:
        rows = [json.loads(line) for line in Path(args.noise_model).read_text().splitlines() if line.strip()]
        NOISE_MODULE.write_text(noise_module(rows, args.noise_model))
        print(f"wrote {NOISE_MODULE}")
        return
    if not args.json:
        print(HEADER)
    for name in args.shapes:
        r = measure(name, args.n, args.seed)
        print(json.dumps(r) if args.json else row(r), flush=True)


if __name__ == "__main__":
    main()
