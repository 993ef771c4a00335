"""Measure a push model's own error against the MuJoCo world, with the world's true parameters.

Pushes of one planning step (the thesis's candidates: far edge, 10 places x 10 angles, 4 cm) from random
box poses near the start of a Chapter 4 run; the world pushes with perfect perception and no actuation
noise, the model predicts from the same true pose with the material's friction and mass, tau of the
support as measured, the centre of friction at the centre. Prints, per model and material, the error's
standard deviation in x, y (mm) and theta (deg), and its ratio to the box's displacement and turn:
the figures behind `pushlab.estimation.FilterConfig`'s model-error terms.

    python benchmarks/model_error.py --n 60 --seed 0
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from pushlab.control.stop_and_look import GOAL
from pushlab.experiments.config import Cell
from pushlab.experiments.worlds import world_truth
from pushlab.geometry import Pose, wrap_angle
from pushlab.models import get_model, predict
from pushlab.params import ParamPrior, PhysicalParams
from pushlab.planning.planner import Planner, PlannerConfig
from pushlab.world import World


def measure(material: str, models: tuple[str, ...], n: int, seed: int) -> dict:
    """Per model: errors (n, 3) (world - model, m, m, rad) and the world's motions (n, 3)."""
    rng = np.random.default_rng(seed)
    world = World(material=material, seed=seed, perception="perfect", actuation_noise=False)
    truth = world_truth(Cell(material, "sampling", "distance"))
    params = PhysicalParams(**{k: truth[k] for k in ("mu_s", "mu_p", "tau", "mass", "cof_x", "cof_y")})
    planner = Planner(world.shape, ParamPrior.table_4_2(world.shape.width), PlannerConfig(reuse_last=False))
    out = {m: [] for m in models}
    motion = []
    for _ in range(n):
        pose = Pose(rng.uniform(0.0, 0.15), rng.uniform(-0.02, 0.02), rng.uniform(-1, 1) * math.radians(10))
        cands = planner.candidates(pose, GOAL)
        push = cands[int(rng.integers(len(cands)))].to_world(world.shape, pose, planner.config.tip_radius)
        after = world.rollout(pose, push).as_array()
        motion.append(after - pose.as_array())
        for m in models:
            pred = predict(get_model(m), world.shape, pose, push, params)[0].as_array()
            d = after - pred
            d[2] = float(wrap_angle(d[2]))
            out[m].append(d)
    return {m: np.array(v) for m, v in out.items()} | {"motion": np.array(motion)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=60)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--materials", default="paper,rubber")
    ap.add_argument("--models", default="thesis,limit-surface")
    args = ap.parse_args()
    models = tuple(args.models.split(","))
    for material in args.materials.split(","):
        res = measure(material, models, args.n, args.seed)
        moved = np.hypot(res["motion"][:, 0], res["motion"][:, 1])
        turned = np.abs(res["motion"][:, 2])
        for m in models:
            e = res[m]
            exy = np.hypot(e[:, 0], e[:, 1])
            print(f"{material:>8} {m:>14}: sd x {e[:, 0].std() * 1e3:.2f} mm, y {e[:, 1].std() * 1e3:.2f} mm, "
                  f"theta {math.degrees(e[:, 2].std()):.2f} deg; |e_xy| / displacement {np.median(exy / moved):.3f} "
                  f"(median), |e_theta| / turn {np.median(np.abs(e[:, 2]) / np.maximum(turned, 1e-3)):.3f}; "
                  f"mean displacement {moved.mean() * 1e3:.1f} mm, turn {math.degrees(turned.mean()):.1f} deg")


if __name__ == "__main__":
    main()
