"""Neighbours of each cell (docs/model.md section 2): the nearest cell in each of six 60-degree sectors within r_cut, or
Delaunay. The sectors start at the lab x axis, at the cell's velocity, or at a fixed random angle
per cell (`sector_frame`; `sector_frame_angles`).

A `NeighbourList` keeps the candidate pairs within r_cut + neighbour_skin and reuses them until
some cell has moved more than half the skin since they were built (a Verlet list); the sector
choice itself is redone every step from current positions.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial import cKDTree

from ..config.params import Params
from ..geometry import delaunay_edges, frame_vectors, padded_lists, sector_search, sorted_padded


@dataclass(frozen=True)
class Neighbourhood:
    """The neighbour relation of one step as a list of pairs, prepared once for every force.

    i, j: (M,) cell indices, each pair meaning j is a neighbour of i. symmetric: the pairs are
    the relation's undirected edges, each listed once (i < j, sorted), and i is a neighbour of
    j as well: a pair term is computed once and acts on both cells (Newton's third law for
    Eq 2, both ends' sums for the alignment). count: (N,) neighbours N_i of each cell.
    """

    i: np.ndarray
    j: np.ndarray
    count: np.ndarray
    symmetric: bool = False

    @property
    def n(self) -> int:
        return len(self.count)

    @classmethod
    def from_edges(cls, i: np.ndarray, j: np.ndarray, n: int) -> Neighbourhood:
        """A symmetric relation from its undirected edges i < j (E,) among n cells."""
        count = np.bincount(i, minlength=n)
        count += np.bincount(j, minlength=n)
        return cls(i, j, count, True)

    @classmethod
    def from_padded(cls, neighbours: np.ndarray) -> Neighbourhood:
        """A directed relation from an (N, K) array of neighbour indices padded with -1 (row by
        row, in column order)."""
        n, k = neighbours.shape
        flat = neighbours.ravel()
        ok = flat >= 0
        i = np.repeat(np.arange(n), k)[ok]
        return cls(i, flat[ok], np.bincount(i, minlength=n))

    def sum_over(self, term_i: np.ndarray, term_j: np.ndarray | None = None) -> np.ndarray:
        """(N,) per-cell sums of pair terms (M,): cell i gets term_i of each of its pairs; in a
        symmetric relation cell j gets term_j as well (None: -term_i, an antisymmetric term)."""
        if len(self.i) == 0:                     # (bincount of nothing is an int array)
            return np.zeros(self.n)
        out = np.bincount(self.i, term_i, self.n)
        if self.symmetric:
            if term_j is None:
                out -= np.bincount(self.j, term_i, self.n)
            else:
                out += np.bincount(self.j, term_j, self.n)
        return out


@dataclass
class NeighbourList:
    """Cached candidate pairs and the positions (N, 2) they were built at (a Verlet list).

    The sector search runs in the order of the k-d tree's leaves (`order` (N,): position k of
    that order holds cell order[k]; `rank` is its inverse), where cells close in space are close
    in memory: at 10^5 cells that makes the search about three times faster and changes no
    result. The pairs are kept in that order's numbering, in the first `size` rows of a
    column-contiguous buffer (capacity, 2) with room to grow, so a division appends its
    daughters' pairs without copying the list; `local_pairs` is that (P, 2) view and `pairs`
    the same pairs as cell indices. `tree` holds the positions of the last rebuild; `stale`
    (S,) lists the cells it misses or holds at an outdated place (daughters and mothers of
    divisions since then). Cells appended since the rebuild keep their own index in `order`.
    """

    buffer: np.ndarray
    size: int
    x_built: np.ndarray
    order: np.ndarray
    rank: np.ndarray
    rebuilds: int = 0
    tree: object = None
    stale: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=np.intp))
    built_size: int = 0

    @property
    def local_pairs(self) -> np.ndarray:
        """(P, 2) candidate pairs numbered in `order`."""
        return self.buffer[:self.size]

    @property
    def pairs(self) -> np.ndarray:
        """(P, 2) candidate pairs as cell indices."""
        return self.order[self.local_pairs]

    @classmethod
    def build(cls, x: np.ndarray, radius: float, rebuilds: int) -> NeighbourList:
        """A fresh list of every pair closer than `radius` (um) at positions x (N, 2)."""
        n = len(x)
        tree = cKDTree(x)
        order = tree.indices.astype(np.intp)
        rank = np.empty(n, dtype=np.intp)
        rank[order] = np.arange(n)
        pairs = tree.query_pairs(radius, output_type="ndarray") if n > 1 else \
            np.empty((0, 2), dtype=np.intp)
        buffer = np.empty((len(pairs) + len(pairs) // 8 + 64, 2), dtype=np.intp, order="F")
        np.take(rank, pairs, out=buffer[:len(pairs)], mode="clip")
        return cls(buffer, len(pairs), x.copy(), order, rank, rebuilds, tree,
                   built_size=len(pairs))

    def append(self, more: np.ndarray, x_built: np.ndarray, stale: np.ndarray) -> NeighbourList:
        """The list with pairs `more` (M, 2) of cell indices added, at build positions x_built
        (N', 2) and stale cells `stale`; this list's buffer is reused (and so shared) when it
        has room. Cells beyond the list's `order` are appended to it as themselves."""
        order, rank = self.order, self.rank
        if len(x_built) > len(order):
            tail = np.arange(len(order), len(x_built))
            order, rank = np.concatenate([order, tail]), np.concatenate([rank, tail])
        need = self.size + len(more)
        buffer = self.buffer
        if need > len(buffer):
            buffer = np.empty((2 * need, 2), dtype=np.intp, order="F")
            buffer[:self.size] = self.local_pairs
        buffer[self.size:need] = rank[more]
        return NeighbourList(buffer, need, x_built, order, rank, self.rebuilds, self.tree, stale,
                             self.built_size)


def symmetrise(nb: np.ndarray) -> np.ndarray:
    """Union of i -> j and j -> i of a padded neighbour array, each row sorted by j.

    The keys i n + j of both directions are sorted once and duplicates (mutual pairs) dropped;
    the sorted keys are already grouped by row, so the padded layout needs no second sort.
    """
    n, k = nb.shape
    flat = nb.ravel()
    ok = flat >= 0
    j = flat[ok]
    i = np.repeat(np.arange(n), k)[ok]
    key = np.concatenate([i * n + j, j * n + i])
    if len(key) == 0:
        return np.full((n, 1), -1, dtype=np.intp)
    key = _sorted_unique(key)
    rows = key // n
    return sorted_padded(rows, key - rows * n, n)


def sector_frame_angles(p: Params, v: np.ndarray, sector_angle: np.ndarray | None):
    """(N,) angle (radians) where each cell's first sector starts, or None for the lab axes.

    sector_frame lab: None; velocity: the direction of v (N, 2) um/h (0 for a cell at rest);
    random: `sector_angle` (N,), the angles drawn at birth (State.sector_angle).
    """
    if p.sector_frame == "lab":
        return None
    if p.sector_frame == "velocity":
        return np.arctan2(v[:, 1], v[:, 0])
    if sector_angle is None or len(sector_angle) != len(v):
        raise ValueError("sector_frame random: every cell needs its sector angle "
                         f"(State.sector_angle), got {None if sector_angle is None else len(sector_angle)} "
                         f"for {len(v)} cells")
    return sector_angle


def sector_frame_vectors(p: Params, v: np.ndarray, sector_angle: np.ndarray | None):
    """(cos, sin) (N,) each of where each cell's first sector starts, or None for the lab axes.

    `sector_frame_angles` as unit vectors, the form the sector search uses: velocity frames
    take v / |v| directly ((1, 0) for a cell at rest), random frames the cosine and sine of
    their angles.
    """
    if p.sector_frame == "velocity":
        speed = np.hypot(v[:, 0], v[:, 1])
        moving = speed > 0
        safe = np.where(moving, speed, 1.0)
        return np.where(moving, v[:, 0] / safe, 1.0), v[:, 1] / safe
    return frame_vectors(sector_frame_angles(p, v, sector_angle))


def find_neighbours(x: np.ndarray, p: Params, cache: NeighbourList | None = None,
                    frame: np.ndarray | None = None):
    """(N, K) neighbour indices padded with -1, and the (possibly rebuilt) cache.

    The relation of `neighbour_search` as a padded array (symmetric relations with each row
    sorted); frame: (N,) sector start angles (radians, `sector_frame_angles`) or None for the
    lab axes.
    """
    nh, cache, sectors = neighbour_search(x, p, cache, frame_vectors(frame))
    if sectors is None:
        return (padded_lists(np.concatenate([nh.i, nh.j]), np.concatenate([nh.j, nh.i]), len(x)),
                cache)
    return (symmetrise(sectors) if p.symmetric else sectors), cache


def neighbour_search(x: np.ndarray, p: Params, cache: NeighbourList | None = None,
                     frame_cs: tuple[np.ndarray, np.ndarray] | None = None):
    """The neighbours of every cell: (`Neighbourhood`, cache, sectors).

    sectors: the (N, 6) nearest cell per sector (directed, -1 = empty sector) under
    `neighbours: sectors`, None under delaunay. The Neighbourhood is the sector relation itself
    (directed), or under `symmetric` the union of i -> j and j -> i as undirected edges, or the
    Delaunay edges shorter than r_cut. frame_cs: (cos, sin) of each cell's sector start angle
    (`sector_frame_vectors`), None for the lab axes. Pass cache=None to build from scratch.
    After a division the simulator keeps the cache valid with `extend_for_division` (no
    rebuild); a cache built for another number of cells, or one whose cells moved more than
    half the skin since its build, is rebuilt here.
    """
    n = len(x)
    if p.neighbours == "delaunay":
        if n < 3:
            e = np.empty((0, 2), dtype=np.intp)
        else:
            e, _ = delaunay_edges(x)
            r = np.hypot(*(x[e[:, 0]] - x[e[:, 1]]).T)
            e = e[r < p.r_cut]
        return Neighbourhood.from_edges(e[:, 0], e[:, 1], n), None, None
    cache = _verlet(x, p, cache)
    order = cache.order
    local_cs = None if frame_cs is None else (frame_cs[0][order], frame_cs[1][order])
    local, slot_pair = sector_search(x[order], p.r_cut, cache.local_pairs, frame_cs=local_cs)
    # back to cell indices: slot (k, s) of the search is slot (order[k], s) of the cells
    sectors = np.empty_like(local)
    sectors[order] = np.where(local >= 0, order[local], -1)
    if not p.symmetric:
        return Neighbourhood.from_padded(sectors), cache, sectors
    return union_edges(cache.local_pairs, slot_pair, n, order), cache, sectors


#: Re-query the cells that moved more than skin/2 instead of rebuilding the whole list while the
#: cells re-queried since the rebuild are at most this share of all cells (and the pairs added
#: at most half the list): at 10^5 cells the border cells move fast and the rest slowly.
REQUERY_SHARE = 0.05


def _verlet(x: np.ndarray, p: Params, cache: NeighbourList | None) -> NeighbourList:
    """A Verlet list valid at positions x: the cache as it is, with its fast movers re-queried
    (`requery`), or rebuilt."""
    n, skin = len(x), p.neighbour_skin
    rebuilds = 0 if cache is None else cache.rebuilds
    if cache is None or len(cache.x_built) != n or skin <= 0:
        return NeighbourList.build(x, p.r_cut + skin, rebuilds + 1)
    d = x - cache.x_built
    drift2 = d[:, 0] ** 2
    drift2 += d[:, 1] ** 2
    limit = 0.25 * skin * skin                      # moved more than skin/2 (or NaN: rebuild)
    if np.max(drift2, initial=0.0) <= limit:
        return cache
    moved = np.flatnonzero(~(drift2 <= limit))
    if (len(moved) + len(cache.stale) > REQUERY_SHARE * n or cache.size > 1.5 * cache.built_size
            or not np.isfinite(drift2[moved]).all()):
        return NeighbourList.build(x, p.r_cut + skin, rebuilds + 1)
    return requery(cache, x, moved, p.r_cut + skin)


def union_edges(pairs: np.ndarray, slot_pair: np.ndarray, n: int,
                order: np.ndarray | None = None) -> Neighbourhood:
    """The symmetric union of the sector relation as undirected edges, sorted, each once.

    pairs: (P, 2) the candidate pairs; slot_pair: (N * 6,) the pair that won each sector slot
    (-1 for none; `geometry.sector_search`), in any numbering of the slots; order: (N,) the cell
    each number in `pairs` stands for (`NeighbourList.order`), None if they are cell indices. A
    pair that won a slot of either of its cells is an edge. The edges are sorted by (i, j): their order, and so the order of every force sum,
    depends on the relation alone, not on the candidate list (which may hold a pair twice
    after divisions, or in either orientation).
    """
    won = slot_pair[slot_pair >= 0]
    if len(won) == 0:
        e = np.empty(0, dtype=np.intp)
        return Neighbourhood.from_edges(e, e, n)
    a = np.take(pairs[:, 0], won, mode="clip")
    b = np.take(pairs[:, 1], won, mode="clip")
    if order is not None:
        a = np.take(order, a, mode="clip")
        b = np.take(order, b, mode="clip")
    lo = np.minimum(a, b)
    hi = np.maximum(a, b)
    key = lo.astype(np.int32) if n * n < 2 ** 31 else lo
    key = key * n
    key += hi
    key = _sorted_unique(key).astype(np.intp)
    i = key // n
    key -= i * n
    return Neighbourhood.from_edges(i, key, n)


def _sorted_unique(key: np.ndarray) -> np.ndarray:
    """The distinct values of a non-empty key array, ascending (sorted in place, then the
    repeats dropped: `np.unique` without its extra passes)."""
    key.sort()
    keep = np.empty(len(key), dtype=bool)
    keep[0] = True
    np.not_equal(key[1:], key[:-1], out=keep[1:])
    return key[keep]


def extend_for_division(cache: NeighbourList | None, x: np.ndarray, mothers: np.ndarray,
                        n_before: int, radius: float) -> NeighbourList | None:
    """Keep a Verlet list valid after `division.divide` (daughter A at index m, B appended).

    Both daughters are re-queried (`requery`) at their birth positions. x: (N, 2) positions
    after division.
    """
    if cache is None or len(mothers) == 0:
        return cache
    new = np.concatenate([mothers, n_before + np.arange(len(mothers))])
    return requery(cache, x, new, radius)


def requery(cache: NeighbourList, x: np.ndarray, cells: np.ndarray,
            radius: float) -> NeighbourList:
    """The Verlet list kept valid for `cells` (S,) at their current positions x (N, 2) um.

    Each cell of `cells` gets its current position as its build position; its pairs within
    `radius` (r_cut + skin) are found in the stored tree (the positions of the last rebuild) and
    directly among every cell the tree holds at an outdated place or misses (`stale`: cells
    re-queried since the rebuild, this time's included). The guarantee: a pair closer than r_cut
    is a candidate while every cell lies within skin/2 of its build position - for two cells
    never re-queried by the rebuild's pairs, for a re-queried one by its own query against the
    tree (the other not re-queried) or against the stale cells (the later of the two queries).
    Extra or duplicate candidate pairs are harmless (the search filters by distance), so a
    cell's old pairs stay. Cells beyond the list's build positions (daughters) are appended.
    """
    x_built = cache.x_built
    if len(x) > len(x_built):
        x_built = np.concatenate([x_built, x[len(x_built):]])
    else:
        x_built = x_built.copy()
    x_built[cells] = x[cells]
    hits = cache.tree.query_ball_point(x_built[cells], radius, return_sorted=False)
    lens = np.fromiter((len(h) for h in hits), dtype=np.intp, count=len(hits))
    other = np.fromiter((j for h in hits for j in h), dtype=np.intp, count=int(lens.sum()))
    mine = np.repeat(cells, lens)
    ok = mine != other                               # the tree holds a cell's own old place
    stale = np.union1d(cache.stale, cells)
    i, j = _close_pairs(x_built, cells, stale, radius)
    keep = i != j
    more = np.concatenate([np.stack([mine[ok], other[ok]], axis=1),
                           np.stack([i[keep], j[keep]], axis=1)])
    return cache.append(more, x_built, stale)


def _close_pairs(xy: np.ndarray, a: np.ndarray, b: np.ndarray, radius: float):
    """(i, j) with i in a, j in b and |xy[i] - xy[j]| < radius: by broadcasting when a x b is
    small, else through a k-d tree of b."""
    if len(a) * len(b) <= 65536:
        d = xy[a][:, None, :] - xy[b][None, :, :]
        i, j = np.nonzero((d ** 2).sum(axis=2) < radius * radius)
        return a[i], b[j]
    hits = cKDTree(xy[b]).query_ball_point(xy[a], np.nextafter(radius, 0.0), return_sorted=False)
    lens = np.fromiter((len(h) for h in hits), dtype=np.intp, count=len(hits))
    j = np.fromiter((k for h in hits for k in h), dtype=np.intp, count=int(lens.sum()))
    return np.repeat(a, lens), b[j]
