"""A goal left behind by a shove, with and without edge switching (`pushlab track --no-switch`): the box pushed
to (0.10 m, 0, 0) from Chapter 4's start, shoved 10 cm on at 1.5 s (about 7 cm past its goal), mocap perception,
the MPC; per (seed, material) one run switching and one not. One JSON line a run: the summary's goal fields and
the switches ([left s, arrived s, edge left, new edge]); `--table FILE` prints docs/control.md's table of a file.

    MUJOCO_GL=egl python benchmarks/edge_switching.py --out benchmarks/control-runs/edge_switching.jsonl
"""

from __future__ import annotations

import stored_runs

from pushlab.experiments.tracking import TrackConfig, run

PATH = "goal:0.10,0,0"
SHOVE = (1.5, 0.10, 0.0, 0.0)  # s, m, m, rad
CASES = ((0, "paper"), (1, "paper"), (2, "paper"), (0, "rubber"))


def one(seed: int, material: str, switch: bool) -> dict:
    config = TrackConfig(path=PATH, material=material, seed=seed, perception="mocap", shove=SHOVE, switch=switch)
    record, summary, _ = run(config)
    return {"seed": seed, "material": material, "switch": switch, "switches": record.edge_switches,
            **{k: summary[k] for k in ("reached", "final_true_distance", "final_position_error", "time_to_goal_s",
                                       "duration_s")}}


def table(rows: list[dict]) -> str:
    """The Markdown table of the runs `rows` (module docstring)."""
    lines = ["| seed, material | switching | switch (left, back s) | within 0.03 | final distance | final position mm "
             "| time to goal s |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        switch = ", ".join(f"{s[0]:.2f}, {s[1]:.2f}" if s[1] is not None else f"{s[0]:.2f}, -" for s in r["switches"])
        goal = f"{r['time_to_goal_s']:.2f}" if r["time_to_goal_s"] is not None else f"- ({r['duration_s']:.1f} s run)"
        lines.append(f"| {r['seed']}, {r['material']} | {'on' if r['switch'] else 'off'} | {switch or '-'} | "
                     f"{'yes' if r['reached'] else 'no'} | {r['final_true_distance']:.4f} | "
                     f"{1000 * r['final_position_error']:.1f} | {goal} |")
    return "\n".join(lines)


def measure() -> list[dict]:
    return [one(seed, material, switch) for seed, material in CASES for switch in (True, False)]


if __name__ == "__main__":
    stored_runs.main(__doc__, "edge_switching.jsonl", measure, table)
