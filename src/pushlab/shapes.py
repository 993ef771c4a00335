"""Named outlines and shape strings: `parse_shape` (box:WxL, polygon:..., or a name) and the MIT push
dataset's outlines (`shapes.json`)."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from pushlab.errors import PushlabError, corrupt_file, missing_file
from pushlab.geometry import Polygon

SHAPE_FORMS = "box:WxL, polygon:X1,Y1,X2,Y2,... (m, object frame, in order around the outline) or a shape name"
WHAT = "MIT push shapes.json: {'shapes': {name: [[x m, y m], ...]}}"


def read_shapes(path) -> dict[str, np.ndarray]:
    """Outline (N, 2) of each shape in its object frame (m), vertices in order, by name."""
    path = Path(path)
    if not path.is_file():
        raise missing_file(path, WHAT)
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
        raise corrupt_file(path, WHAT, str(exc)) from None
    if not out:
        raise corrupt_file(path, WHAT, "no shapes")
    return out


def default_shapes_file() -> Path:
    """Where the MIT outlines are read from: $PUSHLAB_SHAPES, else `shared/data/mit-push/shapes.json`
    beside the project's checkout (the data stays outside the repository) or, for an installed package,
    beside the current folder."""
    env = os.environ.get("PUSHLAB_SHAPES")
    if env:
        return Path(env)
    package = Path(__file__).resolve().parent
    checkout = package.parents[1] if package.parent.name == "src" else Path.cwd()
    return checkout.parent / "shared" / "data" / "mit-push" / "shapes.json"


def named_shape(name: str, shapes_file=None) -> Polygon:
    """The MIT outline called `name` (rect1-3, tri1-3, ellip1-3, hex, butter) as a Polygon, read from
    `shapes_file` (default `default_shapes_file()`); a PushlabError names the allowed names."""
    path = Path(shapes_file) if shapes_file is not None else default_shapes_file()
    if shapes_file is None and not path.is_file():
        raise PushlabError(f"shape {name!r} is a dataset name, but the dataset's outlines are not at {path}: "
                           f"give --shapes-file PATH or set PUSHLAB_SHAPES (or use {SHAPE_FORMS.split(' or ')[0]})")
    shapes = read_shapes(path)
    if name not in shapes:
        raise PushlabError(f"unknown shape {name!r}: expected {SHAPE_FORMS}; names in {path}: "
                           f"{', '.join(sorted(shapes))}")
    return shape_polygon(name, shapes[name])


def shape_polygon(name: str, outline: np.ndarray) -> Polygon:
    """The outline as a Polygon (its true boundary, convex or not)."""
    return Polygon(outline, name=name)


def parse_shape(text: str, shapes_file=None) -> Polygon:
    """Parse a shape argument: `box:WxL` (m, W along the object's x and L along its y),
    `polygon:X1,Y1,X2,Y2,...` (object frame, m, in order around the outline) or NAME, one of the
    MIT push dataset's outlines (rect1-3, tri1-3, ellip1-3, hex, butter) read from `shapes_file`
    (default: `default_shapes_file()`)."""
    kind, sep, rest = text.partition(":")
    if shapes_file is not None and sep:
        read_shapes(Path(shapes_file))  # a shapes file given is checked even when the shape needs none
    if kind == "box" and sep:
        try:
            width, length = (float(v) for v in rest.lower().split("x"))
        except ValueError:
            raise PushlabError(f"malformed box size {rest!r}: expected WxL in m, for example 0.10x0.15") from None
        return Polygon.box(width, length)
    if kind == "polygon" and sep:
        try:
            values = [float(v) for v in rest.split(",")]
        except ValueError:
            raise PushlabError(f"malformed polygon {rest!r}: expected X1,Y1,X2,Y2,... in m") from None
        if len(values) < 6 or len(values) % 2:
            raise PushlabError(f"malformed polygon {rest!r}: expected an even number (at least 6) of coordinates")
        return Polygon(np.reshape(values, (-1, 2)), name=text)
    if sep:
        raise PushlabError(f"unknown shape {text!r}: expected {SHAPE_FORMS}")
    return named_shape(text, shapes_file)
