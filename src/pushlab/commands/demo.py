"""`pushlab demo`: one experiment of Chapter 4 in the MuJoCo world, with a live table and a figure."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np

from pushlab.errors import PushlabError
from pushlab.experiments.trial import start_pose
from pushlab.geometry import pose_distance
from pushlab.loop import GOAL, PushRecord, run_experiment
from pushlab.params import ParamPrior
from pushlab.planner import Planner, PlannerConfig
from pushlab.plots import plot_experiment_log
from pushlab.world.arm_safety import ArmSafetyFilter
from pushlab.world.materials import MATERIALS
from pushlab.world.world import World, video_available

HELP = "Run one experiment (thesis Chapter 4) in the MuJoCo world and draw its log."

_HEADER = (f"{'push':>4}  {'predicted x,y,deg':>22}  {'perceived x,y,deg':>22}  {'true x,y,deg':>22}  "
           f"{'cost':>6}  {'dist':>6}  states")


def _fmt(pose) -> str:
    return f"{pose[0]:7.3f},{pose[1]:6.3f},{math.degrees(pose[2]):6.1f}"


def _print_row(i: int, rec: PushRecord) -> None:
    dist = float(pose_distance(np.asarray(rec.perceived), GOAL))
    states = " > ".join(s.replace("TRANSLATION", "T").replace("ROTATION", "R").replace("_AND_", "+")
                        for s in rec.states if s != "NO_CONTACT")
    fault = f"  FAULT: {rec.fault}" if rec.fault else ""
    print(f"{i:>4}  {_fmt(rec.predicted):>22}  {_fmt(rec.perceived):>22}  {_fmt(rec.true):>22}  "
          f"{rec.expected_cost:6.3f}  {dist:6.3f}  {states}{fault}", flush=True)


def add_arguments(p) -> None:
    p.add_argument("--out", default="./pushlab-demo", help="output folder (default ./pushlab-demo)")
    p.add_argument("--seed", type=int, default=0, help="seed of the start pose, samples and noise (default 0)")
    p.add_argument("--threads", default="1", help="threads for the planner's rollouts (default 1; same plan for any)")
    p.add_argument("--material", default="paper", help=f"box bottom: {', '.join(MATERIALS)} (default paper)")
    p.add_argument("--pusher", default="tip", choices=("tip", "panda"), help="kinematic tip or the Panda arm")
    p.add_argument("--video", action="store_true", help="also write experiment.gif (needs MUJOCO_GL=egl)")
    p.add_argument("--arm-safe", action="store_true",
                   help="with --pusher panda: reject candidate pushes whose arm motion would touch the box "
                        "elsewhere (5.1.3; about 40 ms per candidate)")


def run(args) -> int:
    out = Path(args.out)
    from pushlab.models.threads import parse_threads, set_threads

    set_threads(parse_threads(args.threads))
    video = False
    if args.video:
        video, reason = video_available()
        if not video:
            print(f"no video: {reason}", file=sys.stderr)
    root = np.random.SeedSequence(args.seed)
    start_seq, plan_seq, world_seq = root.spawn(3)
    start = start_pose(np.random.default_rng(start_seq))
    world = World(material=args.material, seed=int(world_seq.generate_state(1)[0]), start_pose=start,
                  perception="laser", actuation_noise=True, pusher=args.pusher, video=video)
    prior = ParamPrior.table_4_2(world.shape.width)
    if args.arm_safe and args.pusher != "panda":
        raise PushlabError("--arm-safe needs --pusher panda: the kinematic tip has no arm to check")
    candidate_filter = ArmSafetyFilter(world.config) if args.arm_safe else None
    planner = Planner(world.shape, prior, PlannerConfig(method="sampling", cost="distance"),
                      rng=np.random.default_rng(plan_seq), candidate_filter=candidate_filter)
    print(f"pushlab demo: {args.material} box {world.shape.width:.2f} x {world.shape.length:.2f} m, "
          f"pusher {args.pusher}, seed {args.seed}; start ({start.x:.3f}, {start.y:.3f}) m, goal (0.20, 0, 0)")
    print(_HEADER)
    record = run_experiment(world, planner, GOAL, mean_params=prior.mean(), on_push=_print_row)
    out.mkdir(parents=True, exist_ok=True)
    result = record.to_dict()
    (out / "experiment.json").write_text(json.dumps(result, indent=1))
    plot_experiment_log(result, world.shape, out / "experiment.png",
                        title=f"{args.material}, seed {args.seed}: {len(record.pushes)} pushes")
    verdict = "reached the goal" if record.reached else f"stopped ({record.fault or 'push limit'})"
    print(f"{verdict} after {len(record.pushes)} pushes: perceived distance {record.final_perceived_distance:.3f}, "
          f"true distance {record.final_true_distance:.3f}")
    print(f"wrote {out / 'experiment.json'} and {out / 'experiment.png'}")
    if video:
        world.save_gif(out / "experiment.gif")
        print(f"wrote {out / 'experiment.gif'}")
    return 0
