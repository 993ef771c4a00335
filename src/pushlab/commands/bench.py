"""`pushlab bench [--json]`: the speed figures (see `pushlab.bench`)."""

from __future__ import annotations

import json
import sys

HELP = ("Measure planning speed (101 candidates x 100 samples, one core) per model, rollouts/s of the models, "
        "the scalar reference and the MuJoCo world, and scaling with samples and candidates.")


def add_arguments(parser) -> None:
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    parser.add_argument("--mujoco-pushes", type=int, default=5, help="pushes simulated in MuJoCo (default 5)")
    parser.add_argument("--repeats", type=int, default=15, help="repeats per planning measurement (median)")


def run(args) -> int:
    from pushlab.bench import run_all, table
    from pushlab.errors import PushlabError

    if args.mujoco_pushes < 1 or args.repeats < 1:
        raise PushlabError("--mujoco-pushes and --repeats must be at least 1")
    res = run_all(lambda msg: print(f"bench: {msg}", file=sys.stderr, flush=True), mujoco_pushes=args.mujoco_pushes,
                  repeats=args.repeats)
    print(json.dumps(res) if args.json else table(res))
    return 0
