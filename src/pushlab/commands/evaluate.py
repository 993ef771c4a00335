"""`pushlab evaluate`: the push models measured against real robot pushes (MIT push dataset)."""

from __future__ import annotations

import json
import sys

from pushlab.errors import PushlabError
from pushlab.models import MODEL_NAMES

HELP = "Replay real pushes (MIT push dataset) through the models; report final pose errors."


def add_arguments(p) -> None:
    p.add_argument("--data", required=True, help="the MIT push data folder (holding eval/ and shapes.json)")
    p.add_argument("--model", default="all", help=f"one of {', '.join(MODEL_NAMES)}, or all (default)")
    p.add_argument("--fit", action="store_true",
                   help="fit pusher friction and torque ratio per shape and speed on a seeded half of the "
                        "pushes, report on the other half")
    p.add_argument("--seed", type=int, default=0, help="seed of the --fit train/test split (default 0)")
    p.add_argument("--json", action="store_true", help="print one JSON object")


def run(args) -> int:
    from pushlab.evaluate import evaluate, format_table

    if args.model == "all":
        models = list(MODEL_NAMES)
    elif args.model in MODEL_NAMES:
        models = [args.model]
    else:
        raise PushlabError(f"unknown model {args.model!r}: allowed {', '.join(MODEL_NAMES)}, all")
    result = evaluate(args.data, models, do_fit=args.fit, seed=args.seed)
    if args.json:
        json.dump(result, sys.stdout)
        print()
    else:
        print(format_table(result))
    return 0
