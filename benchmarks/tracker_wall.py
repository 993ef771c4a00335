"""The laser tracker beside a wall (pushlab.perception.tracker, "Among obstacles"): the `wall` preset's box
placed at a clearance from the wall, the tracker started 5 cm behind it and 8 deg (sd) off, as after a push
along the wall; one `World.observe()` per pose. Prints, per clearance, the mean and sd of the error in y
(m; positive is away from the wall) and the heading error's sd and largest (deg).

    MUJOCO_GL=egl nice -n 10 .venv/bin/python benchmarks/tracker_wall.py --n 30 --seed 1
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from pushlab.experiments.obstacle_tasks import OBSTACLE_TASKS
from pushlab.geometry import Pose
from pushlab.world import World

WALL_FACE = -0.09  # m: the wall preset's face (y), the box's side along it
CLEARANCES = (0.005, 0.015)  # m


def measure(n: int, seed: int, clearance: float) -> np.ndarray:
    """Errors (n, 3): perceived minus true (m, m, rad) at n poses `clearance` from the wall."""
    rng = np.random.default_rng(seed)
    world = World("paper", seed=0, obstacles=OBSTACLE_TASKS["wall"].layout)
    errors = []
    for _ in range(n):
        theta = rng.normal(0.0, math.radians(8))
        half = 0.05 * abs(math.sin(theta)) + 0.075 * math.cos(theta)  # the box's reach towards the wall
        true = Pose(rng.uniform(0.05, 0.2), WALL_FACE + clearance + half, theta)
        start = Pose(true.x - 0.05, true.y + rng.normal(0, 0.01), theta + rng.normal(0, math.radians(8)))
        errors.append(world.perception_error(true, start))
    return np.array(errors)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--n", type=int, default=30)
    p.add_argument("--seed", type=int, default=1)
    args = p.parse_args()
    if args.n < 2:
        p.error(f"--n must be at least 2, not {args.n}")
    for clearance in CLEARANCES:
        e = measure(args.n, args.seed, clearance)
        print(f"clearance {clearance * 100:.1f} cm, {args.n} poses: y error mean {e[:, 1].mean() * 100:+.2f} cm, "
              f"sd {e[:, 1].std() * 100:.2f} cm; heading error sd {math.degrees(e[:, 2].std()):.1f} deg, "
              f"max {math.degrees(np.abs(e[:, 2]).max()):.1f} deg", flush=True)


if __name__ == "__main__":
    main()
