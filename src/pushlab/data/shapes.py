"""The object outlines of the MIT push dataset (`shapes.json`)."""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np

from pushlab.data._errors import corrupt, missing
from pushlab.errors import PushlabError
from pushlab.geometry import Polygon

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


def outline_centroid(outline: np.ndarray) -> np.ndarray:
    """Area centroid (m) of a simple polygon given in either orientation (convex or not)."""
    v, w = outline, np.roll(outline, -1, axis=0)
    cross = v[:, 0] * w[:, 1] - v[:, 1] * w[:, 0]
    if abs(np.sum(cross)) < 1e-15:
        raise PushlabError("outline has no area")
    return np.sum((v + w) * cross[:, None], axis=0) / (3.0 * np.sum(cross))


def shape_polygon(name: str, outline: np.ndarray, quiet: bool = False) -> Polygon:
    """The outline as a convex Polygon (non-convex outlines become their hull, with a warning)."""
    if quiet:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return Polygon(outline, name=name)
    return Polygon(outline, name=name)


def outline_signed_distance(outline: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Signed distance (m) of points (B, 2) to a simple polygon outline (convex or not),
    negative inside (even-odd rule). Object frame, m."""
    a = np.asarray(outline, float)[None]
    b = np.roll(np.asarray(outline, float), -1, axis=0)[None]
    p = np.asarray(points, float)[:, None, :]
    ab = b - a
    t = np.clip(np.sum((p - a) * ab, -1) / np.sum(ab * ab, -1), 0.0, 1.0)
    dist = np.min(np.linalg.norm(p - (a + t[..., None] * ab), axis=-1), axis=1)
    # Even-odd ray casting along +x.
    ay, by = a[..., 1], b[..., 1]
    straddle = (ay > p[..., 1]) != (by > p[..., 1])
    x_cross = a[..., 0] + (p[..., 1] - ay) * ab[..., 0] / np.where(straddle, ab[..., 1], 1.0)
    inside = np.sum(straddle & (x_cross > p[..., 0]), axis=1) % 2 == 1
    return np.where(inside, -dist, dist)
