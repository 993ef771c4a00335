"""The laser tracker's error per shape (the docs' tracker results page): `World.observe()` at random poses.

For each shape, poses x in [-0.05, 0.30] m, y in [-0.10, 0.10] m, any heading (world frame); the tracker
starts 1 cm / 3 deg off the truth; 5 scans averaged, the scanner's defaults. Headings are compared modulo
the shape's rotational symmetry (a disc: position only). Prints one Markdown row per shape (or, with
--json, one JSON object).

    python benchmarks/tracker_shapes.py --n 100 --seed 1 [SHAPE ...]
"""

from __future__ import annotations

import argparse
import json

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


def row(name: str, n: int, seed: int) -> dict:
    """One shape's tracker error: translation (cm) and rotation (deg; None for a disc), mean and max, and the
    signed mean x / y error (cm)."""
    e, order = measure(name, n, seed)
    trans = np.hypot(e[:, 0], e[:, 1])
    disc = order >= DISC_ORDER
    rot = np.degrees(np.abs(e[:, 2]))
    return {"shape": name, "symmetry": "disc" if disc else order, "trans_cm_mean": 100 * trans.mean(),
            "trans_cm_max": 100 * trans.max(), "rot_deg_mean": None if disc else rot.mean(),
            "rot_deg_max": None if disc else rot.max(), "signed_x_cm": 100 * e[:, 0].mean(),
            "signed_y_cm": 100 * e[:, 1].mean()}


def markdown_row(r: dict) -> str:
    rot = "position only" if r["rot_deg_mean"] is None else f"{r['rot_deg_mean']:.2f} (max {r['rot_deg_max']:.1f})"
    return (f"| {r['shape']} | {r['symmetry']} | {r['trans_cm_mean']:.2f} (max {r['trans_cm_max']:.1f}) | {rot} | "
            f"{r['signed_x_cm']:+.2f} / {r['signed_y_cm']:+.2f} |")


HEADER = ["| shape | symmetry | translation cm (max) | rotation deg (max) | signed x / y cm |", "|---|---|---|---|---|"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    ap.add_argument("shapes", nargs="*", default=list(SHAPES))
    args = ap.parse_args()
    if not args.json:
        print("\n".join(HEADER))
    rows = []
    for name in args.shapes:
        rows.append(row(name, args.n, args.seed))
        if not args.json:
            print(markdown_row(rows[-1]), flush=True)
    if args.json:
        print(json.dumps({"n": args.n, "seed": args.seed, "rows": rows}))


if __name__ == "__main__":
    main()
