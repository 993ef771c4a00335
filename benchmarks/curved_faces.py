"""Butter's curved waist pushed in the MuJoCo world: how tightly it turns against the model, and where the
continuous loop's torque ratio should start (`pushlab.control.contact_curves.START_RATIO`, as
`pushlab.control.pusher_slider` reads it).

1. Turning: the left waist (its normal along +x) pushed open loop at 0.05 m/s for 2 s along the face's normal at the
   tip's place, from three places below the waist's centre; the curvature (1/m) of the centre of friction's path
   after the first 0.5 s and the mean place held, in the MuJoCo world (paper) and in the limit-surface model world
   with the campaign's truth for paper (uniform pressure), and the model's prediction at the MuJoCo run's place
   with uniform pressure's c (r x n / c^2).
2. Start: the turn task (`goal:0.10,0.10,90`, Chapter 4's starts, mocap) on paper and cotton, seeds 0-4, the
   torque ratio started at 1.0 and at 1.15 times uniform pressure's: reached (truly within 0.03), final position
   error, the largest tracking error after the first second, simulated time.

    MUJOCO_GL=egl python benchmarks/curved_faces.py --out benchmarks/control-runs/curved_faces.jsonl
"""

from __future__ import annotations

import json

import numpy as np
import stored_runs

PLACES = (-0.01, -0.02, -0.03)  # m below the waist's centre
START_RATIOS = (1.0, 1.15)
MATERIALS = ("paper", "cotton")
SEEDS = range(5)
SPEED, PERIOD, SECONDS, SETTLE = 0.05, 0.02, 2.0, 0.5  # m/s, s, s, s


def _waist():
    from pushlab.control.pusher_slider import PusherSlider
    from pushlab.params import ParamPrior
    from pushlab.shapes import parse_shape

    shape = parse_shape("butter")
    faces = PusherSlider.facing_edges(shape, ParamPrior.for_shape(shape).mean())
    return shape, next(f for f in faces if f.curve is not None and f.n[0] > 0.9)


def _push(world, slider, place: float) -> tuple[float, float]:
    """One open-loop push from `place` (module docstring): curvature (1/m) and mean place held (m)."""
    world.place_tip(slider.tip_position([0.0, 0.0, 0.0, place]) - 0.001 * slider.normal(place))
    poses, places = [], []
    for _ in range(int(round(SECONDS / PERIOD))):
        pose = world.true_pose()
        s, _ = slider.place_of(pose, world.tip_position())
        world.command(SPEED * (pose.rotation() @ slider.normal(s)), PERIOD)
        poses.append(world.true_pose())
        places.append(s)
    keep = slice(int(round(SETTLE / PERIOD)), None)
    cof = np.array([p.to_world(slider.cof) for p in poses[keep]])
    travelled = float(np.sum(np.hypot(*np.diff(cof, axis=0).T)))
    return (poses[-1].theta - poses[keep][0].theta) / travelled, float(np.mean(places[keep]))


def turning() -> list[dict]:
    from pushlab.experiments.config import Cell
    from pushlab.experiments.worlds import true_params
    from pushlab.geometry import Pose
    from pushlab.models.limit_surface import torque_ratio
    from pushlab.world import World
    from pushlab.world.stream import ContinuousModelWorld, ContinuousWorld, StreamTip

    shape, slider = _waist()
    uniform = float(torque_ratio(shape.vertices, slider.cof[None])[0])
    truth = true_params(Cell(material="paper", method="mean", cost="distance", shape="butter",
                             outline=tuple(map(tuple, shape.vertices)), world="model"))
    rows = []
    for place in PLACES:
        mujoco = ContinuousWorld(World(material="paper", seed=0, start_pose=Pose(0, 0, 0), perception="perfect",
                                       actuation_noise=False, pusher=StreamTip(), shape=shape))
        k_mj, held_mj = _push(mujoco, slider, place)
        k_model, held_model = _push(ContinuousModelWorld(shape, Pose(0, 0, 0), truth), slider, place)
        arm = float(slider.moment_arms(held_mj)[0][0])
        rows.append({"part": "turning", "place_m": place, "mujoco_curvature": k_mj, "mujoco_place_m": held_mj,
                     "model_curvature": k_model, "model_place_m": held_model, "predicted_curvature": arm / uniform**2})
        print(json.dumps(rows[-1]), flush=True)
    return rows


def start() -> list[dict]:
    import pushlab.control.pusher_slider as pusher_slider
    from pushlab.experiments.tracking import TrackConfig, run

    rows = []
    for ratio in START_RATIOS:
        pusher_slider.START_RATIO = ratio  # the module's constant, read when a curved face's model is made
        for material in MATERIALS:
            for seed in SEEDS:
                record, summary, _ = run(TrackConfig(path="goal:0.10,0.10,90", shape="butter", material=material,
                                                     seed=seed, perception="mocap"))
                rows.append({"part": "start", "start_ratio": ratio, "material": material, "seed": seed,
                             "learnt_c": record.ratio[-1], "sim_s": summary["time_to_goal_s"] or summary["duration_s"],
                             **{k: summary[k] for k in ("reached", "final_position_error", "pos_err_max_mm")}})
                print(json.dumps(rows[-1]), flush=True)
    return rows


def table(rows: list[dict]) -> str:
    """docs/control.md's two tables of the runs `rows` (module docstring)."""
    lines = ["| place below the centre mm | MuJoCo 1/m (place held mm) | model world 1/m (place held mm) | "
             "r x n / c^2 at MuJoCo's place, uniform c | MuJoCo against that |", "|---|---|---|---|---|"]
    for r in (r for r in rows if r["part"] == "turning"):
        lines.append(f"| {-1000 * r['place_m']:.0f} | {r['mujoco_curvature']:.1f} ({1000 * r['mujoco_place_m']:.1f}) | "
                     f"{r['model_curvature']:.1f} ({1000 * r['model_place_m']:.1f}) | {r['predicted_curvature']:.1f} | "
                     f"{r['mujoco_curvature'] / r['predicted_curvature']:.2f} |")
    lines += ["", "The turn task on butter from Chapter 4's starts (seeds 0-4, mocap), the torque ratio started at "
              "each share of uniform pressure's:", "",
              "| start ratio | material | within 0.03 | within 0.01 m | final position mm (max) | largest tracking "
              "error mm (max) | learnt c mm (mean) | simulated s (mean) |", "|---|---|---|---|---|---|---|---|"]
    runs = [r for r in rows if r["part"] == "start"]
    for ratio in sorted({r["start_ratio"] for r in runs}):
        for material in MATERIALS:
            group = [r for r in runs if r["start_ratio"] == ratio and r["material"] == material]
            if not group:
                continue
            final = [1000 * r["final_position_error"] for r in group]
            lines.append(f"| {ratio:.2f} | {material} | {sum(r['reached'] for r in group)}/{len(group)} | "
                         f"{sum(f < 10 for f in final)}/{len(group)} | {max(final):.1f} | "
                         f"{max(r['pos_err_max_mm'] for r in group):.1f} | "
                         f"{1000 * np.mean([r['learnt_c'] for r in group]):.1f} | "
                         f"{np.mean([r['sim_s'] for r in group]):.1f} |")
    return "\n".join(lines)


if __name__ == "__main__":
    stored_runs.main(__doc__, "curved_faces.jsonl", lambda: turning() + start(), table)
