"""One object's fitted model parameters: `pushlab fit` (`pushlab.realdata.fit`) writes them (OBJ.json),
`predict --params OBJ.json` and the planner's prior (`pushlab.planning.prior`) read them.

The file: {"model": name, "shape": name, "surface": name, "vel": mm/s, "params": {"mu_p": ., "tau": .,
"cof_x": m, "cof_y": m}, "train_pushes": n, "fit_error": {"pos_mm": ., "angle_deg": ., "pushes": n}}.
params are `pushlab.params.PhysicalParams` fields: pusher friction, tau (the fraction of mu_s m g R, as
in `pushlab.params`; the limit-surface models read it as their ellipsoid ratio c = tau R) and the
centre of friction in the shape's object frame (the frame of the dataset's shapes.json). mu_s and mass
are not fitted: they drop out of quasi-static pushes. fit_error is on the group's pushes not used for
fitting.
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

from pushlab.errors import PushlabError
from pushlab.params import PhysicalParams

FIT_NAMES = ("mu_p", "tau", "cof_x", "cof_y")  # the fitted PhysicalParams fields


def model_reading_tau(name: str):
    """The batched model `name` as fitted parameters drive it: the limit-surface models take their
    torque ratio from tau (c = tau R) rather than from uniform pressure."""
    from pushlab.models import get_model
    from pushlab.models.limit_surface import LimitSurfaceModel

    model = get_model(name)
    if isinstance(model, LimitSurfaceModel):
        model = dataclasses.replace(model, torque_from="tau")
    return model


def read_fitted(path) -> dict:
    """The fitted-object file at `path`, checked; PushlabError naming the file and the problem."""
    path = Path(path)
    if not path.is_file():
        raise PushlabError(f"{path}: no such fitted-object file (write one with `pushlab fit ... --out FILE`)")
    try:
        doc = json.loads(path.read_text())
        params = {name: float(doc["params"][name]) for name in FIT_NAMES}
    except (OSError, UnicodeDecodeError, json.JSONDecodeError, KeyError, TypeError, ValueError) as exc:
        raise PushlabError(f"{path}: not a fitted-object file with params {', '.join(FIT_NAMES)} "
                           f"({type(exc).__name__}: {exc})") from None
    bad = [name for name, v in params.items() if not math.isfinite(v) or (name in ("mu_p", "tau") and v < 0)]
    if bad:
        raise PushlabError(f"{path}: params {', '.join(bad)} must be finite (and mu_p, tau >= 0)")
    return {**doc, "params": params}


def fitted_params(path, base: PhysicalParams) -> PhysicalParams:
    """`base` (e.g. a prior's mean) with the fitted fields of the file at `path` put in; use it as the
    planner's prior centre or as `predict`'s parameters."""
    return base.with_values(**read_fitted(path)["params"])


def read_fitted_for(path, shapes) -> dict[str, float]:
    """The fitted parameters of the file at `path`, refused unless every shape name in `shapes` is the
    fitted object's (its centre of friction is in that outline's frame)."""
    doc = read_fitted(path)
    other = sorted({str(s) for s in shapes} - {str(doc.get("shape"))})
    if other:
        raise PushlabError(f"{path} fits the object {doc.get('shape')!r}, but the shape pushed is "
                           f"{', '.join(map(repr, other))}: give --shape {doc.get('shape')}")
    return doc["params"]
