"""`pushlab predict`: one push through a model."""

from __future__ import annotations

import json
import math

from pushlab.commands.shape_args import add_shape_arguments
from pushlab.errors import PushlabError
from pushlab.geometry import Pose, parse_shape
from pushlab.models import MODEL_NAMES, get_model, predict
from pushlab.params import ParamPrior, parse_params
from pushlab.push import DEFAULT_TIP_RADIUS, Push

HELP = "Predict where one push moves the object."


def parse_numbers(text: str, count: int, what: str) -> list[float]:
    """Parse `count` comma-separated numbers, or raise a PushlabError naming `what`."""
    parts = text.split(",")
    try:
        values = [float(v) for v in parts]
    except ValueError:
        raise PushlabError(f"malformed number in {what} {text!r}: expected {count} comma-separated numbers") from None
    if len(values) != count or not all(math.isfinite(v) for v in values):
        raise PushlabError(f"{what} {text!r}: expected {count} finite comma-separated numbers")
    return values


def add_arguments(p) -> None:
    p.add_argument("--model", required=True, help=f"one of {', '.join(MODEL_NAMES)}")
    add_shape_arguments(p, required=True)
    p.add_argument("--pose", required=True, help="object pose X,Y,THETA_DEG (m, m, degrees)")
    p.add_argument("--from", dest="start", required=True, help="tip centre start X,Y (world, m)")
    p.add_argument("--to", dest="end", required=True, help="tip centre end X,Y (world, m)")
    p.add_argument("--params", default="mean",
                   help="'mean' (the prior's mean) or some of mu_s=..,mu_p=..,tau=..,mass=..,cof_x=..,cof_y=..")
    p.add_argument("--tip-radius", type=float, default=DEFAULT_TIP_RADIUS, help="tip radius in m (default 0.005)")
    p.add_argument("--json", action="store_true", help="print one JSON object")


def run(args) -> int:
    model = get_model(args.model)
    shape = parse_shape(args.shape, args.shapes_file)
    x, y, theta_deg = parse_numbers(args.pose, 3, "--pose")
    pose = Pose(x, y, math.radians(theta_deg))
    push = Push.from_points(parse_numbers(args.start, 2, "--from"), parse_numbers(args.end, 2, "--to"))
    if not (args.tip_radius >= 0 and math.isfinite(args.tip_radius)):
        raise PushlabError(f"--tip-radius must be a finite number >= 0 m, got {args.tip_radius}")
    params = parse_params(args.params, ParamPrior.for_shape(shape))
    final, modes = predict(model, shape, pose, push, params, args.tip_radius)
    if args.json:
        print(json.dumps({"pose": [final.x, final.y, final.theta], "modes": modes}))
    else:
        print(f"final pose: x {final.x:.4f} m, y {final.y:.4f} m, theta {math.degrees(final.theta):.2f} deg")
        print("modes: " + " -> ".join(modes))
    return 0
