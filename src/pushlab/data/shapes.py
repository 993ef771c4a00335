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


class TrueOutline:
    """An outline as the compiled kernels take it, convex or not (a `Polygon` keeps only the hull).

    vertices: (V, 2) counter-clockwise, consecutive repeats dropped (object frame, m). The kernels'
    boundary queries (nearest edge, first touch of the tip disc) hold for any simple polygon while the
    tip stays outside it; the contact is a single point, so a concavity narrower than the tip is not
    modelled.
    """

    def __init__(self, outline: np.ndarray, name: str = "outline"):
        v = np.asarray(outline, float)
        keep = np.any(np.abs(v - np.roll(v, 1, axis=0)) > 1e-12, axis=1)
        v = v[keep]
        area2 = float(np.sum(v[:, 0] * np.roll(v[:, 1], -1) - v[:, 1] * np.roll(v[:, 0], -1)))
        if len(v) < 3 or abs(area2) < 1e-15:
            raise PushlabError(f"outline {name!r} has no area")
        self.vertices = np.ascontiguousarray(v if area2 > 0 else v[::-1])
        self.name = name

    def max_radius(self, about=(0.0, 0.0)) -> float:
        """Largest distance (m) from `about` (object frame) to a vertex."""
        return float(np.max(np.linalg.norm(self.vertices - np.asarray(about, float), axis=1)))


def move_out_of_outline(outline: np.ndarray, points: np.ndarray, clearance: float) -> np.ndarray:
    """Points (B, 2) closer than `clearance` (m) to a simple outline (or inside it) moved to `clearance`
    from its nearest boundary point, away from the outline; the others as given. Object frame, m."""
    pts = np.array(points, float)
    for _ in range(3):  # in a concavity one move can bring a point close to another part of the outline
        sd = outline_signed_distance(outline, pts)
        near = sd < clearance - 1e-9
        if not np.any(near):
            break
        a = np.asarray(outline, float)[None]
        ab = np.roll(np.asarray(outline, float), -1, axis=0)[None] - a
        p = pts[near][:, None, :]
        t = np.clip(np.sum((p - a) * ab, -1) / np.sum(ab * ab, -1), 0.0, 1.0)
        foot = a + t[..., None] * ab
        k = np.argmin(np.linalg.norm(p - foot, axis=-1), axis=1)
        q = foot[np.arange(len(k)), k]
        away = pts[near] - q
        d = np.linalg.norm(away, axis=1, keepdims=True)
        edge = ab[0, k]
        normal = np.stack([edge[:, 1], -edge[:, 0]], 1)  # outward for a counter-clockwise outline
        normal *= np.sign(signed_area(outline)) / np.linalg.norm(normal, axis=1, keepdims=True)
        inside = (sd[near] < 0)[:, None]
        direction = np.where(d > 1e-9, np.where(inside, -away, away) / np.maximum(d, 1e-300), normal)
        pts[near] = q + (clearance + 1e-7) * direction
    return pts


def signed_area(outline: np.ndarray) -> float:
    """Signed area (m^2) of a simple polygon: positive when counter-clockwise."""
    v, w = outline, np.roll(outline, -1, axis=0)
    return 0.5 * float(np.sum(v[:, 0] * w[:, 1] - v[:, 1] * w[:, 0]))
