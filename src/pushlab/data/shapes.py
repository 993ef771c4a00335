"""The object outlines of the MIT push dataset (`shapes.json`)."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from pushlab.data._errors import corrupt, missing
from pushlab.errors import PushlabError
from pushlab.geometry import SHAPE_FORMS, Polygon

WHAT = "MIT push shapes.json: {'shapes': {name: [[x m, y m], ...]}}"


def read_shapes(path) -> dict[str, np.ndarray]:
    """Outline (N, 2) of each shape in its object frame (m), vertices in order, by name."""
    path = Path(path)
    if not path.is_file():
        raise missing(path, WHAT)
    try:
        doc = json.loads(path.read_text())
        shapes = doc["shapes"]
        out = {}
        for name, verts in shapes.items():
            arr = np.asarray(verts, dtype=float)
            if arr.ndim != 2 or arr.shape[1] != 2 or len(arr) < 3 or not np.all(np.isfinite(arr)):
                raise ValueError(f"shape {name!r} is not a finite (N >= 3, 2) vertex list")
            out[str(name)] = arr
    except (OSError, UnicodeDecodeError, json.JSONDecodeError, KeyError, TypeError, ValueError,
            AttributeError) as exc:
        raise corrupt(path, WHAT, str(exc)) from None
    if not out:
        raise corrupt(path, WHAT, "no shapes")
    return out


def default_shapes_file() -> Path:
    """Where the MIT outlines are read from: $PUSHLAB_SHAPES, else `../shared/data/mit-push/shapes.json`
    beside the project root (the data stays outside the repository)."""
    env = os.environ.get("PUSHLAB_SHAPES")
    if env:
        return Path(env)
    return Path(__file__).resolve().parents[3].parent / "shared" / "data" / "mit-push" / "shapes.json"


def named_shape(name: str, shapes_file=None) -> Polygon:
    """The MIT outline called `name` (rect1-3, tri1-3, ellip1-3, hex, butter) as a Polygon, read from
    `shapes_file` (default `default_shapes_file()`); a PushlabError names the allowed names."""
    path = Path(shapes_file) if shapes_file is not None else default_shapes_file()
    shapes = read_shapes(path)
    if name not in shapes:
        raise PushlabError(f"unknown shape {name!r}: expected {SHAPE_FORMS}; names in {path}: "
                           f"{', '.join(sorted(shapes))}")
    return shape_polygon(name, shapes[name])


def shape_polygon(name: str, outline: np.ndarray) -> Polygon:
    """The outline as a Polygon (its true boundary, convex or not)."""
    return Polygon(outline, name=name)
