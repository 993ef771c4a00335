"""The obstacle tasks' figures (docs/obstacles.md): each preset, 4 materials x N trials, belief loop (particle
filter, limit-surface model, method belief), tip pusher, MuJoCo world; plus the empty table (Chapter 4's task)
for pushes to goal, and any scene files given (a layout not tuned on).

    MUJOCO_GL=egl nice -n 10 .venv/bin/python benchmarks/obstacle_tasks.py --trials 5 --workers 2 \\
        --out obstacles.json [--scene NAME=FILE.json ...] [--tasks around,gap,wall,corner,thesis] \\
        [--pusher tip|panda] [--materials paper,...]
    .venv/bin/python benchmarks/obstacle_tasks.py --table A.json [B.json ...] [--markdown OUT.md]

Per task: truly within 0.03 (share of trials), contact-free (no contact of object or pusher with an obstacle),
contact events and their peak force (N), pushes (mean; of the trials that reached), faults, and the planning
time per push (median, p95, max; s of the worker's CPU, one core, and wall clock, which a busy machine
stretches); below the table, the four presets' pushes pooled (planning time, pushes to goal against the empty
table). Stores go to a temporary folder; the JSON is printed and written to --out; --table renders the table of
one or more --out files (their tasks in order), --markdown writes it to a file (docs/obstacles.md includes it).
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
from pathlib import Path

import numpy as np

from pushlab.experiments.config import MATERIALS, TASKS, CampaignConfig, parse_push_distances
from pushlab.experiments.obstacle_tasks import OBSTACLE_TASKS
from pushlab.experiments.runner import run_campaign
from pushlab.experiments.store import ResultStore
from pushlab.obstacles import Layout


def task_config(name: str, trials: int, scene_file: str | None = None, goal=None, pusher: str = "tip",
                materials: tuple[str, ...] = MATERIALS, push_distances: tuple[float, ...] = (0.04,)) -> CampaignConfig:
    common = dict(materials=materials, methods=("belief",), costs=("distance",), trials=trials,
                  estimator="filter", model="limit-surface", pusher=pusher, push_distance_sets=(push_distances,))
    if scene_file is not None:
        return CampaignConfig(**common, scene=Layout.read(scene_file).to_json(), goal=goal or TASKS["thesis"])
    if name in OBSTACLE_TASKS:
        task = OBSTACLE_TASKS[name]
        return CampaignConfig(**common, scene=task.layout.to_json(), goal=task.goal, start_range=task.start_half_range)
    return CampaignConfig(**common, goal=TASKS[name])


def summarise(trials: list[dict]) -> dict:
    recs = [t["record"] for t in trials]
    within = [r["final_true_distance"] < 0.03 for r in recs]
    contacts = [r.get("obstacle_contacts", 0) for r in recs]
    forces = [c["peak_force"] for r in recs for c in r.get("contacts", [])]
    times = [p["plan_s"] for r in recs for p in r["pushes"]]
    cpu = [p["plan_cpu_s"] for r in recs for p in r["pushes"]]
    reached = [len(r["pushes"]) for r in recs if r["reached"]]
    faults = _count(r["fault"].split(":")[0] for r in recs if r["fault"])
    return {
        "trials": len(recs),
        "truly_within_0.03": float(np.mean(within)),
        "contact_free": float(np.mean([c == 0 for c in contacts])),
        "contact_events": int(sum(contacts)),
        "trials_with_contacts": int(sum(c > 0 for c in contacts)),
        "contact_bodies": _count(c["body"] for r in recs for c in r.get("contacts", [])),
        "peak_force_max_N": float(max(forces)) if forces else 0.0,
        "peak_force_median_N": float(np.median(forces)) if forces else 0.0,
        "pushes_mean": float(np.mean([len(r["pushes"]) for r in recs])),
        "pushes_mean_reached": float(np.mean(reached)) if reached else None,
        "plan_s_median": float(np.median(times)) if times else None,
        "plan_s_p95": float(np.percentile(times, 95)) if times else None,
        "plan_s_max": float(max(times)) if times else None,
        "plan_cpu_s_median": float(np.median(cpu)) if cpu else None,
        "plan_cpu_s_p95": float(np.percentile(cpu, 95)) if cpu else None,
        "plan_cpu_s_max": float(max(cpu)) if cpu else None,
        "plan_cpu_s_all": [round(c, 4) for c in cpu],
        "plan_s_all": [round(t, 4) for t in times],
        "final_true_distances": [round(r["final_true_distance"], 4) for r in recs],
        "faults": faults,
    }


def _count(names) -> dict:
    out: dict = {}
    for name in names:
        out[name] = out.get(name, 0) + 1
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--trials", type=int, default=5)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--tasks", default="around,gap,wall,corner,thesis")
    p.add_argument("--scene", action="append", default=[], metavar="NAME=FILE.json[@X,Y,DEG]")
    p.add_argument("--pusher", default="tip", choices=("tip", "panda"))
    p.add_argument("--materials", default=",".join(MATERIALS), help="comma-separated (default all four)")
    p.add_argument("--push-distances", default="0.04", metavar="D[+D...]",
                   help="the thesis planner's push distances after contact, m, +-joined (default 0.04)")
    p.add_argument("--out", default=None)
    p.add_argument("--stores", default=None, help="keep each task's store (NAME.sqlite) in this folder")
    p.add_argument("--table", nargs="+", default=None, metavar="OUT.json",
                   help="only render the table of --out files")
    p.add_argument("--markdown", default=None, metavar="OUT.md", help="write the table here too")
    args = p.parse_args()
    if args.table:
        out = {}
        for path in args.table:
            try:
                out.update(json.loads(Path(path).read_text()))
            except (OSError, json.JSONDecodeError) as exc:
                p.error(f"--table {path}: not an --out file ({type(exc).__name__})")
        write_table(out, args.markdown)
        return
    materials = tuple(m for m in args.materials.split(",") if m)
    if not materials or set(materials) - set(MATERIALS):
        p.error(f"--materials {args.materials!r}: allowed {', '.join(MATERIALS)}")
    suffix = "" if args.pusher == "tip" else f" ({args.pusher})"
    distances = parse_push_distances(args.push_distances)
    if len(distances) != 1:
        p.error(f"--push-distances {args.push_distances!r}: one +-joined list")
    jobs = [(name + suffix, task_config(name, args.trials, pusher=args.pusher, materials=materials,
                                        push_distances=distances[0]))
            for name in args.tasks.split(",") if name]
    for item in args.scene:
        name, _, rest = item.partition("=")
        path, _, goal = rest.partition("@")
        g = None
        if goal:
            x, y, deg = (float(v) for v in goal.split(","))
            g = (x, y, float(np.radians(deg)))
        jobs.append((name + suffix, task_config(name, args.trials, path, g, args.pusher, materials, distances[0])))
    out = {}
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores", flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(args.stores or tmp)
        folder.mkdir(parents=True, exist_ok=True)
        for name, config in jobs:
            store = ResultStore.create(folder / f"{name.replace(' ', '-')}.sqlite", resume=False)
            store.claim_campaign(config.__dict__)
            run_campaign(config, store, workers=args.workers, progress=False)
            out[name] = summarise(store.trials())
            store.close()
            print(name, json.dumps(out[name]), flush=True)
    if args.out:
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        Path(args.out).write_text(json.dumps(out, indent=1) + "\n")
    write_table(out, args.markdown)


def write_table(out: dict, path: str | None) -> None:
    table = markdown(out)
    print(table)
    if path:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        Path(path).write_text(table + "\n")


def markdown(out: dict) -> str:
    """The figures as the docs' table (docs/obstacles.md)."""
    rows = ["| task | trials | truly within 0.03 | contact-free trials | contact events (object, pusher) | peak force "
            "max / median (N) | pushes (mean) | plan CPU s median / p95 / max | plan wall s median / p95 | faults |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    for name in [n for n in PRESETS if n in out] + [n for n in out if n not in PRESETS]:  # the presets first
        r = out[name]
        bodies = r["contact_bodies"]
        tip = sum(v for k, v in bodies.items() if k != "box")
        plan = (f"{r['plan_cpu_s_median']:.2f} / {r['plan_cpu_s_p95']:.2f} / {r['plan_cpu_s_max']:.2f} | "
                f"{r['plan_s_median']:.2f} / {r['plan_s_p95']:.2f}" if r["plan_s_median"] is not None else "- | -")
        faults = ", ".join(f"{k} {v}" for k, v in r["faults"].items()) or "-"
        rows.append(f"| {name} | {r['trials']} | {r['truly_within_0.03']:.0%} | {r['contact_free']:.0%} | "
                    f"{r['contact_events']} ({bodies.get('box', 0)}, {tip}) | {r['peak_force_max_N']:.1f} / "
                    f"{r['peak_force_median_N']:.1f} | {r['pushes_mean']:.1f} | {plan} | {faults} |")
    presets = [name for name in PRESETS if name in out]
    cpu = [c for name in presets for c in out[name]["plan_cpu_s_all"]]
    wall = [t for name in presets for t in out[name]["plan_s_all"]]
    if cpu:
        rows.append("")
        pushes = ", ".join(f"{out[name]['pushes_mean']:.1f} ({name})" for name in presets)
        empty = f" against {out['thesis']['pushes_mean']:.1f} on the empty table" if "thesis" in out else ""
        rows.append(f"Over the {len(presets)} presets' {len(cpu)} pushes: planning median {np.median(cpu):.2f} s, "
                    f"p95 {np.percentile(cpu, 95):.2f} s, max {max(cpu):.2f} s of CPU (wall clock: "
                    f"{np.median(wall):.2f} s, {np.percentile(wall, 95):.2f} s, {max(wall):.2f} s). "
                    f"Pushes to the goal: {pushes}{empty}.")
    return "\n".join(rows)


PRESETS = ("around", "gap", "wall", "corner")


if __name__ == "__main__":
    main()
