"""Polygons: signed area, distance of points to a closed polyline, point in polygon (um)."""

from __future__ import annotations

import numpy as np


def polygon_area(loop_xy: np.ndarray) -> float:
    """Signed shoelace area (um^2) of a closed polygon (L, 2); positive when counter-clockwise."""
    if len(loop_xy) < 3:
        return 0.0
    x, y = loop_xy[:, 0], loop_xy[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


_CHUNK = 2_000_000  # max (points x segments) elements held at once by the vectorised helpers


def _segments(loop_xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    a = np.asarray(loop_xy, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] != 2 or a.shape[0] == 0:
        raise ValueError(f"loop_xy must have shape (L, 2) with L >= 1, got {a.shape}")
    return a, np.roll(a, -1, axis=0)


def distance_to_polyline(points: np.ndarray, loop_xy: np.ndarray) -> np.ndarray:
    """Distance (um) from each of the M ``points`` (M, 2) to the closed polyline ``loop_xy`` (L, 2).

    Exact point-to-segment distances over the L segments (last vertex joined to the first), minimum
    over segments; computed in chunks of points so M x L never exceeds a few million elements.
    Returns (M,) float64.
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    a, b = _segments(loop_xy)
    ab = b - a
    len2 = np.einsum("ij,ij->i", ab, ab)
    safe = np.where(len2 > 0, len2, 1.0)  # zero-length segment: distance to its end point
    out = np.empty(pts.shape[0])
    step = max(1, _CHUNK // a.shape[0])
    for s in range(0, pts.shape[0], step):
        ap = pts[s:s + step, None, :] - a[None, :, :]                  # (m, L, 2)
        u = np.clip(np.einsum("mlk,lk->ml", ap, ab) / safe, 0.0, 1.0)  # projection parameter
        u[:, len2 == 0] = 0.0
        d = ap - u[..., None] * ab[None, :, :]
        out[s:s + step] = np.sqrt(np.einsum("mlk,mlk->ml", d, d).min(axis=1))
    return out


def points_in_polygon(points: np.ndarray, loop_xy: np.ndarray) -> np.ndarray:
    """Even-odd (ray-crossing) inside test of ``points`` (M, 2) against ``loop_xy`` (L, 2).

    Returns (M,) bool. Points exactly on an edge may fall either way (harmless for ``band_mask``,
    which excludes points closer than ``inner`` > 0 to the edge)."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    a, b = _segments(loop_xy)
    out = np.zeros(pts.shape[0], dtype=bool)
    if a.shape[0] < 3:
        return out
    dy = b[:, 1] - a[:, 1]
    safe = np.where(dy != 0, dy, 1.0)
    step = max(1, _CHUNK // a.shape[0])
    for s in range(0, pts.shape[0], step):
        px, py = pts[s:s + step, 0:1], pts[s:s + step, 1:2]             # (m, 1)
        straddle = (a[:, 1] > py) != (b[:, 1] > py)                     # (m, L); dy != 0 here
        x_cross = a[:, 0] + (py - a[:, 1]) * (b[:, 0] - a[:, 0]) / safe
        out[s:s + step] = (straddle & (px < x_cross)).sum(axis=1) % 2 == 1
    return out
