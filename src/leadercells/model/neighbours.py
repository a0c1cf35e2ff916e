"""Neighbours of each cell (MODEL.md section 2): six lab-frame sectors within r_cut, or Delaunay.

A `NeighbourList` keeps the candidate pairs within r_cut + neighbour_skin and reuses them until
some cell has moved more than half the skin since they were built (a Verlet list); the sector
choice itself is redone every step from current positions.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..geometry import candidate_pairs, delaunay_edges, padded_lists, sector_neighbours
from ..params import Params


@dataclass
class NeighbourList:
    """Cached candidate pairs (P, 2) and the positions (N, 2) they were built at."""

    pairs: np.ndarray
    x_built: np.ndarray
    rebuilds: int = 0


def symmetrise(nb: np.ndarray) -> np.ndarray:
    """Union of i -> j and j -> i of a padded neighbour array."""
    n = nb.shape[0]
    i = np.repeat(np.arange(n), nb.shape[1])
    j = nb.ravel()
    ok = j >= 0
    i, j = i[ok], j[ok]
    key = np.unique(np.concatenate([i * n + j, j * n + i]))
    return padded_lists(key // n, key % n, n)


def find_neighbours(x: np.ndarray, p: Params, cache: NeighbourList | None = None):
    """(N, K) neighbour indices padded with -1, and the (possibly rebuilt) cache.

    Pass cache=None to build from scratch. The cache must be dropped (None) when cells are added
    or removed; division appends cells, so the simulator rebuilds after any division.
    """
    n = len(x)
    if p.neighbours == "delaunay":
        if n < 3:
            return np.full((n, 1), -1, dtype=np.intp), None
        e, _ = delaunay_edges(x)
        r = np.hypot(*(x[e[:, 0]] - x[e[:, 1]]).T)
        e = e[r < p.r_cut]
        nb = padded_lists(np.concatenate([e[:, 0], e[:, 1]]),
                          np.concatenate([e[:, 1], e[:, 0]]), n)
        return nb, None
    skin = p.neighbour_skin
    if (cache is None or len(cache.x_built) != n or skin <= 0 or
            np.max(np.abs(x - cache.x_built).sum(axis=1), initial=0.0) > 0.5 * skin):
        rebuilds = 0 if cache is None else cache.rebuilds
        cache = NeighbourList(candidate_pairs(x, p.r_cut + skin), x.copy(), rebuilds + 1)
    nb = sector_neighbours(x, p.r_cut, cache.pairs)
    if p.symmetric:
        nb = symmetrise(nb)
    return nb, cache


def extend_for_division(cache: NeighbourList | None, mothers: np.ndarray,
                        n_before: int) -> NeighbourList | None:
    """Keep a Verlet list valid after `division.divide` appended daughters n_before, ...

    Daughter B (index n_before + k) of mother m inherits m's candidate pairs (and B-B' where two
    mothers were paired) and m's build position (so its offset counts against the skin), plus the
    pair (m, B).
    """
    if cache is None or len(mothers) == 0:
        return cache
    new = n_before + np.arange(len(mothers))
    to_new = np.full(n_before, -1, dtype=np.intp)
    to_new[mothers] = new
    pr = cache.pairs
    add = []
    for col in (0, 1):
        hit = to_new[pr[:, col]] >= 0
        dup = pr[hit].copy()
        dup[:, col] = to_new[dup[:, col]]
        add.append(dup)
    both = (to_new[pr[:, 0]] >= 0) & (to_new[pr[:, 1]] >= 0)
    add.append(to_new[pr[both]])
    add.append(np.stack([mothers, new], axis=1))
    pairs = np.concatenate([pr] + add)
    x_built = np.concatenate([cache.x_built, cache.x_built[mothers]])
    return NeighbourList(pairs, x_built, cache.rebuilds)
