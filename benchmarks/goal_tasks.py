"""Chapter 4's task and the turn task pushed continuously (`pushlab track --path goal:...`) against the belief
stop-and-look loop on the same starts, in simulated time.

Tasks: thesis -- goal (0.20 m, 0, 0) on the 0.10 x 0.15 box; turn -- goal (0.10 m, 0.10 m, 90 deg) on the box,
tri1 and butter. Starts from 4.1.1 (x +-1 cm, y +-2 cm, theta 0) drawn from the seed as `pushlab track` does;
each start is run by the continuous MPC (mocap perception, the camera's measured noise at 30 Hz) and, for the
seeds below --stop-and-look, by the belief loop of the campaign (`--method belief --estimator filter`, the limit-surface
model, the laser and tracker, 4 cm pushes) from the same start. Simulated time: the continuous run's time to the
goal (its run time when not reached); the stop-and-look loop's MuJoCo time (pushes, approaches, settling) plus
one second for each laser sweep (five a look), which the world does not step (`World.simulated_time`).

Prints per (task, shape, material; and over all materials) the share of trials truly within 0.03 (pose distance of
4.3.2) and within 0.01 m in position, and the mean simulated time of each loop with their ratio.

    MUJOCO_GL=egl python benchmarks/goal_tasks.py --seeds 5 [--materials paper,...] [--stop-and-look N]
        [--rerun-continuous] [--out goal_tasks.jsonl]
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from pushlab.control.references import Reference, parse_path
from pushlab.errors import PushlabError
from pushlab.experiments.tracking import TrackConfig, _start, run
from pushlab.world.materials import MATERIALS

TASKS = {"thesis": ("goal:0.20,0,0", ("box:0.10x0.15",)),
         "turn": ("goal:0.10,0.10,90", ("box:0.10x0.15", "tri1", "butter"))}


def stop_and_look(config: TrackConfig) -> dict:
    """The belief loop from `config`'s start: reached (truly within 0.03), final position error (m) and
    simulated time (s, module docstring)."""
    from pushlab.control.stop_and_look import GOAL_TOLERANCE, run_experiment
    from pushlab.experiments.config import Cell
    from pushlab.experiments.trial import filters, make_estimator, make_planner
    from pushlab.experiments.worlds import make_world
    from pushlab.geometry import Pose, pose_distance
    from pushlab.params import ParamPrior
    from pushlab.planning.prior import planning_prior_and_model
    from pushlab.shapes import parse_shape

    shape = parse_shape(config.shape)
    _, numbers = parse_path(config.path)
    cell = Cell(material=config.material, method="belief", cost="distance", estimator="filter",
                model="limit-surface", shape=config.shape, outline=tuple(map(tuple, shape.vertices)),
                goal=(numbers[0], numbers[1], float(np.radians(numbers[2]))))
    start = _start(config)
    seq = np.random.SeedSequence([config.seed, 4012])
    planner_seq, world_seq, filter_seq = seq.spawn(3)
    world, shape = make_world(cell, start, int(world_seq.generate_state(1)[0]))
    prior, model = planning_prior_and_model(ParamPrior.for_shape(shape), cell.model, {}, learning=filters(cell))
    planner = make_planner(cell, shape, prior, model, np.random.default_rng(planner_seq))
    estimator = make_estimator(cell, shape, prior, model, np.random.default_rng(filter_seq))
    record = run_experiment(world, planner, Pose(*cell.goal), mean_params=prior.mean(), max_pushes=cell.max_pushes,
                            tolerance=GOAL_TOLERANCE, estimator=estimator, state_model=model)
    true = world.true_pose()
    return {"reached": bool(pose_distance(true, Pose(*cell.goal), shape.symmetry_order) < 0.03),
            "final_position_error": float(np.hypot(true.x - cell.goal[0], true.y - cell.goal[1])),
            "sim_s": world.simulated_time(),
            "pushes": len(record.pushes)}


def table(rows: list[dict]) -> str:
    """The Markdown table of the trials `rows` (module docstring)."""
    lines = ["| task | shape | material | trials | within 0.03 | within 0.01 m | continuous s | stop-and-look s "
             "(within 0.03; its trials) | ratio on its starts |",
             "|---|---|---|---|---|---|---|---|---|"]
    groups: dict[tuple, list] = {}
    for r in rows:
        for material in (r["material"], "all"):
            groups.setdefault((r["task"], r["shape"], material), []).append(r)
    for (task, shape, material), rs in sorted(groups.items(), key=lambda g: (*g[0][:2], g[0][2] == "all", g[0][2])):
        if all("refused" in r for r in rs):
            lines.append(f"| {task} | {shape} | {material} | {len(rs)} | refused: {rs[0]['refused']} |||||")
            continue
        cont = np.mean([r["sim_s"] for r in rs])
        sal = [r["stop_and_look"] for r in rs if "stop_and_look" in r]
        sal_text, ratio = "-", "-"
        if sal:
            s = np.mean([x["sim_s"] for x in sal])
            sal_text = f"{s:.1f} ({100 * np.mean([x['reached'] for x in sal]):.0f} %; {len(sal)})"
            ratio = f"{np.mean([r['sim_s'] for r in rs if 'stop_and_look' in r]) / s:.2f}"
        reached = 100 * np.mean([r["reached"] for r in rs])
        lines.append(f"| {task} | {shape} | {material} | {len(rs)} | {reached:.0f} % | "
                     f"{100 * np.mean([r['final_position_error'] < 0.01 for r in rs]):.0f} % | {cont:.2f} | "
                     f"{sal_text} | {ratio} |")
    return "\n".join(lines)


def continuous(config: TrackConfig) -> dict:
    """The continuous run's fields of a trial (`continuous_run`'s)."""
    return continuous_run(config)[0]


def continuous_run(config: TrackConfig) -> tuple[dict, Reference | None]:
    """The continuous run's fields of a trial: reached, final position error (m), simulated time (s), or why the
    outline was refused; and its first reference (None when refused)."""
    try:
        _, summary, reference = run(config)
    except PushlabError as exc:  # an outline without an edge the pusher-slider can steer
        return {"refused": str(exc), "reached": False, "final_position_error": float("inf"),
                "sim_s": float("nan")}, None
    return {"reached": summary["reached"], "final_position_error": summary["final_position_error"],
            "sim_s": summary["time_to_goal_s"] or summary["duration_s"]}, reference


def _rewrite(path: Path, rows: list[dict]) -> None:
    """All rows written again, atomically (an interrupted rewrite leaves the old file)."""
    path.with_suffix(".tmp").write_text("".join(json.dumps(r) + "\n" for r in rows))
    path.with_suffix(".tmp").replace(path)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--materials", default=",".join(MATERIALS))
    ap.add_argument("--tasks", default="thesis,turn")
    ap.add_argument("--stop-and-look", type=int, default=0, metavar="N",
                    help="also run the belief loop on the same starts for seeds below N")
    ap.add_argument("--out", type=Path, default=Path("goal_tasks.jsonl"),
                    help="one JSON line a trial, appended; a trial already there is not run again (only its belief "
                         "loop added if --stop-and-look asks for it)")
    ap.add_argument("--rerun-continuous", action="store_true",
                    help="run the continuous loop again on trials already stored, keeping their belief loop")
    args = ap.parse_args()
    rows = [json.loads(line) for line in args.out.read_text().splitlines()] if args.out.exists() else []
    done = {(r["task"], r["shape"], r["material"], r["seed"]): r for r in rows}
    for task in args.tasks.split(","):
        path, shapes = TASKS[task]
        for shape in shapes:
            for material in args.materials.split(","):
                for seed in range(args.seeds):
                    config = TrackConfig(path=path, shape=shape, material=material, perception="mocap", seed=seed)
                    old = done.get((task, shape, material, seed))
                    if old is not None and args.rerun_continuous:
                        t0 = time.perf_counter()
                        for key in ("refused", "reached", "final_position_error", "sim_s"):
                            old.pop(key, None)
                        old.update(continuous(config), wall_s=time.perf_counter() - t0)
                        _rewrite(args.out, rows)
                        print(json.dumps(old), flush=True)
                        continue
                    if old is not None:  # run before: only the belief loop may be missing
                        if seed < args.stop_and_look and "stop_and_look" not in old and "refused" not in old:
                            old["stop_and_look"] = stop_and_look(config)
                            _rewrite(args.out, rows)
                            print(json.dumps(old), flush=True)
                        continue
                    t0 = time.perf_counter()
                    row = {"task": task, "shape": shape, "material": material, "seed": seed, **continuous(config)}
                    if seed < args.stop_and_look and "refused" not in row:
                        row["stop_and_look"] = stop_and_look(config)
                    row["wall_s"] = time.perf_counter() - t0
                    rows.append(row)
                    with args.out.open("a") as f:
                        f.write(json.dumps(row) + "\n")
                    print(json.dumps(row), flush=True)
    print("\n" + table(rows))


if __name__ == "__main__":
    main()
