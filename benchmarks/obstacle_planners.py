"""The obstacle planner's searches compared (docs/obstacles.md): for the presets whose first plan is a search
(around, gap; wall and corner start with a clear straight slide, which the thesis planner takes) and N
starts drawn as the trials draw them (belief-free margin, the tracker's spread), the first plan of each
search ("best-first", OMPL's "rrt" and "kpiece"): found or not, plan time (s of CPU, one core) and pushes planned.

    nice -n 10 .venv/bin/python benchmarks/obstacle_planners.py --starts 5 [--out planners.json]

One process, one core; the machine's load is printed.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

import numpy as np

from pushlab.experiments.obstacle_tasks import OBSTACLE_TASKS
from pushlab.experiments.trial import start_pose
from pushlab.geometry import Polygon, Pose
from pushlab.models import get_model
from pushlab.params import ParamPrior
from pushlab.planning.obstacle_planner import PLANNERS, ObstaclePlanner, ObstaclePlannerConfig
from pushlab.planning.planner import NoPlan, Planner, PlannerConfig

BOX = Polygon.box(0.10, 0.15)


def first_plan(task: str, planner: str, start: Pose) -> dict:
    preset = OBSTACLE_TASKS[task]
    local = Planner(BOX, ParamPrior.for_shape(BOX), PlannerConfig(model="limit-surface"),
                    rng=np.random.default_rng(0), model=get_model("limit-surface"))
    search = ObstaclePlanner(local, preset.layout, ObstaclePlannerConfig(planner=planner))
    t0 = time.process_time()
    try:
        plan = search.plan(start, Pose(*preset.goal))
    except NoPlan:
        return {"found": False, "plan_s": time.process_time() - t0, "pushes": None}
    return {"found": True, "plan_s": time.process_time() - t0, "pushes": len(plan.path) - 1}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--starts", type=int, default=5)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default=None)
    args = p.parse_args()
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores", flush=True)
    out = {}
    for task in ("around", "gap"):
        preset = OBSTACLE_TASKS[task]
        rng = np.random.default_rng(args.seed)
        starts = [start_pose(rng, preset.start_half_range) for _ in range(args.starts)]
        for planner in PLANNERS:
            runs = [first_plan(task, planner, s) for s in starts]
            found = [r for r in runs if r["found"]]
            out[f"{task}/{planner}"] = row = {
                "found": len(found) / len(runs),
                "plan_s_median": float(np.median([r["plan_s"] for r in runs])),
                "plan_s_max": float(max(r["plan_s"] for r in runs)),
                "pushes_mean": float(np.mean([r["pushes"] for r in found])) if found else None,
            }
            print(f"{task:7s} {planner:10s} " + json.dumps(row), flush=True)
    if args.out:
        Path(args.out).write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
