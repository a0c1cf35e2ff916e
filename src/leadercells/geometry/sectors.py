"""Sector neighbours: the nearest cell in each of six 60-degree sectors around every cell.

A sector is a half-open cone of directions: sector k of cell i holds the directions at angles
[60 k, 60 k + 60) degrees from i's frame (the lab x axis, or a per-cell start angle). Which
sector a direction falls in is decided by three comparisons with tan 60 = sqrt 3 in the
cell's frame (`sector_index`), not by an arctangent: the same sectors as floor(atan2 3 / pi)
except for directions within rounding (about 1e-16 rad) of a sector edge, and about ten times
cheaper. Positions in um, angles in radians.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

N_SECTORS = 6
_SQRT3 = np.sqrt(3.0)
# sector of the opposite direction: k -> k + 3 (mod 6)
OPPOSITE = np.array([3, 4, 5, 0, 1, 2], dtype=np.int8)


def candidate_pairs(xy: np.ndarray, radius: float) -> np.ndarray:
    """(P, 2) int array of unordered pairs i < j closer than `radius` (um)."""
    if len(xy) < 2:
        return np.empty((0, 2), dtype=np.intp)
    return cKDTree(xy).query_pairs(radius, output_type="ndarray")


def sector_index(u: np.ndarray, w: np.ndarray) -> np.ndarray:
    """(P,) int8 sector 0..5 of the directions (u, w) (components in the cell's frame).

    Sector k is [60 k, 60 k + 60) degrees. Three comparisons place a direction: below the u
    axis (w < 0), and on which side of the lines at 60 and 120 degrees (w = sqrt3 u and
    w = -sqrt3 u); upper half: k = 1 - [w < sqrt3 u] + [w < -sqrt3 u], lower half: 3 more and the
    two brackets swapped. A zero vector falls in sector 0.
    """
    t = u * _SQRT3
    lower = (w < 0).view(np.int8)
    k = (w >= t).view(np.int8)                   # 1 - [w < sqrt3 u]
    np.negative(t, out=t)
    k -= (w >= t).view(np.int8)                  # - (1 - [w < -sqrt3 u])
    flip = lower * np.int8(-2)
    flip += 1                                    # +1 upper, -1 lower
    k *= flip
    k += 1
    k += 3 * lower
    return k


def frame_vectors(frame: np.ndarray | None) -> tuple[np.ndarray, np.ndarray] | None:
    """(cos, sin) of per-cell sector start angles (N,) radians, or None for the lab axes."""
    if frame is None:
        return None
    return np.cos(frame), np.sin(frame)


def sector_neighbours(xy: np.ndarray, r_cut: float, pairs: np.ndarray | None = None,
                      frame: np.ndarray | None = None, frame_cs=None) -> np.ndarray:
    """Nearest cell in each 60-degree sector within `r_cut`, sectors lab-fixed or per cell.

    The (N, 6) array of `sector_search`, which documents the arguments.
    """
    if pairs is None:
        pairs = candidate_pairs(xy, r_cut)
    return sector_search(xy, r_cut, pairs, frame, frame_cs)[0]


def sector_search(xy: np.ndarray, r_cut: float, pairs: np.ndarray, frame: np.ndarray | None = None,
                  frame_cs=None) -> tuple[np.ndarray, np.ndarray]:
    """Nearest cell in each 60-degree sector within `r_cut`, and the candidate pair it came from.

    xy: (N, 2) um. pairs: (P, 2) candidate pairs i != j (a superset of the pairs within
    r_cut, e.g. a Verlet list). frame: optional (N,) angle (radians) at which each cell's first
    sector starts; None = 0 for every cell (the lab axes). frame_cs: optional (cos, sin) of frame
    (N,) each, when the caller has them (`frame_vectors`). Returns (N, 6) int array, column s =
    the nearest cell whose direction from i lies in sector s (`sector_index`), -1 where the
    sector holds no cell within r_cut (exact distance ties: the later pair in `pairs` wins), and
    (N * 6,) the index into `pairs` of each slot's winner (-1 for an empty sector).
    """
    n = len(xy)
    if len(pairs) == 0:
        return (np.full((n, N_SECTORS), -1, dtype=np.intp),
                np.full(n * N_SECTORS, -1, dtype=np.intp))
    px = np.ascontiguousarray(xy[:, 0])
    py = np.ascontiguousarray(xy[:, 1])
    if frame_cs is None:
        frame_cs = frame_vectors(frame)
    first, second = pairs[:, 0], pairs[:, 1]
    m = len(pairs)
    key_ab = np.empty(m, dtype=np.intp)              # slot (a, sector of b seen from a)
    key_ba = np.empty(m, dtype=np.intp)              # slot (b, sector of a seen from b)
    r2 = np.empty(m)
    # start every slot at the largest double below r_cut^2: a candidate at or beyond r_cut can
    # then never equal its slot's minimum, and one just inside still wins an otherwise empty slot
    best = np.full(n * N_SECTORS, np.nextafter(r_cut * r_cut, 0.0))
    for lo in range(0, m, _CHUNK):                   # chunks whose temporaries stay in cache
        hi = min(lo + _CHUNK, m)
        _slots(px, py, first[lo:hi], second[lo:hi], frame_cs, key_ab[lo:hi], key_ba[lo:hi],
               r2[lo:hi])
        np.minimum.at(best, key_ab[lo:hi], r2[lo:hi])
        np.minimum.at(best, key_ba[lo:hi], r2[lo:hi])
    out = np.full(n * N_SECTORS, -1, dtype=np.intp)
    slot_pair = np.full(n * N_SECTORS, -1, dtype=np.intp)
    win = np.flatnonzero(r2 == np.take(best, key_ab, mode="clip"))
    out[key_ab[win]] = second[win]
    slot_pair[key_ab[win]] = win
    win = np.flatnonzero(r2 == np.take(best, key_ba, mode="clip"))
    out[key_ba[win]] = first[win]
    slot_pair[key_ba[win]] = win
    return out.reshape(n, N_SECTORS), slot_pair


_CHUNK = 32768  # pairs per pass of the sector search: its temporaries then fit in the L2 cache


def _slots(px, py, a, b, frame_cs, key_ab, key_ba, r2):
    """Fill key_ab, key_ba (the sector slots 6 i + s each pair falls in, seen from a and from
    b) and r2 (squared distances, um^2) for the pairs (a, b) of one chunk."""
    # gathers with mode="clip" skip the bounds check (every index here is valid): twice as fast
    dx = np.take(px, b, mode="clip")
    dx -= np.take(px, a, mode="clip")               # from a to b; b sees a at the opposite
    dy = np.take(py, b, mode="clip")
    dy -= np.take(py, a, mode="clip")
    np.multiply(dx, dx, out=r2)
    r2 += dy * dy
    if frame_cs is None:
        s_ab = sector_index(dx, dy)
        s_ba = np.take(OPPOSITE, s_ab)
    else:
        c, s = frame_cs
        s_ab = sector_index(*rotate(dx, dy, np.take(c, a, mode="clip"), np.take(s, a, mode="clip")))
        s_ba = np.take(OPPOSITE, sector_index(*rotate(dx, dy, np.take(c, b, mode="clip"),
                                                         np.take(s, b, mode="clip"))))
    np.multiply(a, N_SECTORS, out=key_ab)
    key_ab += s_ab
    np.multiply(b, N_SECTORS, out=key_ba)
    key_ba += s_ba


def rotate(dx, dy, c, s):
    """Components (u, w) of (dx, dy) in a frame at angle phi (c = cos phi, s = sin phi):
    u = dx c + dy s, w = dy c - dx s. c and s are gathered per pair and overwritten."""
    u = dx * c
    w = dy * c
    np.multiply(dy, s, out=c)
    u += c
    np.multiply(dx, s, out=c)
    w -= c
    return u, w


def padded_lists(i: np.ndarray, j: np.ndarray, n: int) -> np.ndarray:
    """Directed pairs i -> j as an (n, K) array of j per row, padded with -1 (pair order kept
    within a row)."""
    if len(i) == 0:
        return np.full((n, 1), -1, dtype=np.intp)
    order = np.argsort(i, kind="stable")
    return sorted_padded(i[order], j[order], n)


def sorted_padded(i: np.ndarray, j: np.ndarray, n: int) -> np.ndarray:
    """`padded_lists` for pairs already sorted by i (non-decreasing): no sort needed."""
    if len(i) == 0:
        return np.full((n, 1), -1, dtype=np.intp)
    counts = np.bincount(i, minlength=n)
    start = np.cumsum(counts)
    start -= counts
    col = np.arange(len(i))
    col -= start[i]
    out = np.full((n, max(int(counts.max()), 1)), -1, dtype=np.intp)
    out[i, col] = j
    return out
