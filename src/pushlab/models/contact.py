"""Batched contact geometry between a disc tip and a simple polygon (convex or not), in the object frame.

The tip is a disc of radius r: it touches the polygon when its centre is at
distance r from the boundary, i.e. on the boundary offset by r (edges moved out
by r, joined by arcs of radius r around the vertices).
"""

from __future__ import annotations

import numpy as np
import shapely


def _cross(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def edge_normals(vertices: np.ndarray) -> np.ndarray:
    """Outward unit normals (V, 2) of a counter-clockwise polygon's edges."""
    e = np.roll(vertices, -1, axis=0) - vertices
    n = np.stack([e[:, 1], -e[:, 0]], axis=1)
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def nearest_boundary(vertices: np.ndarray, points: np.ndarray):
    """Nearest boundary point of a simple polygon (convex or not) to each point, object frame (m).

    vertices: (V, 2) counter-clockwise; points: (B, 2).
    Returns closest (B, 2), signed distance (B,) (negative inside), outward unit
    normal (B, 2) at the contact (along point - closest in a vertex region, the
    edge normal on an edge's interior or inside), and the edge index (B,).
    """
    a = vertices[None, :, :]
    ab = (np.roll(vertices, -1, axis=0) - vertices)[None, :, :]
    rel = points[:, None, :] - a
    t = np.clip(np.sum(rel * ab, -1) / np.sum(ab * ab, -1), 0.0, 1.0)
    near = a + t[..., None] * ab
    dist_all = np.linalg.norm(points[:, None, :] - near, axis=-1)
    edge = np.argmin(dist_all, axis=1)
    rows = np.arange(len(points))
    closest = near[rows, edge]
    dist = dist_all[rows, edge]
    normals = edge_normals(vertices)
    inside = shapely.contains_xy(shapely.Polygon(vertices), points[:, 0], points[:, 1])
    t_edge = t[rows, edge]
    on_interior = inside | ((t_edge > 0.0) & (t_edge < 1.0)) | (dist <= 1e-12)
    safe = np.where(dist > 1e-12, dist, 1.0)
    normal = np.where(on_interior[:, None], normals[edge], (points - closest) / safe[:, None])
    return closest, np.where(inside, -dist, dist), normal, edge


def first_contact_distance(vertices: np.ndarray, starts: np.ndarray, dirs: np.ndarray, max_dist: np.ndarray,
                           radius: float) -> np.ndarray:
    """How far (m) each tip centre travels along its unit direction before the disc touches the polygon
    (the first offset edge or vertex arc it meets: also right for a non-convex outline).

    vertices: (V, 2); starts, dirs: (B, 2) object frame, dirs unit; max_dist: (B,).
    0 where the disc already touches at the start; inf where it does not touch
    within max_dist.
    """
    normals = edge_normals(vertices)
    a = vertices[None] + radius * normals[None]  # offset edges (B, V, 2) by broadcasting
    ab = (np.roll(vertices, -1, axis=0) - vertices)[None]
    s, d = starts[:, None, :], dirs[:, None, :]
    best = np.full(len(starts), np.inf)

    # Offset edges, met from outside (moving against the outward normal).
    dn = np.sum(d * normals[None], -1)
    approaching = dn < -1e-15
    t = np.sum((a - s) * normals[None], -1) / np.where(approaching, dn, -1.0)
    hit = s + t[..., None] * d
    u = np.sum((hit - a) * ab, -1) / np.sum(ab * ab, -1)
    ok = approaching & (t >= 0.0) & (u >= 0.0) & (u <= 1.0)
    best = np.minimum(best, np.min(np.where(ok, t, np.inf), axis=1))

    # Arcs around the vertices: first root of |s + t d - v|^2 = r^2.
    rel = s - vertices[None]
    b = np.sum(rel * d, -1)
    c = np.sum(rel * rel, -1) - radius**2
    disc = b * b - c
    root = -b - np.sqrt(np.maximum(disc, 0.0))
    ok = (disc >= 0.0) & (root >= 0.0)
    best = np.minimum(best, np.min(np.where(ok, root, np.inf), axis=1))

    _, sdist, _, _ = nearest_boundary(vertices, starts)
    best = np.where(sdist <= radius + 1e-12, 0.0, best)
    return np.where(best <= max_dist, best, np.inf)
