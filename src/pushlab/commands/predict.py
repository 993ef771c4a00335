"""`pushlab predict`: one push through a model."""

from __future__ import annotations

import json
import math

from pushlab.commands.shape_args import add_shape_arguments
from pushlab.errors import PushlabError
from pushlab.geometry import Pose
from pushlab.models import MODEL_NAMES, get_model, predict
from pushlab.params import ParamPrior, parse_params
from pushlab.push import DEFAULT_TIP_RADIUS, Push
from pushlab.shapes import parse_shape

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
                   help="'mean' (the prior's mean), some of mu_s=..,mu_p=..,tau=..,mass=..,cof_x=..,cof_y=.., "
                        "or a fitted-object file OBJ.json from `pushlab fit` (its fitted values, the rest at the mean)")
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
    prior = ParamPrior.for_shape(shape)
    if args.params.endswith(".json"):  # a fitted object: its parameters as the fit read them
        from pushlab.models.fitted import model_reading_tau, read_fitted_for

        fitted = read_fitted_for(args.params, [args.shape])  # another shape's fit is refused, as in demo
        model, params = model_reading_tau(args.model), prior.mean().with_values(**fitted)
    else:
        params = parse_params(args.params, prior)
    final, modes = predict(model, shape, pose, push, params, args.tip_radius)
    if args.json:
        print(json.dumps({"pose": [final.x, final.y, final.theta], "modes": modes}))
    else:
        print(f"final pose: x {final.x:.4f} m, y {final.y:.4f} m, theta {math.degrees(final.theta):.2f} deg")
        if push.distance == 0:
            print("modes: none: a zero-length push (--from equals --to) does not move the tip or the object")
        else:
            print("modes: " + " -> ".join(modes))
    return 0
