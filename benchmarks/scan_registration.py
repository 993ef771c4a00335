"""How well a sweep is pointed by the known obstacles (pushlab.perception.scan_registration): beside each
obstacle preset, the paper box on the way, N sweeps of the MuJoCo scanner; each sweep's true tilt and pan
offsets are replayed from its seed (the scanner draws them first), and the offsets found are compared with
them. Prints, per preset, the sd of the pan drawn, the error of the pan and tilt found (mean, sd; deg), and the
CPU time a sweep (median, ms).

    MUJOCO_GL=egl nice -n 10 .venv/bin/python benchmarks/scan_registration.py --n 20 \\
        > benchmarks/obstacle-runs/scan-registration.txt
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from pushlab.experiments.obstacle_tasks import OBSTACLE_TASKS
from pushlab.geometry import Pose
from pushlab.perception.scan_registration import pointing_offset
from pushlab.world import World

# The box on each preset's way: before the cylinder, turned in front of the gap, along the wall, near the corner.
POSES = {"around": Pose(0.05, 0.0, 0.0), "gap": Pose(0.08, 0.0, math.radians(80)), "wall": Pose(0.10, -0.01, 0.0),
         "corner": Pose(0.18, 0.04, 0.0)}


def measure(task: str, n: int) -> dict:
    """Errors (deg) of the offsets found in n sweeps beside `task`'s obstacles, and the CPU time a sweep (ms)."""
    layout = OBSTACLE_TASKS[task].layout
    world = World("paper", seed=0, obstacles=layout, start_pose=POSES[task])
    scanner, model, data = world.scanner, world.sim.model, world.sim.data
    drawn, found, cpu = [], [], []
    for k in range(n):
        replay = np.random.default_rng(k)  # LaserScanner.scan draws the phase, then (tilt, pan)
        replay.uniform(0.0, 1.0)
        drawn.append(replay.normal(0.0, 1.0, 2) * [scanner.tilt_jitter, scanner.pan_jitter])
        points = scanner.scan(model, data, np.random.default_rng(k))
        t0 = time.process_time()
        found.append(pointing_offset(points, scanner.position, layout, scanner.range_noise))
        cpu.append(time.process_time() - t0)
    drawn, err = np.degrees(drawn), np.degrees(np.array(found) - drawn)
    return {"pan_drawn_sd": drawn[:, 1].std(), "pan_mean": err[:, 1].mean(), "pan_sd": err[:, 1].std(),
            "tilt_mean": err[:, 0].mean(), "tilt_sd": err[:, 0].std(), "ms": 1000 * float(np.median(cpu))}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--n", type=int, default=20)
    args = p.parse_args()
    if args.n < 2:
        p.error(f"--n must be at least 2, not {args.n}")
    print(f"{args.n} sweeps a preset; errors in deg (found minus drawn), CPU ms a sweep\n")
    print("| preset | pan drawn sd | pan error mean / sd | tilt error mean / sd | ms a sweep |")
    print("|---|---|---|---|---|")
    for task in POSES:
        r = measure(task, args.n)
        print(f"| {task} | {r['pan_drawn_sd']:.2f} | {r['pan_mean']:+.2f} / {r['pan_sd']:.2f} | "
              f"{r['tilt_mean']:+.3f} / {r['tilt_sd']:.3f} | {r['ms']:.0f} |", flush=True)


if __name__ == "__main__":
    main()
