"""Delaunay triangulation, the alpha-shape boundary loops of a sheet, and its connected pieces.

All functions take plain arrays; positions in um. No Python loop over cells or loop vertices
(pinch vertices of the alpha shape, usually none, are resolved in a loop over those only).
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix, csr_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import Delaunay

from .polygons import polygon_area


def _ccw_triangles(xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Delaunay triangles (T, 3) made counter-clockwise and their neighbours (T, 3), -1 = none.

    nbr[t, k] is the triangle across the edge opposite vertex k of triangle t.
    """
    d = Delaunay(xy)
    tri = d.simplices.astype(np.intp)
    nbr = d.neighbors.astype(np.intp)
    a, b, c = xy[tri[:, 0]], xy[tri[:, 1]], xy[tri[:, 2]]
    cross = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    flip = cross < 0
    tri[flip, 1], tri[flip, 2] = tri[flip, 2].copy(), tri[flip, 1].copy()
    nbr[flip, 1], nbr[flip, 2] = nbr[flip, 2].copy(), nbr[flip, 1].copy()
    return tri, nbr


def delaunay_edges(xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unique undirected Delaunay edges (E, 2) and the triangles (T, 3) oriented counter-clockwise."""
    tri, _ = _ccw_triangles(xy)
    u = np.concatenate([tri[:, 0], tri[:, 1], tri[:, 2]])
    w = np.concatenate([tri[:, 1], tri[:, 2], tri[:, 0]])
    n = len(xy)
    key = np.unique(np.minimum(u, w) * n + np.maximum(u, w))
    return np.stack([key // n, key % n], axis=1), tri


def alpha_shape_loops(xy: np.ndarray, edge_max: float, labels: np.ndarray | None = None):
    """Boundary loops of the alpha shape and the sheet's connected components.

    Delaunay triangles with an edge longer than `edge_max` (um) are dropped; the directed edges of
    the kept counter-clockwise triangles whose reverse is not kept are the boundary, so every loop
    keeps the sheet on its left: outer loops run counter-clockwise, holes clockwise.
    Returns (loops, labels): loops is a list of (L,) index arrays in traversal order, sorted by
    decreasing signed area (the first is the outer border of the largest piece); labels (N,) are
    connected-component labels over Delaunay edges no longer than edge_max (the components of
    "closer than edge_max", since the Delaunay graph holds the Euclidean minimum spanning tree).
    Pass `labels` when they are known (e.g. from `neighbour_components`) to skip that work.
    """
    n = len(xy)
    if n < 3:
        return [], (np.arange(n) if labels is None else labels)
    tri, nbr = _ccw_triangles(xy)
    # directed edge k of triangle t runs tri[t, k+1] -> tri[t, k+2], opposite vertex k, across
    # from triangle nbr[t, k]
    src = tri[:, [1, 2, 0]]
    dst = tri[:, [2, 0, 1]]
    px, py = xy[:, 0], xy[:, 1]
    short = np.hypot(px[dst] - px[src], py[dst] - py[src]) <= edge_max     # (T, 3)
    if labels is None:
        graph = coo_matrix((np.ones(int(short.sum())), (src[short], dst[short])), shape=(n, n))
        _, labels = connected_components(graph, directed=False)
    kept = short.all(axis=1)
    if not kept.any():
        return [], labels
    across_kept = np.where(nbr >= 0, kept[np.maximum(nbr, 0)], False)
    bnd = kept[:, None] & ~across_kept
    src, dst = src[bnd], dst[bnd]
    # successor edge of edge e = (a -> b): the boundary edge leaving b
    order = np.argsort(src, kind="stable")
    out_count = np.bincount(src, minlength=n)
    first_out = np.concatenate([[0], np.cumsum(out_count)[:-1]])
    succ = order[first_out[dst]]
    pinch = np.flatnonzero(out_count[dst] > 1)
    for e in pinch:  # rare: pick the out-edge with the smallest clockwise turn from the way back
        b = dst[e]
        cand = order[first_out[b]:first_out[b] + out_count[b]]
        back = np.arctan2(*(xy[src[e]] - xy[b])[::-1])
        ahead = np.arctan2(xy[dst[cand], 1] - xy[b, 1], xy[dst[cand], 0] - xy[b, 0])
        succ[e] = cand[np.argmin((back - ahead) % (2 * np.pi))]
    loops = [src[c] for c in cycles(succ) if len(c) >= 3]
    loops.sort(key=lambda lp: -polygon_area(xy[lp]))
    return loops, labels


def cycles(succ: np.ndarray) -> list[np.ndarray]:
    """The cycles of a permutation `succ` (M,), each as an array of its elements in order.

    Every element is labelled with the smallest element of its cycle and ranked by its distance
    from it, both by pointer jumping in log2(M) vector passes (no loop over elements); each cycle
    starts at its smallest element, and cycles come in order of that element.
    """
    m = len(succ)
    if m == 0:
        return []
    passes = int(np.ceil(np.log2(max(m, 2))))
    head = np.arange(m)
    ptr = succ.copy()
    for _ in range(passes):                    # head = min over the next 2^k elements
        np.minimum(head, head[ptr], out=head)
        ptr = ptr[ptr]
    pred = np.empty(m, dtype=np.intp)
    pred[succ] = np.arange(m)
    start = head == np.arange(m)
    pred[start] = np.flatnonzero(start)        # cut each cycle before its smallest element
    rank = (~start).astype(np.intp)
    for _ in range(passes):
        rank += rank[pred]
        pred = pred[pred]
    order = np.lexsort((rank, head))
    bounds = np.flatnonzero(np.diff(head[order])) + 1
    return np.split(order, bounds)


def neighbour_components(neighbours: np.ndarray, xy: np.ndarray | None = None,
                         edge_max: float | None = None) -> np.ndarray:
    """(N,) connected-component labels of the graph of a padded (N, K) neighbour array.

    With xy (N, 2) and edge_max (um), only neighbour edges no longer than edge_max count. For the
    sector neighbours within r_cut and edge_max <= r_cut these are the components of "closer than
    edge_max": a cell j within d of i lies in some 60-degree sector of i, whose nearest cell k is
    no farther than j and strictly closer to j, so a chain of sector edges no longer than d joins
    them.
    """
    n = len(neighbours)
    valid = neighbours >= 0
    if xy is not None and edge_max is not None:
        j = np.where(valid, neighbours, np.arange(n)[:, None])
        d2 = ((xy[:, None, :] - xy[j]) ** 2).sum(axis=2)
        valid &= d2 <= edge_max * edge_max
    indptr = np.zeros(n + 1, dtype=np.int32)        # the dtypes csgraph uses: no conversion
    np.cumsum(valid.sum(axis=1), out=indptr[1:])
    graph = csr_matrix((np.ones(int(indptr[-1])), neighbours[valid].astype(np.int32), indptr),
                       shape=(n, n))
    return connected_components(graph, directed=False)[1]
