"""Rates of planning failures and unwanted contacts of the Panda pusher, and its plan time.

A batch of pushes typical of the experiment: the box near (0..0.2, 0, 0) in front of the
arm, pushes on its back face along +x turned by up to +-36 deg, 2-8 cm after contact.
Each push starts from the retracted arm and a box at rest.

    MENAGERIE_ROOT=../shared/menagerie .venv/bin/python benchmarks/panda_batch.py --n 40 --seed 0
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np

from pushlab.geometry import Pose
from pushlab.push import Push
from pushlab.world.arm.panda import PandaPusher
from pushlab.world.arm.safety import ArmSafetyFilter
from pushlab.world.scene import SceneConfig, build_scene, compile_scene
from pushlab.world.sim import Sim


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=40)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--material", default="paper")
    ap.add_argument("--filter", action="store_true", help="also run the arm-safety filter on each push")
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    cfg = SceneConfig.make(args.material)
    spec = build_scene(cfg)
    pusher = PandaPusher(seed=args.seed)
    pusher.attach(spec, cfg)
    sim = Sim(*compile_scene(spec))
    pusher.bind(sim)
    safety = ArmSafetyFilter(cfg) if args.filter else None
    w, l, _ = cfg.box_size
    rows = []
    t_all = time.perf_counter()
    for _ in range(args.n):
        pose = Pose(rng.uniform(0.0, 0.2), rng.uniform(-0.03, 0.03), rng.uniform(-0.15, 0.15))
        direction = pose.theta + rng.uniform(-math.radians(36), math.radians(36))
        contact = pose.to_world(np.array([-w / 2, rng.uniform(-0.4, 0.4) * l]))
        push = Push.planned(contact, direction, rng.uniform(0.02, 0.08))
        pusher.park(sim)
        sim.set_box_pose(pose)
        safe = safety.is_safe(pose, push) if safety else None
        fault = pusher.execute(sim, push)
        rec = pusher.log[-1]
        rows.append({"fault": fault, "plan_time": rec.get("plan_time"), "tries": rec.get("tries"),
                     "box_off": rec.get("box_collisions_off"), "dev": rec.get("line_deviation"), "safe": safe})
    n = len(rows)
    planning = sum(1 for r in rows if r["fault"] and r["fault"].startswith("planning failure"))
    unwanted = sum(1 for r in rows if r["fault"] and r["fault"].startswith("unwanted contact"))
    other = sum(1 for r in rows if r["fault"]) - planning - unwanted
    times = [r["plan_time"] for r in rows if r["plan_time"] is not None]
    devs = [r["dev"] for r in rows if r["dev"] is not None]
    out = {"n": n, "planning_failure_rate": planning / n, "unwanted_contact_rate": unwanted / n,
           "other_fault_rate": other / n, "mean_plan_time_s": float(np.mean(times)) if times else None,
           "max_plan_time_s": float(np.max(times)) if times else None,
           "backed_off": sum(1 for r in rows if (r["tries"] or 1) > 1),
           "box_collisions_off": sum(1 for r in rows if r["box_off"]),
           "max_line_deviation_m": float(np.max(devs)) if devs else None,
           "wall_time_s": time.perf_counter() - t_all,
           "faults": [r["fault"] for r in rows if r["fault"]]}
    if safety:
        out["filter_rejected"] = sum(1 for r in rows if r["safe"] is False)
        out["unwanted_among_accepted"] = sum(1 for r in rows if r["safe"] and r["fault"]
                                             and r["fault"].startswith("unwanted"))
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
