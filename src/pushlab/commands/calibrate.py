"""`pushlab calibrate`: fit a simulator's friction settings to real pushes of one surface."""

from __future__ import annotations

import json
import sys

from pushlab.errors import PushlabError

HELP = ("Fit the world's pusher and support friction to real pushes (MIT push dataset) of one surface; write a "
        "material file the world takes (--material FILE.json), with before/after on a held-out half.")
ENGINES = ("mujoco", "pybullet")  # = realdata.evaluate.ENGINES (not imported: keeps the CLI start light)


def add_arguments(p) -> None:
    p.add_argument("--data", required=True, help="the MIT push data folder (holding eval/ and shapes.json)")
    p.add_argument("--engine", required=True, choices=ENGINES, help="the simulator to calibrate")
    p.add_argument("--out", required=True, help="the material file to write (.json)")
    p.add_argument("--speed", type=int, default=10, choices=(10, 20), help="pusher speed of the pushes (mm/s)")
    p.add_argument("--train-sample", type=int, default=8, help="training pushes per shape for each setting")
    p.add_argument("--test-sample", type=int, default=10, help="held-out pushes per shape for before/after")
    p.add_argument("--seed", type=int, default=0, help="seed of the train/test split and the samples (default 0)")
    p.add_argument("--json", action="store_true", help="print one JSON object (the calibration record)")


def run(args) -> int:
    from pushlab.limits import MAX_MUJOCO_PUSHES, check_count
    from pushlab.outputs import check_output_file, write_atomically
    from pushlab.realdata.calibrate import calibrate, format_calibration, write_calibrated

    out = check_output_file(args.out, "--out", suffix=".json")  # before the work, not after it
    if args.seed < 0:
        raise PushlabError(f"--seed must be an integer >= 0, got {args.seed}")
    check_count(args.train_sample, "--train-sample", 1, MAX_MUJOCO_PUSHES)
    check_count(args.test_sample, "--test-sample", 1, MAX_MUJOCO_PUSHES)
    log = None if args.json else (lambda line: print(line, file=sys.stderr, flush=True))
    record = calibrate(args.data, args.engine, args.speed, args.seed, args.train_sample, args.test_sample, log=log)
    with write_atomically(out) as temp:
        write_calibrated(record, temp)
    if args.json:
        json.dump(record, sys.stdout)
        print()
    else:
        print(format_calibration(record))
        print(f"wrote {out}")
    return 0
