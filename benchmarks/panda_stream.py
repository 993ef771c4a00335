"""The Panda on the velocity stream against the kinematic tip (`pushlab track --pusher panda|tip`): circle:0.10 at
0.05 m/s, one lap, the 0.10 x 0.15 box, paper, mocap, seed 0, the MPC. One JSON line a pusher: the summary's
tracking errors, the contact's longest loss, and for the arm its push point's lag behind its target and its
unwanted contacts; `--table FILE` prints docs/control.md's table of a file.

    MUJOCO_GL=egl MENAGERIE_ROOT=... python benchmarks/panda_stream.py --out benchmarks/control-runs/panda_stream.jsonl
"""

from __future__ import annotations

import time

import stored_runs

from pushlab.experiments.tracking import TrackConfig, run

KEYS = ("pos_err_mean_mm", "pos_err_max_mm", "heading_err_mean_deg", "contact_lost_max_s", "arm_lag_median_mm",
        "arm_lag_max_mm", "arm_faults")


def one(pusher: str) -> dict:
    t0 = time.perf_counter()
    _, summary, _ = run(TrackConfig(path="circle:0.10", speed=0.05, material="paper", perception="mocap", seed=0,
                                    pusher=pusher))
    return {"pusher": pusher, **{k: summary[k] for k in KEYS if k in summary}, "wall_s": time.perf_counter() - t0}


def table(rows: list[dict]) -> str:
    """The Markdown table of the runs `rows` (module docstring)."""
    lines = ["| pusher | mean mm | max mm | heading mean deg | contact lost max s | push point lag median / max mm "
             "| unwanted contacts |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        lag = f"{r['arm_lag_median_mm']:.2f} / {r['arm_lag_max_mm']:.2f}" if "arm_lag_median_mm" in r else "-"
        faults = str(len(r["arm_faults"])) if "arm_faults" in r else "-"
        lines.append(f"| {r['pusher']} | {r['pos_err_mean_mm']:.2f} | {r['pos_err_max_mm']:.2f} | "
                     f"{r['heading_err_mean_deg']:.2f} | {r['contact_lost_max_s']:.2f} | {lag} | {faults} |")
    return "\n".join(lines)


if __name__ == "__main__":
    stored_runs.main(__doc__, "panda_stream.jsonl", lambda: [one(pusher) for pusher in ("panda", "tip")], table)
