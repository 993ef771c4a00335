"""Chapter 4's task and the turn task pushed continuously on every outline of the dataset (and the box): which
outlines the continuous loop can steer to a goal, how closely and how fast.

Each (task, outline) is run from Chapter 4's starts of seeds 0-2 (`benchmarks/goal_tasks.py`'s tasks and runs: the
MPC with the torque-ratio estimator, mocap, the MuJoCo world, paper); a goal no edge can reach on the table is
refused before any push, and the reason kept. Per outline: the trials truly within 0.03 (pose distance of 4.3.2),
within 0.01 m in position, the mean simulated time and the first edge's goal path length (m).

    MUJOCO_GL=egl python benchmarks/every_outline.py --out benchmarks/control-runs/every_outline.jsonl
"""

from __future__ import annotations

import numpy as np
import stored_runs
from goal_tasks import TASKS, continuous_run

from pushlab.experiments.tracking import TrackConfig
from pushlab.shapes import default_shapes_file, read_shapes

OUTLINES = ("box:0.10x0.15", *read_shapes(default_shapes_file()))  # the box, then the dataset's in its order
SEEDS = range(3)
MATERIAL = "paper"


def one(task: str, outline: str, seed: int) -> dict:
    """One trial's row: `goal_tasks.continuous`'s fields, and the first path's length (m) when it was not refused."""
    config = TrackConfig(path=TASKS[task][0], shape=outline, material=MATERIAL, perception="mocap", seed=seed)
    fields, reference = continuous_run(config)
    row = {"task": task, "shape": outline, "material": MATERIAL, "seed": seed, **fields}
    if reference is not None:
        row["path_m"] = reference.length
    print(row, flush=True)
    return row


def measure() -> list[dict]:
    return [one(task, outline, seed) for task in TASKS for outline in OUTLINES for seed in SEEDS]


def table(rows: list[dict]) -> str:
    """The Markdown table of `rows` (module docstring), one line a task and outline."""
    lines = ["| task | outline | trials | within 0.03 | within 0.01 m | simulated s (mean) | first path m (mean) |",
             "|---|---|---|---|---|---|---|"]
    groups: dict[tuple, list] = {}
    for r in rows:
        groups.setdefault((r["task"], r["shape"]), []).append(r)
    refused: dict[str, str] = {}  # outline -> why, said once under the table
    for (task, outline), rs in groups.items():
        if all("refused" in r for r in rs):
            refused[outline] = rs[0]["refused"]
            lines.append(f"| {task} | {outline} | {len(rs)} | refused | refused | - | - |")
            continue
        ran = [r for r in rs if "refused" not in r]
        lines.append(f"| {task} | {outline} | {len(rs)} | {sum(r['reached'] for r in rs)}/{len(rs)} | "
                     f"{sum(r['final_position_error'] < 0.01 for r in rs)}/{len(rs)} | "
                     f"{np.mean([r['sim_s'] for r in ran]):.1f} | {np.mean([r['path_m'] for r in ran]):.2f} |")
    lines += [""] + [f"Refused before any push, {outline}: {why}." for outline, why in refused.items()]
    return "\n".join(lines).rstrip()


if __name__ == "__main__":
    stored_runs.main(__doc__, "every_outline.jsonl", measure, table)
