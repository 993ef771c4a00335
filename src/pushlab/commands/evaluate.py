"""`pushlab evaluate`: the push models measured against real robot pushes (MIT push dataset)."""

from __future__ import annotations

import json
import sys

from pushlab.errors import PushlabError
from pushlab.limits import MAX_MUJOCO_PUSHES, check_count
from pushlab.models import MODEL_NAMES
from pushlab.outputs import check_output_file, write_atomically

DEFAULT_MUJOCO_SAMPLE = 50  # = realdata.evaluate.DEFAULT_MUJOCO_SAMPLE (not imported: keeps the CLI start light)

HELP = "Replay real pushes (MIT push dataset) through the models; report final pose errors."


def add_arguments(p) -> None:
    p.add_argument("--data", required=True, help="the MIT push data folder (holding eval/ and shapes.json)")
    p.add_argument("--model", default="all",
                   help=f"one of {', '.join(MODEL_NAMES)}, limit-surface-exact (the exact limit surface of "
                        "uniform pressure; physics-only, unfitted under --fit), mujoco or pybullet (the MuJoCo world, "
                        "PyBullet with the same object, support and tip, on a sample of the pushes), "
                        "limit-surface-pressure (the exact limit surface of a fitted "
                        "pressure grid; uniform without --fit; about a minute a shape under --fit), a "
                        "comma-separated list of them, or all (default: the models and limit-surface-exact, not "
                        "the engines or limit-surface-pressure)")
    p.add_argument("--mujoco-sample", type=int, default=DEFAULT_MUJOCO_SAMPLE,
                   help=f"pushes per shape and speed simulated with --model mujoco or pybullet (seeded; 1 to "
                        f"{MAX_MUJOCO_PUSHES}; default {DEFAULT_MUJOCO_SAMPLE})")
    p.add_argument("--speed", type=int, choices=(10, 20), help="only the pushes at this speed (mm/s; default both)")
    p.add_argument("--material", action="append", default=[],
                   help="a calibrated material file (`pushlab calibrate`): its engine uses its mu_p and mu_s "
                        "(repeat for both engines)")
    p.add_argument("--fit", action="store_true",
                   help="fit pusher friction, torque ratio and centre of friction per shape and speed on a seeded "
                        "half of the pushes, report on the other half, with a learning curve (10-200 pushes)")
    p.add_argument("--figure", help="with --fit: write the learning-curve figure to this PNG file")
    p.add_argument("--seed", type=int, default=0, help="seed of the --fit train/test split (default 0)")
    p.add_argument("--json", action="store_true", help="print one JSON object")


def run(args) -> int:
    from pushlab.realdata.calibrate import read_calibrated
    from pushlab.realdata.evaluate import ENGINES, EVAL_MODELS, PRESSURE_MODEL, evaluate, format_table

    if args.figure is not None and not args.fit:
        raise PushlabError("--figure draws the learning curve of --fit: add --fit")
    if args.seed < 0:
        raise PushlabError(f"--seed must be an integer >= 0, got {args.seed}")
    check_count(args.mujoco_sample, "--mujoco-sample", 1, MAX_MUJOCO_PUSHES)
    if args.figure is not None:
        check_output_file(args.figure, "--figure", suffix=".png")  # before the work, not after it
    allowed = (*EVAL_MODELS, *ENGINES)
    if args.model == "all":
        models = [m for m in EVAL_MODELS if m != PRESSURE_MODEL]
    else:
        models = [m.strip() for m in args.model.split(",")]
        for m in models:
            if m not in allowed:
                raise PushlabError(f"unknown model {m!r}: allowed {', '.join(allowed)}, all")
    materials = dict(read_calibrated(path) for path in args.material)
    result = evaluate(args.data, models, do_fit=args.fit, seed=args.seed, mujoco_pushes=args.mujoco_sample,
                      speeds=None if args.speed is None else (args.speed,), materials=materials)
    if args.figure:
        from pushlab.realdata.learning_curve import plot_learning_curve

        with write_atomically(args.figure) as temp:
            plot_learning_curve(result, temp)
    if args.json:
        json.dump(result, sys.stdout)
        print()
    else:
        print(format_table(result))
    return 0
