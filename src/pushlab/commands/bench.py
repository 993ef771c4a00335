"""`pushlab bench [--threads N] [--json]`: the speed figures (see `pushlab.experiments.bench`)."""

from __future__ import annotations

import json
import sys

HELP = ("Measure planning speed (101 candidates x 100 samples, one core) per model, rollouts/s of the models, "
        "the scalar reference and the MuJoCo world, scaling with samples and candidates, one MPC step, and "
        "101 x 1000 on --threads threads.")


def add_arguments(parser) -> None:
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    parser.add_argument("--mujoco-pushes", type=int, default=5, help="pushes simulated in MuJoCo (default 5)")
    parser.add_argument("--repeats", type=int, default=15, help="repeats per planning measurement (median)")
    parser.add_argument("--threads", default="1", help="threads for the 101 x 1000 planning step (default 1)")


def run(args) -> int:
    from pushlab.errors import PushlabError
    from pushlab.experiments.bench import run_all, table
    from pushlab.models.threads import parse_threads

    if args.mujoco_pushes < 1 or args.repeats < 1:
        raise PushlabError("--mujoco-pushes and --repeats must be at least 1")
    threads = parse_threads(args.threads)
    res = run_all(lambda msg: print(f"bench: {msg}", file=sys.stderr, flush=True), mujoco_pushes=args.mujoco_pushes,
                  repeats=args.repeats, threads=threads)
    print(json.dumps(res) if args.json else table(res))
    return 0
