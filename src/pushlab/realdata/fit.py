"""Fitting one object's model parameters to its real pushes (`pushlab fit`): the fitted-object document
that `pushlab.models.fitted` reads."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pushlab.errors import PushlabError

DEFAULT_TRAIN_PUSHES = 100  # the learning curve flattens by 100 pushes (README)


def fit_object(data_dir, shape: str, model: str = "limit-surface", pushes: int = DEFAULT_TRAIN_PUSHES,
               surface: str | None = None, vel: int = 10, seed: int = 0) -> dict:
    """Fit `model` to `pushes` pushes of one (surface, shape, speed) group of the MIT push data in
    `data_dir` (a seeded choice); returns the fitted-object document (see the module docstring),
    fit_error measured on the group's other pushes. surface None: the only one in the data."""
    from pushlab.realdata import evaluate as ev
    from pushlab.realdata.eval_files import load_eval_dir
    from pushlab.shapes import read_shapes

    fittable = list(ev.PARAMETER_MODELS)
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
