"""The obstacle planner's searches compared (docs/obstacles.md): for the presets whose first plan is a search
(around, gap; wall and corner start with a clear straight slide, which the thesis planner takes) and N
starts drawn as the trials draw them (belief-free margin, the tracker's spread), the first plan of each
search ("best-first", OMPL's "rrt" and "kpiece"; OMPL's SST and PDST have no constructor in the Python bindings
installed): found or not, plan time (s of CPU, one core; every search's limit counts CPU, 5 s) and pushes planned.

    nice -n 10 .venv/bin/python benchmarks/obstacle_planners.py --starts 5 \\
        --out benchmarks/obstacle-runs/planners.json --markdown benchmarks/obstacle-runs/planners.md
    .venv/bin/python benchmarks/obstacle_planners.py --table benchmarks/obstacle-runs/planners.json

One process, one core; the machine's load is printed and kept. --markdown writes the table docs/obstacles.md
includes.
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
    p.add_argument("--out", default=None, metavar="OUT.json")
    p.add_argument("--markdown", default=None, metavar="OUT.md", help="write the table here too")
    p.add_argument("--table", default=None, metavar="OUT.json", help="only print the table of an --out file")
    args = p.parse_args()
    if args.table:
        print(markdown(json.loads(Path(args.table).read_text())))
        return
    if args.starts < 1:
        p.error(f"--starts must be at least 1, not {args.starts}")
    load = os.getloadavg()[0]
    print(f"load average {load:.1f} on {os.cpu_count()} cores", flush=True)
    out = {"starts": args.starts, "load_average": round(load, 1), "cores": os.cpu_count(), "searches": {}}
    for task in ("around", "gap"):
        preset = OBSTACLE_TASKS[task]
        rng = np.random.default_rng(args.seed)
        starts = [start_pose(rng, preset.start_half_range) for _ in range(args.starts)]
        for planner in PLANNERS:
            runs = [first_plan(task, planner, s) for s in starts]
            found = [r for r in runs if r["found"]]
            out["searches"][f"{task}/{planner}"] = row = {
                "found": len(found),
                "plan_s_median": float(np.median([r["plan_s"] for r in runs])),
                "plan_s_max": float(max(r["plan_s"] for r in runs)),
                "pushes_mean": float(np.mean([r["pushes"] for r in found])) if found else None,
            }
            print(f"{task:7s} {planner:10s} " + json.dumps(row), flush=True)
    if args.out:
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        Path(args.out).write_text(json.dumps(out, indent=1) + "\n")
    table = markdown(out)
    print(table)
    if args.markdown:
        Path(args.markdown).parent.mkdir(parents=True, exist_ok=True)
        Path(args.markdown).write_text(table + "\n")


def markdown(out: dict) -> str:
    """The comparison as the docs' table (docs/obstacles.md)."""
    rows = [f"| task | search | first plan found (of {out['starts']} starts) | plan CPU s median / max | "
            "pushes planned (mean) |", "|---|---|---|---|---|"]
    for key, r in out["searches"].items():
        task, planner = key.split("/")
        pushes = f"{r['pushes_mean']:.1f}" if r["pushes_mean"] is not None else "-"
        rows.append(f"| {task} | {planner} | {r['found']} | {r['plan_s_median']:.2f} / {r['plan_s_max']:.2f} | "
                    f"{pushes} |")
    rows.append("")
    rows.append(f"(One core; the machine's load average was {out['load_average']:.1f} on its {out['cores']} "
                "cores, which does not change CPU time.)")
    return "\n".join(rows)


if __name__ == "__main__":
    main()
