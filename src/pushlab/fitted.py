"""One object's fitted model parameters: `pushlab fit` writes them (OBJ.json), `predict --params OBJ.json`
and the planner's prior read them.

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

import numpy as np

from pushlab.errors import PushlabError
from pushlab.params import ParamPrior, PhysicalParams

FIT_NAMES = ("mu_p", "tau", "cof_x", "cof_y")  # the fitted PhysicalParams fields
DEFAULT_TRAIN_PUSHES = 100  # the learning curve flattens by 100 pushes (README)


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


def planning_prior_and_model(prior: ParamPrior, model_name: str, fitted: dict[str, float] | None = None):
    """The planner's (and the filter's) prior and batched model. With `fitted` (the "params" of a
    fitted-object file, `read_fitted`), the prior's intervals are centred on the fitted values (the
    planner's belief about the object, not the world's truth) and the model reads tau as the fit did."""
    from pushlab.models import get_model

    if not fitted:
        return prior, get_model(model_name)
    return prior.centred_on(fitted), model_reading_tau(model_name)


def fit_object(data_dir, shape: str, model: str = "limit-surface", pushes: int = DEFAULT_TRAIN_PUSHES,
               surface: str | None = None, vel: int = 10, seed: int = 0) -> dict:
    """Fit `model` to `pushes` pushes of one (surface, shape, speed) group of the MIT push data in
    `data_dir` (a seeded choice); returns the fitted-object document (see the module docstring),
    fit_error measured on the group's other pushes. surface None: the only one in the data."""
    from pushlab import evaluate as ev
    from pushlab.data import load_eval_dir, read_shapes

    fittable = [m for m in ev.EVAL_MODELS if m not in ev.PHYSICS_ONLY]
    if model not in fittable:
        raise PushlabError(f"unknown or unfittable model {model!r}: allowed {', '.join(fittable)}")
    root = Path(data_dir)
    groups = load_eval_dir(root)
    surfaces = sorted({g.surface for g in groups})
    if surface is None:
        if len(surfaces) != 1:
            raise PushlabError(f"the data holds several surfaces ({', '.join(surfaces)}): choose one with --surface")
        surface = surfaces[0]
    chosen = [g for g in groups if (g.surface, g.shape, g.vel) == (surface, shape, vel)]
    if not chosen:
        have = sorted({f"{g.shape} ({g.surface}, {g.vel} mm/s)" for g in groups})
        raise PushlabError(f"no pushes of shape {shape!r} on {surface!r} at {vel} mm/s in {root}: "
                           f"have {', '.join(have)}")
    group = chosen[0]
    if not (int(pushes) == pushes and 1 <= pushes < len(group)):
        raise PushlabError(f"--pushes must be a whole number from 1 to {len(group) - 1} (the group has "
                           f"{len(group)} pushes; at least one is kept to measure the fit), got {pushes}")
    shapes_path = root / "shapes.json" if (root / "shapes.json").is_file() else root.parent / "shapes.json"
    replay = ev.prepare(group, read_shapes(shapes_path)[shape])
    order = np.random.default_rng([seed, 3, *f"{surface}/{shape}/{vel}".encode()]).permutation(len(group))
    train, test = np.sort(order[:int(pushes)]), np.sort(order[int(pushes):])
    built = ev.replay_model(model)
    values = ev.fit(built, replay, train)
    pos, ang = ev.score(built, replay, values, test)
    return {"model": model, "shape": shape, "surface": surface, "vel": int(vel), "params": values,
            "train_pushes": int(pushes), "fit_error": {"pos_mm": pos, "angle_deg": ang, "pushes": int(len(test))}}
