"""Table 1 / Fig 1b-c statistics: nearest-sector-neighbour distances and angles of one frame.

Sector neighbours (docs/model.md section 2, the paper's rule): around each cell the plane is cut
into six lab-frame 60-degree sectors [0, 60), [60, 120), ..., [300, 360) degrees (direction from
the cell to the other cell, measured from +x counter-clockwise); the nearest cell of each sector
within ``r_cut`` is a neighbour. The relation is directed. The search is
``leadercells.geometry.sector_neighbours``, the one the simulator uses.

Caveat: cells exactly on a sector boundary (e.g. a perfect lattice whose bonds point at 0, 60, ...
degrees) are assigned by floating-point rounding; real configurations are not affected.
"""

from __future__ import annotations

import numpy as np
from scipy.stats import norm

from .. import geometry


def sector_neighbours(xy: np.ndarray, r_cut: float = 35.0, return_distance: bool = False):
    """Nearest cell in each of the six 60-degree lab-frame sectors of every cell, within ``r_cut`` um.

    ``xy`` (N, 2) um. Returns ``idx`` (N, 6) int64, the neighbour index per sector (-1 for an empty
    sector), and with ``return_distance`` also ``dist`` (N, 6) float64 um (NaN where empty). The
    search is the simulator's own (``leadercells.geometry.sector_neighbours``, base layer).
    """
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    idx = geometry.sector_neighbours(xy, r_cut).astype(np.int64)
    if not return_distance:
        return idx
    has = idx >= 0
    d = xy[np.where(has, idx, 0)] - xy[:, None, :]
    return idx, np.where(has, np.hypot(d[..., 0], d[..., 1]), np.nan)


def neighbour_angles(xy: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """Angles (degrees) between consecutive sector neighbours of the cells whose six sectors are all
    filled: the neighbour directions of a cell sorted by angle, differenced, wrapping round 360, so
    the six angles of each cell sum to 360. ``xy`` (N, 2), ``idx`` (N, 6). Returns (6 F,) for F full
    cells, cell-major."""
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    full = np.flatnonzero((idx >= 0).all(axis=1))
    if full.size == 0:
        return np.empty(0)
    d = xy[idx[full]] - xy[full, None, :]                               # (F, 6, 2)
    theta = np.sort(np.degrees(np.mod(np.arctan2(d[..., 1], d[..., 0]), 2 * np.pi)), axis=1)
    gaps = np.diff(np.concatenate([theta, theta[:, :1] + 360.0], axis=1), axis=1)
    return gaps.ravel()


def neighbour_stats(xy: np.ndarray, r_cut: float = 35.0) -> dict:
    """Table 1 statistics of one frame's positions ``xy`` (N, 2) um.

    Returns a dict:
      distances     (P,) um, every directed (cell, sector-neighbour) distance
      angles        (6 F,) degrees, from ``neighbour_angles`` (cells with all six sectors filled)
      distance_mean, distance_sd   normal fit (scipy.stats.norm.fit: maximum likelihood, sd with
                                   ddof = 0) of ``distances``, um
      angle_mean, angle_sd         the same for ``angles``, degrees (the mean is 60 by construction;
                                   the sd carries the information)
      n_cells, n_full_cells        N and F
    Fits are NaN when there is nothing to fit.
    """
    idx, dist = sector_neighbours(xy, r_cut, return_distance=True)
    distances = dist[idx >= 0]
    angles = neighbour_angles(xy, idx)

    def fit(values):
        return tuple(float(x) for x in norm.fit(values)) if values.size else (float("nan"), float("nan"))

    (dm, ds), (am, asd) = fit(distances), fit(angles)
    return {"distance_mean": dm, "distance_sd": ds, "angle_mean": am, "angle_sd": asd,
            "distances": distances, "angles": angles,
            "n_cells": int(idx.shape[0]), "n_full_cells": int(angles.size // 6)}
