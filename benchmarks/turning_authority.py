"""How tightly one point contact can turn each material's box: the largest steady curvature, in the MuJoCo world.

The box 0.10 x 0.15 at rest, its long edge (the one `pushlab track` pushes for circle:0.10) pushed by the
velocity-stream tip at 0.05 m/s for `SECONDS` s with no feedback: from a contact place s on the edge (the
reference's largest usable place, and the edge's end less the tip's radius) and a push leaning by beta from the
edge's normal towards the turn (0, and the reference's largest lean: `CONE_SHARE` of the true friction cone,
tan beta = 0.8 mu_p; and at the edge's end past the cone, tan beta = 1.4 mu_p: the tip slides along the edge and
the force lies on the cone's edge, the most any one point contact there gives). The curvature is the centre of
friction's turn per metre travelled over the last `SECONDS - SETTLE` s. A path whose curvature is close to the
largest leaves the feedback little to correct with: circle:0.10 needs 10 /m.

    MUJOCO_GL=egl python benchmarks/turning_authority.py --out benchmarks/control-runs/turning_authority.jsonl
"""

from __future__ import annotations

import argparse
import json
import math

import numpy as np

from pushlab.control.references import CONE_SHARE, usable_place
from pushlab.experiments.tracking import choose_edge
from pushlab.geometry import Pose
from pushlab.params import ParamPrior
from pushlab.shapes import parse_shape
from pushlab.world import World
from pushlab.world.materials import MATERIALS
from pushlab.world.stream import ContinuousWorld, StreamTip

SHAPE = "box:0.10x0.15"
PATH = "circle:0.10"
SPEED = 0.05  # m/s
PERIOD = 0.02  # s between velocity commands
SECONDS = 3.0  # s pushed
SETTLE = 1.0  # s left out before the curvature is measured
MATERIAL_NAMES = ("paper", "acrylic", "cotton", "rubber")
SLIDE_SHARE = 1.4  # a push leaning past the true friction cone: the tip slides and the force lies on the cone's edge


def push(material: str, place: float, lean: float) -> dict:
    """One open-loop push of `material`'s box from contact place `place` (m, on the edge, < 0: a left turn)
    leaning `lean` rad; its curvature (1/m) and the mean place held (m)."""
    shape = parse_shape(SHAPE)
    slider, _ = choose_edge(shape, ParamPrior.for_shape(shape).mean(), PATH, Pose(0, 0, 0), SPEED)
    world = ContinuousWorld(World(material=material, seed=0, start_pose=Pose(0, 0, 0), perception="perfect",
                                  actuation_noise=False, pusher=StreamTip(), shape=shape))
    world.place_tip(slider.tip_position([0.0, 0.0, 0.0, place]) - 0.001 * slider.n)
    local = math.cos(lean) * slider.n - math.sin(lean) * slider.t  # towards -t: with place < 0, a left turn
    poses, places = [], []
    for _ in range(int(round(SECONDS / PERIOD))):
        pose = world.true_pose()
        world.command(SPEED * (pose.rotation() @ local), PERIOD)
        poses.append(world.true_pose())
        places.append(slider.place_of(poses[-1], world.tip_position())[0])
    keep = slice(int(round(SETTLE / PERIOD)), None)
    cof = np.array([p.to_world(slider.cof) for p in poses[keep]])
    travelled = float(np.sum(np.hypot(*np.diff(cof, axis=0).T)))
    turned = poses[-1].theta - poses[keep][0].theta
    return {"material": material, "place_m": place, "lean_deg": math.degrees(lean), "curvature": turned / travelled,
            "held_place_m": float(np.mean(places[keep])), "mu_p": MATERIALS[material].mu_p}


def measure() -> list[dict]:
    shape = parse_shape(SHAPE)
    slider, _ = choose_edge(shape, ParamPrior.for_shape(shape).mean(), PATH, Pose(0, 0, 0), SPEED)
    usable = usable_place(slider)[0]
    end = slider.s_range[0] + slider.tip_radius
    rows = []
    for material in MATERIAL_NAMES:
        cap = math.atan(CONE_SHARE * MATERIALS[material].mu_p)
        slide = math.atan(SLIDE_SHARE * MATERIALS[material].mu_p)
        for place, leans in ((usable, (0.0, cap)), (end, (0.0, cap, slide))):
            for lean in leans:
                rows.append(push(material, place, lean))
                print(json.dumps(rows[-1]), flush=True)
    return rows


def table(rows: list[dict], need: float = 10.0) -> str:
    """Markdown, a row per material: the curvature (1/m) of each push (at the usable place and at the edge's end,
    straight and leaning; at the end sliding too) and the share of the largest that `need` (1/m) is."""
    lines = ["| material | mu_p | usable place, straight | usable place, leaning | edge's end, straight | "
             "edge's end, leaning | edge's end, sliding | 10 /m as a share of the largest |",
             "|---|---|---|---|---|---|---|---|"]
    for material in dict.fromkeys(r["material"] for r in rows):
        mine = [r for r in rows if r["material"] == material]
        cells = [f"{r['curvature']:.1f} /m ({1000 * r['held_place_m']:.0f} mm, {r['lean_deg']:.0f} deg)"
                 for r in mine]
        largest = max(r["curvature"] for r in mine)
        lines.append(f"| {material} | {mine[0]['mu_p']:.2f} | {' | '.join(cells)} | {100 * need / largest:.0f} % |")
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", help="JSON lines file to write")
    ap.add_argument("--table", help="render this stored JSON lines file instead of measuring")
    args = ap.parse_args()
    if args.table:
        print(table([json.loads(line) for line in open(args.table) if line.strip()]))
        return 0
    rows = measure()
    if args.out:
        with open(args.out, "w") as f:
            f.writelines(json.dumps(r) + "\n" for r in rows)
    print(table(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
