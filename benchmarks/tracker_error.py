"""Measure the laser tracker's error as the belief filter sees it: one `World.observe()` per pose.

Box poses as in a Chapter 4 run (x in [-0.01, 0.22] m, |y| <= 0.03 m, |theta| <= 20 deg, world
frame); the tracker starts from the pose before a 4 cm push (4 cm back along x, 3 deg off), as in the
loop. Prints the per-axis standard deviation, the median absolute deviation and a Student-t fit
(location 0) of the errors, the numbers `pushlab.estimation.TRACKER_ERROR` holds.

    python benchmarks/tracker_error.py --n 200 --seed 0
"""

from __future__ import annotations

import argparse
import math

import numpy as np
from scipy import stats

from pushlab.geometry import Pose
from pushlab.world import World


def measure(n: int, seed: int, material: str = "paper") -> tuple[np.ndarray, np.ndarray]:
    """Errors (n, 3): perceived minus true pose (m, m, rad), world frame; and the true poses (n, 3)."""
    rng = np.random.default_rng(seed)
    world = World(material=material, seed=seed, perception="laser", actuation_noise=False)
    errors, truths = [], []
    for _ in range(n):
        pose = Pose(rng.uniform(-0.01, 0.22), rng.uniform(-0.03, 0.03), rng.uniform(-1, 1) * math.radians(20))
        start = Pose(pose.x - 0.04, pose.y, pose.theta + rng.choice([-1, 1]) * math.radians(3))
        errors.append(world.perception_error(pose, start, settle=True))
        truths.append(world.true_pose().as_array())
    return np.array(errors), np.array(truths)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=200)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    err, truth = measure(args.n, args.seed)
    gain = np.polyfit(truth[:, 2], err[:, 2], 1)[0]
    # The heading error grows with the heading: seen theta ~ (1 + slope) theta; the rest is noise.
    err = err.copy()
    err[:, 2] -= gain * truth[:, 2]
    print(f"heading gain (seen theta / true theta): {1.0 + gain:.3f}; the figures below are after it")
    for name, col, unit, k in (("x", 0, "mm", 1000), ("y", 1, "mm", 1000), ("theta", 2, "deg", 180 / math.pi)):
        e = err[:, col]
        nu, _, scale = stats.t.fit(e, floc=0.0)
        print(f"{name:>5}: mean {e.mean() * k:+.2f} {unit}, sd {e.std() * k:.2f}, "
              f"MAD*1.48 {1.4826 * np.median(np.abs(e - np.median(e))) * k:.2f}, max |e| {np.abs(e).max() * k:.2f}, "
              f"student-t nu {nu:.1f} scale {scale * k:.2f}")
    print("correlation x, y, theta:\n" + np.array2string(np.corrcoef(err.T), precision=2))


if __name__ == "__main__":
    main()
