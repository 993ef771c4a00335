"""`pushlab fit`: one object's model fitted to its real pushes (MIT push dataset), written as OBJ.json."""

from __future__ import annotations

import json

from pushlab.limits import MAX_SEED, MAX_TRAIN_PUSHES, check_count
from pushlab.models import MODEL_NAMES
from pushlab.outputs import check_output_file, write_text_atomically
from pushlab.realdata.fit import DEFAULT_TRAIN_PUSHES

HELP = "Fit one object's push model (pusher friction, torque ratio, centre of friction) to real pushes."


def add_arguments(p) -> None:
    p.add_argument("--data", required=True, help="the MIT push data folder (holding eval/ and shapes.json)")
    p.add_argument("--shape", required=True, help="the object's shape name in the data (e.g. rect1, butter)")
    p.add_argument("--model", default="limit-surface",
                   help=f"one of {', '.join(MODEL_NAMES)} (default limit-surface)")
    p.add_argument("--pushes", type=int, default=DEFAULT_TRAIN_PUSHES,
                   help=f"training pushes, a seeded choice of the group's, 1 to {MAX_TRAIN_PUSHES} "
                        f"(default {DEFAULT_TRAIN_PUSHES}); "
                        "the rest measure fit_error")
    p.add_argument("--surface", help="the surface (default: the only one in the data)")
    p.add_argument("--vel", type=int, default=10, help="push speed in mm/s (default 10)")
    p.add_argument("--seed", type=int, default=0, help="seed of the choice of training pushes (default 0)")
    p.add_argument("--out", required=True, help="the fitted-object JSON file to write")
    p.add_argument("--json", action="store_true", help="also print the written object")


def run(args) -> int:
    from pushlab.realdata.fit import fit_object

    check_count(args.pushes, "--pushes", 1, MAX_TRAIN_PUSHES)
    check_count(args.seed, "--seed", 0, MAX_SEED)
    out = check_output_file(args.out, suffix=".json")  # before the fit, not after it
    doc = fit_object(args.data, args.shape, args.model, args.pushes, args.surface, args.vel, args.seed)
    write_text_atomically(out, json.dumps(doc, indent=1) + "\n")
    if args.json:
        print(json.dumps(doc))
    else:
        p, e = doc["params"], doc["fit_error"]
        print(f"{doc['model']} on {doc['shape']} ({doc['surface']}, {doc['vel']} mm/s), {doc['train_pushes']} pushes: "
              f"mu_p {p['mu_p']:.3f}, tau {p['tau']:.3f}, cof ({1000 * p['cof_x']:.1f}, {1000 * p['cof_y']:.1f}) mm")
        print(f"error on the other {e['pushes']} pushes: {e['pos_mm']:.2f} mm / {e['angle_deg']:.2f} deg; wrote {out}")
    return 0
