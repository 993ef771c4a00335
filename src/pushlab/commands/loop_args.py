"""The options `demo` and `campaign` share for the loop: estimator, planning model, calibration offset and
a fitted object's parameters."""

from __future__ import annotations

from pushlab.estimation import ESTIMATORS
from pushlab.experiments.config import FILTER_DEFAULT_MODEL, PLANNING_MODELS


def add_loop_arguments(p, repeat: bool = False) -> None:
    """--estimator, --model, --calibration-offset (repeatable for a grid dimension when `repeat`), --params."""
    p.add_argument("--estimator", default="none", choices=ESTIMATORS,
                   help="none: plan from the latest scan and stop on one scan (the thesis's loop); filter: a "
                        "particle filter over pose, parameters and calibration offset (default none)")
    p.add_argument("--model", default=None, choices=PLANNING_MODELS,
                   help=f"planning (and filtering) model (default thesis; {FILTER_DEFAULT_MODEL} with --estimator "
                        "filter, the model the filter works best with)")
    p.add_argument("--calibration-offset", action="append" if repeat else "store", default=None, metavar="DX,DY",
                   help="the pusher lands this far (m, world frame) from where it was commanded, unknown to the "
                        "planner (5.1.2; default 0,0)" + ("; repeat for a grid dimension" if repeat else ""))
    p.add_argument("--params", default=None, metavar="OBJ.json",
                   help="a fitted object (`pushlab fit`): the planner's prior is centred on its parameters "
                        "(its belief about the object; the world keeps its own truth). Default: Table 4.2")
