"""The laser tracker's error per shape (the README's table): `World.observe()` at random poses.

For each shape, poses x in [-0.05, 0.30] m, y in [-0.10, 0.10] m, any heading (world frame); the tracker
starts 1 cm / 3 deg off the truth; 5 scans averaged, the scanner's defaults. Headings are compared modulo
the shape's rotational symmetry (a disc: position only). Prints one Markdown row per shape.

    python benchmarks/tracker_shapes.py --n 100 --seed 1 [SHAPE ...]
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from pushlab.geometry import DISC_ORDER
from pushlab.shapes import parse_shape
from pushlab.world import World

SHAPES = ("box:0.10x0.15", "rect1", "rect2", "rect3", "tri1", "tri2", "tri3", "ellip1", "ellip2", "ellip3", "hex",
          "butter")


def measure(shape_text: str, n: int, seed: int) -> tuple[np.ndarray, int]:
    """Errors (n, 3): perceived minus true pose (m, m, rad modulo the symmetry), and the symmetry order."""
    shape = parse_shape(shape_text)
    world = World("paper", seed=seed, actuation_noise=False, shape=shape)
    return world.perception_errors(n, np.random.default_rng(seed)), shape.symmetry_order


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("shapes", nargs="*", default=list(SHAPES))
    args = ap.parse_args()
    print("| shape | symmetry | translation cm (max) | rotation deg (max) | signed x / y cm |")
    print("|---|---|---|---|---|")
    for name in args.shapes:
        e, order = measure(name, args.n, args.seed)
        trans = np.hypot(e[:, 0], e[:, 1])
        disc = order >= DISC_ORDER
        rot = "position only" if disc else (f"{math.degrees(np.abs(e[:, 2]).mean()):.2f} "
                                             f"(max {math.degrees(np.abs(e[:, 2]).max()):.1f})")
        print(f"| {name} | {'disc' if disc else order} | {100 * trans.mean():.2f} (max {100 * trans.max():.1f}) | "
              f"{rot} | {100 * e[:, 0].mean():+.2f} / {100 * e[:, 1].mean():+.2f} |", flush=True)


if __name__ == "__main__":
    main()
