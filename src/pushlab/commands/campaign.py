"""`pushlab campaign`: run the Chapter 4 grid of experiments into an SQLite result store."""

from __future__ import annotations

import argparse
import json
import os
import shlex
import sys
import time
from pathlib import Path

from pushlab.commands.loop_args import add_loop_arguments
from pushlab.commands.scene_args import add_scene_arguments, resolve_scene
from pushlab.commands.shape_args import add_shape_arguments
from pushlab.errors import PushlabError, PushlabFault
from pushlab.experiments.config import (
    CONTROLLERS,
    COSTS,
    DEFAULT_METHODS,
    DEFAULT_SHAPE,
    MATERIALS,
    METHODS,
    PUSHERS,
    TASKS,
    WORKSPACE_TEXT,
    CampaignConfig,
    parse_cof_offset,
    parse_goal,
    parse_names,
    parse_push_distances,
    planning_model,
    resolve_shape,
)
from pushlab.experiments.continuous_trial import check_continuous_cells
from pushlab.experiments.obstacle_tasks import OBSTACLE_TASKS
from pushlab.experiments.runner import check_dask_scheduler, run_campaign
from pushlab.experiments.store import ResultStore, StoreFault
from pushlab.experiments.worlds import check_cells_buildable
from pushlab.limits import MAX_EPISODE_PUSHES, MAX_SAMPLES, MAX_THREADS, MAX_TRIALS, MAX_WORKERS
from pushlab.models.fitted import read_fitted_for
from pushlab.models.threads import parse_threads
from pushlab.outputs import check_output_file
from pushlab.planning.planner import LOOKAHEADS

HELP = "Run the thesis Chapter 4 campaign (methods x costs x materials, plus the baseline) into SQLite."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", required=True, help="result store (SQLite); refused if it exists, unless --resume")
    parser.add_argument("--trials", default="10", help=f"trials per cell, 1 to {MAX_TRIALS:,} (default 10)")
    parser.add_argument("--workers", default=None,
                        help=f"local worker processes, 1 to {MAX_WORKERS} (default: the number of cores)")
    parser.add_argument("--dask", default=None, metavar="ADDRESS",
                        help="run on this Dask scheduler (tcp://HOST:PORT) instead (default: local processes); an "
                             "address where no scheduler answers Dask's handshake within 5 s is refused")
    parser.add_argument("--threads", default="1",
                        help=f"threads per worker for the planner's rollouts, 1 to {MAX_THREADS} (default 1)")
    parser.add_argument("--resume", action="store_true", help="continue an existing store, skipping finished trials")
    parser.add_argument("--seed", default="0", help="campaign seed (default 0)")
    parser.add_argument("--materials", default=",".join(MATERIALS), help=f"subset of {','.join(MATERIALS)}")
    parser.add_argument("--methods", default=",".join(DEFAULT_METHODS),
                        help=f"subset of {','.join(METHODS)} (default {','.join(DEFAULT_METHODS)}; "
                             "belief needs --estimator filter)")
    parser.add_argument("--costs", default=",".join(COSTS), help=f"subset of {','.join(COSTS)}")
    parser.add_argument("--controller", default="stop-and-look", choices=CONTROLLERS,
                        help="stop-and-look: the methods' loop (default); mpc: push without stopping, the continuous "
                             "MPC (pushlab track's) on the same starts instead; both: the methods and the MPC")
    parser.add_argument("--pusher", default="tip", help=f"one of {', '.join(PUSHERS)} (default tip)")
    parser.add_argument("--cof-offset", action="append", default=None, metavar="DX,DY",
                        help="true centre-of-friction offset in m, box frame (5.2.1); repeat for a grid dimension "
                             "(default 0,0)")
    add_loop_arguments(parser, repeat=True)
    add_shape_arguments(parser, repeat=True, default=DEFAULT_SHAPE)
    parser.add_argument("--task", default=None, choices=tuple(TASKS) + tuple(OBSTACLE_TASKS),
                        help="goal preset: thesis (0.20, 0, 0), Chapter 4's; turn (0.10, 0.10, 90 deg); among "
                             "obstacles around, gap, wall, corner (docs/obstacles.md) (default thesis)")
    add_scene_arguments(parser)
    parser.add_argument("--goal", default=None, metavar="X,Y,THETA_DEG",
                        help=f"goal pose (m, m, degrees) instead of a --task; {WORKSPACE_TEXT}")
    parser.add_argument("--lookahead", default="greedy", choices=LOOKAHEADS,
                        help="greedy: one push ahead (default); two: two-push sequences")
    parser.add_argument("--push-distances", default="0.04", metavar="D[,D...]",
                        help="push distances in m (5.2.2): one cell per item; '+' joins a candidate list")
    # Hidden: test and quick-run settings (they are part of the configuration hash).
    parser.add_argument("--world", default="mujoco", help=argparse.SUPPRESS)
    parser.add_argument("--perception", default="laser", help=argparse.SUPPRESS)
    parser.add_argument("--samples", default="100", help=argparse.SUPPRESS)
    parser.add_argument("--max-pushes", default="15", help=argparse.SUPPRESS)
    parser.add_argument("--no-progress", action="store_true", help=argparse.SUPPRESS)




def _int(text: str, what: str, low: int, high: int | None = None) -> int:
    try:
        value = int(text)
    except (TypeError, ValueError):
        raise PushlabError(f"malformed integer {text!r} for {what}") from None
    if value < low or (high is not None and value > high):
        allowed = f"at least {low}" if high is None else f"between {low} and {high}"
        raise PushlabError(f"{what} must be {allowed}, got {value}")
    return value


def config_from_args(args) -> CampaignConfig:
    """The campaign configuration named by the arguments; bad input raises PushlabError naming it."""
    offsets = tuple(dict.fromkeys(parse_cof_offset(t) for t in (args.cof_offset or ["0,0"])))
    calibration = tuple(dict.fromkeys(parse_cof_offset(t, "--calibration-offset")
                                      for t in (args.calibration_offset or ["0,0"])))
    layout, task_goal, start_range = resolve_scene(args)
    return CampaignConfig(
        materials=parse_names(args.materials, "material", MATERIALS),
        methods=_methods(args),
        costs=parse_names(args.costs, "cost", COSTS),
        trials=_int(args.trials, "--trials", 1, MAX_TRIALS),
        seed=_int(args.seed, "--seed", 0),
        pusher=args.pusher,
        cof_offsets=offsets,
        push_distance_sets=parse_push_distances(args.push_distances),
        world=args.world,
        perception=args.perception,
        samples=_int(args.samples, "--samples", 1, MAX_SAMPLES),
        max_pushes=_int(args.max_pushes, "--max-pushes", 1, MAX_EPISODE_PUSHES),
        calibration_offsets=calibration,
        model=planning_model(args.model, args.estimator),
        estimator=args.estimator,
        shapes=tuple(dict.fromkeys(resolve_shape(t, args.shapes_file) for t in (args.shape or [DEFAULT_SHAPE]))),
        goal=task_goal if task_goal is not None and args.goal is None else _goal(args),
        lookahead=args.lookahead,
        scene=layout.to_json(),
        start_range=start_range,
        prior_centre=tuple(read_fitted_for(args.params, args.shape or [DEFAULT_SHAPE]).items()) if args.params else (),
    )


def _methods(args) -> tuple[str, ...]:
    """--methods with --controller: mpc runs the continuous controller alone, both adds it to the methods."""
    methods = parse_names(args.methods, "method", METHODS)
    if args.controller == "mpc":
        return ("mpc",)
    if args.controller == "both" and "mpc" not in methods:
        return (*methods, "mpc")
    return methods


def _goal(args) -> tuple[float, float, float]:
    """The campaign's goal (m, m, rad): --goal, else the --task preset (thesis by default)."""
    if args.goal is not None and args.task is not None:
        raise PushlabError("give --task or --goal, not both")
    if args.goal is not None:
        return tuple(float(v) for v in parse_goal(args.goal).as_array())
    return TASKS.get(args.task or "thesis", TASKS["thesis"])



def resume_command(argv: list[str], out: Path) -> str:
    """The command that continues the campaign typed as `argv` from the store at `out`."""
    given, i = [], 0
    while i < len(argv):
        token = argv[i]
        if token == "--out" and i + 1 < len(argv):
            given += ["--out", str(out)]
            i += 2
            continue
        given.append(f"--out={out}" if token.startswith("--out=") else token)
        i += 1
    return shlex.join(["pushlab", *given] + ([] if "--resume" in given else ["--resume"]))


def run(args) -> int:
    config = config_from_args(args)
    workers = _int(args.workers, "--workers", 1, MAX_WORKERS) if args.workers is not None else (os.cpu_count() or 1)
    threads = parse_threads(args.threads)
    argv = getattr(args, "argv", sys.argv[1:])
    check_cells_buildable(config.cells())  # a world that cannot be built is refused before the store
    check_continuous_cells(config.cells())  # so is a goal the continuous loop cannot plan for
    if args.dask is not None:
        check_dask_scheduler(args.dask)  # so is an address where no Dask scheduler answers
    out = check_output_file(args.out)  # a name too long, a folder, a device: refused before anything is made
    fresh = not out.exists()
    store = ResultStore.create(out, resume=args.resume)
    try:
        store.claim_campaign({**config.__dict__, "argv": argv})
        t0 = time.perf_counter()
        counts = run_campaign(config, store, workers=workers, dask_address=args.dask, progress=not args.no_progress,
                              threads=threads)
        wall = time.perf_counter() - t0
    except KeyboardInterrupt:
        stored = len(store.done_keys())
        print(f"pushlab campaign: interrupted; {stored} of {len(config.trials_list())} trials are stored in "
              f"{str(out)!r}. Continue with: {resume_command(argv, out)}", file=sys.stderr)
        return 130
    except StoreFault as fault:
        hint = f"; continue with: {resume_command(argv, fault.kept)}" if fault.kept is not None else \
            "; run the campaign again"
        raise PushlabFault(f"{fault} ({len(config.trials_list())} in the campaign){hint}") from None
    except PushlabFault as fault:  # the cluster stopped the run: the store is fine
        raise PushlabFault(f"{fault}; {len(store.done_keys())} of {len(config.trials_list())} trials are stored in "
                           f"{str(out)!r}; continue with: {resume_command(argv, out)}") from None
    except PushlabError:
        if fresh and not store.done_keys():  # a refused run leaves no store behind
            store.close()
            out.unlink(missing_ok=True)
        raise
    finally:
        store.close()
    print(json.dumps({**counts, "wall_s": round(wall, 1), "out": str(args.out)}))
    return 0
