"""`pushlab bench [--threads N] [--json]`: the speed figures (see `pushlab.experiments.bench`)."""

from __future__ import annotations

import json
import sys

from pushlab.limits import MAX_MUJOCO_PUSHES, MAX_REPEATS, MAX_THREADS, check_count

HELP = ("Measure planning speed (101 candidates x 100 samples, one core) per model, rollouts/s of the models, "
        "the scalar reference and the MuJoCo world, scaling with samples and candidates, and 101 x 1000 on "
        "--threads threads.")


def add_arguments(parser) -> None:
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    parser.add_argument("--mujoco-pushes", type=int, default=5,
                        help=f"pushes simulated in MuJoCo, 1 to {MAX_MUJOCO_PUSHES} (default 5)")
    parser.add_argument("--repeats", type=int, default=15,
                        help=f"repeats per planning measurement (median), 1 to {MAX_REPEATS}")
    parser.add_argument("--threads", default="1",
                        help=f"threads for the 101 x 1000 planning step, 1 to {MAX_THREADS} (default 1)")


def run(args) -> int:
    from pushlab.experiments.bench import run_all, table
    from pushlab.models.threads import parse_threads

    check_count(args.mujoco_pushes, "--mujoco-pushes", 1, MAX_MUJOCO_PUSHES)
    check_count(args.repeats, "--repeats", 1, MAX_REPEATS)
    threads = parse_threads(args.threads)
    res = run_all(lambda msg: print(f"bench: {msg}", file=sys.stderr, flush=True), mujoco_pushes=args.mujoco_pushes,
                  repeats=args.repeats, threads=threads)
    print(json.dumps(res) if args.json else table(res))
    return 0
