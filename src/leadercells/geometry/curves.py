"""Curves: signed curvature, smoothing, normals and derivatives along a closed loop (L, 2) um.

Loops run counter-clockwise; convex (left) turns have negative curvature (the paper's sign).
"""

from __future__ import annotations

import numpy as np


def _roll(a: np.ndarray, k: int) -> np.ndarray:
    """np.roll(a, k, axis=0) for a closed loop (a copy; cheaper than np.roll on short arrays)."""
    k %= len(a)
    return np.concatenate((a[-k:], a[:-k])) if k else a.copy()


def _norm(u: np.ndarray) -> np.ndarray:
    return np.hypot(u[:, 0], u[:, 1])


def _ratio(num: np.ndarray, den: np.ndarray) -> np.ndarray:
    """num / den where den > 0, else 0."""
    return np.divide(num, den, out=np.zeros_like(num), where=den > 0)


def circle_curvature(loop_xy: np.ndarray, k: int = 1) -> np.ndarray:
    """Signed curvature (1/um) from the circle through (i-k, i, i+k) of a closed loop.

    loop_xy: (L, 2) counter-clockwise. Convex (left) turns are negative: a circle of radius R gives
    -1/R at every vertex; a notch (right turn) is positive. Degenerate triples give 0.
    """
    a = _roll(loop_xy, k)
    c = _roll(loop_xy, -k)
    u, w = loop_xy - a, c - loop_xy
    cross = u[:, 0] * w[:, 1] - u[:, 1] * w[:, 0]
    return _ratio(-2.0 * cross, _norm(u) * _norm(w) * _norm(c - a))


def tangent_curvature(loop_xy: np.ndarray) -> np.ndarray:
    """Signed curvature (1/um) from the turn of the tangent between i-1 and i+1 over the arc.

    The tangent at i is the direction of x_{i+1} - x_{i-1}; H_i = -(angle from t_{i-1} to t_{i+1})
    / (|x_i - x_{i-1}| + |x_{i+1} - x_i|). Sign convention as `circle_curvature`.
    """
    t = _roll(loop_xy, -1) - _roll(loop_xy, 1)
    tp, tn = _roll(t, 1), _roll(t, -1)
    turn = np.arctan2(tp[:, 0] * tn[:, 1] - tp[:, 1] * tn[:, 0], (tp * tn).sum(axis=1))
    seg = _norm(loop_xy - _roll(loop_xy, 1))
    return _ratio(-turn, seg + _roll(seg, -1))


def smooth_circular(values: np.ndarray, width: int) -> np.ndarray:
    """Centred moving average over `width` loop cells (rounded up to odd), wrapping around."""
    if width <= 1 or len(values) < 3:
        return values
    half = min(width // 2, (len(values) - 1) // 2)
    padded = np.concatenate([values[-half:], values, values[:half]])
    csum = np.concatenate([[0.0], np.cumsum(padded)])
    return (csum[2 * half + 1:] - csum[:-2 * half - 1]) / (2 * half + 1)


def outward_normals(loop_xy: np.ndarray) -> np.ndarray:
    """(L, 2) outward unit normals of a counter-clockwise loop from the tangent x_{i+1} - x_{i-1}."""
    t = _roll(loop_xy, -1) - _roll(loop_xy, 1)
    norm = _norm(t)
    norm[norm == 0] = 1.0
    return np.stack([t[:, 1] / norm, -t[:, 0] / norm], axis=1)


def second_derivative_along(values: np.ndarray, loop_xy: np.ndarray) -> np.ndarray:
    """d2(values)/ds2 along a closed loop by non-uniform central differences (s = arc length, um)."""
    hm = _norm(loop_xy - _roll(loop_xy, 1))
    hp = _roll(hm, -1)
    vm, vp = _roll(values, 1), _roll(values, -1)
    return _ratio(2.0 * (hm * vp - (hm + hp) * values + hp * vm), hm * hp * (hm + hp))
