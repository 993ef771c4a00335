"""`pushlab demo`: one experiment of Chapter 4 in the MuJoCo world, with a live table and a figure."""

from __future__ import annotations

import json
import math
import sys

import numpy as np

from pushlab import __version__
from pushlab.commands.loop_args import add_loop_arguments
from pushlab.commands.scene_args import add_scene_arguments, resolve_scene
from pushlab.commands.shape_args import add_shape_arguments
from pushlab.control.stop_and_look import PushRecord, pose_list, run_experiment
from pushlab.errors import PushlabError
from pushlab.estimation import FilterConfig, ParticleFilter
from pushlab.experiments import mcap_log
from pushlab.experiments.config import (
    DEFAULT_SHAPE,
    GOAL_TEXT,
    WORKSPACE_TEXT,
    parse_cof_offset,
    parse_goal,
    planning_model,
)
from pushlab.experiments.log_figure import plot_demo
from pushlab.experiments.obstacle_tasks import OBSTACLE_TASKS
from pushlab.experiments.trial import start_pose
from pushlab.geometry import Pose, pose_distance
from pushlab.limits import MAX_THREADS
from pushlab.models.fitted import read_fitted_for
from pushlab.obstacles import check_layout
from pushlab.outputs import UNITS, check_output_file, check_output_folder, staged_folder
from pushlab.params import ParamPrior
from pushlab.planning.obstacle_planner import ObstaclePlanner
from pushlab.planning.planner import LOOKAHEADS, Planner, PlannerConfig
from pushlab.planning.planner import METHODS as PLANNER_METHODS
from pushlab.planning.prior import planning_prior_and_model
from pushlab.push import check_calibration_offset
from pushlab.shapes import parse_shape
from pushlab.world.arm.safety import ArmSafetyFilter
from pushlab.world.materials import MATERIALS, get_material
from pushlab.world.world import World, video_available

HELP = "Run one experiment (thesis Chapter 4) in the MuJoCo world and draw its log."

_HEADER = (f"{'push':>4}  {'predicted x,y,deg':>22}  {'perceived x,y,deg':>22}  {'true x,y,deg':>22}  "
           f"{'cost':>6}  {'dist':>6}  states")


def _fmt(pose) -> str:
    return f"{pose[0]:7.3f},{pose[1]:6.3f},{math.degrees(pose[2]):6.1f}"


def _print_row(i: int, rec: PushRecord, goal: Pose, order: int) -> None:
    dist = float(pose_distance(np.asarray(rec.perceived), goal, order))
    states = " > ".join(s.replace("TRANSLATION", "T").replace("ROTATION", "R").replace("_AND_", "+")
                        for s in rec.states if s != "NO_CONTACT")
    fault = f"  FAULT: {rec.fault}" if rec.fault else ""
    print(f"{i:>4}  {_fmt(rec.predicted):>22}  {_fmt(rec.perceived):>22}  {_fmt(rec.true):>22}  "
          f"{rec.expected_cost:6.3f}  {dist:6.3f}  {states}{fault}", flush=True)


def add_arguments(p) -> None:
    p.add_argument("--out", default="./pushlab-demo", help="output folder (default ./pushlab-demo)")
    p.add_argument("--seed", type=int, default=0, help="seed of the start pose, samples and noise (default 0)")
    p.add_argument("--threads", default="1",
                   help=f"threads for the planner's rollouts, 1 to {MAX_THREADS} (default 1; same plan for any)")
    p.add_argument("--material", default="paper",
                   help=f"bottom: {', '.join(MATERIALS)} or a material file (.json; pushlab calibrate) (default paper)")
    add_shape_arguments(p, default=DEFAULT_SHAPE)
    p.add_argument("--lookahead", default="greedy", choices=LOOKAHEADS,
                   help="greedy: one push ahead (default); two: two-push sequences")
    p.add_argument("--goal", default=None, metavar="X,Y,THETA_DEG",
                   help=f"goal pose (m, m, degrees; default {GOAL_TEXT}); {WORKSPACE_TEXT}")
    p.add_argument("--task", default=None, choices=tuple(OBSTACLE_TASKS),
                   help="an obstacle preset (docs/obstacles.md): its obstacles, goal and start range")
    add_scene_arguments(p)
    p.add_argument("--pusher", default="tip", choices=("tip", "panda"), help="kinematic tip or the Panda arm")
    p.add_argument("--video", action="store_true", help="also write experiment.gif (needs MUJOCO_GL=egl)")
    p.add_argument("--mcap", default=None, metavar="FILE",
                   help="also write the run as MCAP with Foxglove's schemas (poses, the tip, the belief, scans)")
    p.add_argument("--method", default="sampling", choices=PLANNER_METHODS,
                   help="sampling: parameter samples from the prior (thesis 3.2.3); mean: the prior's mean; "
                        "belief: joint samples of the posterior, needs --estimator filter (default sampling)")
    add_loop_arguments(p)
    p.add_argument("--arm-safe", action="store_true",
                   help="with --pusher panda: reject candidate pushes whose arm motion would touch the box "
                        "elsewhere (5.1.3; about 40 ms per candidate)")


def run(args) -> int:
    if args.seed < 0:
        raise PushlabError(f"--seed must be an integer >= 0, got {args.seed}")
    if args.method == "belief" and args.estimator != "filter":
        raise PushlabError("--method belief plans on the posterior: it needs --estimator filter")
    from pushlab.models.threads import parse_threads, set_threads

    set_threads(parse_threads(args.threads))
    if args.arm_safe and args.pusher != "panda":
        raise PushlabError("--arm-safe needs --pusher panda: the kinematic tip has no arm to check")
    calibration = check_calibration_offset(parse_cof_offset(args.calibration_offset or "0,0", "--calibration-offset"))
    model = planning_model(args.model, args.estimator)
    fitted = read_fitted_for(args.params, [args.shape]) if args.params else None
    if args.task and args.goal is not None:
        raise PushlabError("give --task or --goal, not both")
    layout, task_goal, start_range = resolve_scene(args)
    shape = parse_shape(args.shape, args.shapes_file)
    goal = parse_goal(GOAL_TEXT if args.goal is None else args.goal) if task_goal is None else Pose(*task_goal)
    check_layout(layout, shape, (0.0, 0.0, 0.0), start_range, goal.as_array())
    get_material(args.material)
    mcap_path = check_output_file(args.mcap, "--mcap") if args.mcap is not None else None
    if mcap_path is not None:
        mcap_log.require()
    out = check_output_folder(args.out)  # before the experiment, not after it; created only to write
    can_render, render_note = video_available()
    video = args.video and can_render
    if args.video and not can_render:
        print(f"no video: {render_note}", file=sys.stderr)
    root = np.random.SeedSequence(args.seed)
    start_seq, plan_seq, world_seq, filter_seq = root.spawn(4)
    start = start_pose(np.random.default_rng(start_seq), start_range)
    world = World(material=args.material, seed=int(world_seq.generate_state(1)[0]), start_pose=start,
                  perception="laser", actuation_noise=True, pusher=args.pusher, video=video, goal_marker=goal,
                  calibration_offset=calibration, shape=shape, obstacles=layout)
    start_view = world.render_top() if can_render else None
    prior, planning = planning_prior_and_model(ParamPrior.for_shape(world.shape), model, fitted,
                                               learning=args.estimator == "filter")
    candidate_filter = ArmSafetyFilter(world.config) if args.arm_safe else None
    planner = Planner(world.shape, prior, PlannerConfig(method=args.method, cost="distance", model=model,
                                                    lookahead=args.lookahead),
                      rng=np.random.default_rng(plan_seq), model=planning, candidate_filter=candidate_filter)
    if layout:
        planner = ObstaclePlanner(planner, layout)
    estimator = None
    if args.estimator == "filter":
        estimator = ParticleFilter(world.shape, prior, planning, FilterConfig(), np.random.default_rng(filter_seq))
    print(f"pushlab demo: {args.material} {world.shape.name} ({world.shape.width:.3f} x {world.shape.length:.3f} m), "
          f"pusher {args.pusher}, seed {args.seed}; start ({start.x:.3f}, {start.y:.3f}) m, goal ({goal.x:.2f}, "
          f"{goal.y:.2f}, {math.degrees(goal.theta):.0f} deg); "
          f"model {model}, method {args.method}, estimator {args.estimator}")
    print(_HEADER)
    order = world.shape.symmetry_order
    log = mcap_log.McapLog(mcap_path, world.shape, goal, height=world.config.box_size[2]) if mcap_path else None

    def on_push(i: int, rec: PushRecord) -> None:
        _print_row(i, rec, goal, order)
        if log is not None:
            t_ns = round(world.sim.data.time * 1e9)
            if i == 1:
                log.start(0, Pose(*rec.true_before), Pose(*rec.before))
            log.push(t_ns, rec.push, Pose(*rec.true), Pose(*rec.perceived), Pose(*rec.predicted),
                     scan=np.concatenate(world.last_scans) if world.last_scans else None,
                     particles=estimator.poses if estimator is not None else None)

    try:
        record = run_experiment(world, planner, goal, mean_params=prior.mean(), estimator=estimator,
                                on_push=on_push, state_model=planning)
    finally:
        if log is not None:
            log.close()
    result = record.to_dict()
    if layout:
        result["obstacles"] = layout.to_dict()
    config = {"material": args.material, "method": args.method, "cost": "distance", "model": model,
              "estimator": args.estimator, "shape": args.shape,
              "outline": world.shape.vertices.tolist(), "pusher": args.pusher, "lookahead": args.lookahead,
              "seed": args.seed, "goal": pose_list(goal), "calibration_offset": list(calibration),
              "params_file": args.params, "world": "mujoco", "perception": "laser", "task": args.task}
    document = {"pushlab": __version__, "units": UNITS, "config": config, **result}
    verdict = "reached the goal" if record.reached else f"stopped ({record.fault or 'push limit'})"
    with staged_folder(out) as stage:  # all the files or none
        (stage / "experiment.json").write_text(json.dumps(document, indent=1))
        plot_demo(result, world.shape, stage / "experiment.png",
                  title=f"{args.material} box, {args.pusher}, seed {args.seed}: {verdict} after "
                        f"{len(record.pushes)} pushes (distance to the goal: "
                        f"{'believed' if estimator else 'perceived'} {record.final_perceived_distance:.3f}, "
                        f"true {record.final_true_distance:.3f})",
                  views=(start_view, world.render_top()) if can_render else None,
                  note=f"No rendered view: {render_note}.")
        if video:
            world.save_gif(stage / "experiment.gif")
    print(f"{verdict} after {len(record.pushes)} pushes ({record.termination_rule}): estimated distance "
          f"{record.final_perceived_distance:.3f}, true distance {record.final_true_distance:.3f}")
    if layout:
        forces = ", ".join(f"{c['body']} {c['peak_force']:.1f} N" for c in record.contacts)
        print(f"obstacle contacts: {record.obstacle_contacts}" + (f" ({forces})" if forces else ""))
    if estimator is not None:
        b = estimator.summary()["params"]
        print("final belief: " + ", ".join(f"{k} {v:.3f}" for k, v in b.items()))
    print(f"wrote {out / 'experiment.json'} and {out / 'experiment.png'}")
    if log is not None:
        print(f"wrote {mcap_path} (open it in Foxglove)")
    if video:
        print(f"wrote {out / 'experiment.gif'}")
    return 0
