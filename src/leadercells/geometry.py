"""Geometry shared by the simulator and the measurements (base layer).

Sector neighbours, the alpha-shape border loop, its signed curvature and normals, polygons.
All functions take plain arrays; positions in um. No Python loop over cells or loop vertices
(pinch vertices of the alpha shape, usually none, are resolved in a loop over those only).
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix, csr_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import Delaunay, cKDTree

N_SECTORS = 6


# --- neighbours --------------------------------------------------------------------------------

def candidate_pairs(xy: np.ndarray, radius: float) -> np.ndarray:
    """(P, 2) int array of unordered pairs i < j closer than `radius` (um)."""
    if len(xy) < 2:
        return np.empty((0, 2), dtype=np.intp)
    return cKDTree(xy).query_pairs(radius, output_type="ndarray")


# sector of b seen from a, and of a seen from b, by floor(atan2(dy, dx) 3/pi) + 3 in 0..6
_SECTOR_AB = np.array([3, 4, 5, 0, 1, 2, 3], dtype=np.intp)
_SECTOR_BA = np.array([0, 1, 2, 3, 4, 5, 0], dtype=np.intp)


def sector_neighbours(xy: np.ndarray, r_cut: float, pairs: np.ndarray | None = None,
                      frame: np.ndarray | None = None) -> np.ndarray:
    """Nearest cell in each 60-degree sector within `r_cut`, sectors lab-fixed or per cell.

    xy: (N, 2) um. pairs: optional (P, 2) candidate pairs i != j (a superset of the pairs within
    r_cut, e.g. a Verlet list; column-contiguous, as `neighbours.NeighbourList` stores them, is
    fastest). frame: optional (N,) angle (radians) at which each cell's first sector starts;
    None = 0 for every cell (the lab axes). Returns (N, 6) int array, column s = sector
    [60 s, 60 (s+1)) degrees of the direction from i to j measured from frame[i], -1 where the
    sector is empty (exact distance ties: the last write wins).
    """
    n = len(xy)
    if pairs is None:
        pairs = candidate_pairs(xy, r_cut)
    if len(pairs) == 0:
        return np.full((n, N_SECTORS), -1, dtype=np.intp)
    px, py = xy[:, 0], xy[:, 1]
    a, b = pairs[:, 0], pairs[:, 1]
    dx = px[b]
    dx -= px[a]                                      # from a to b; b to a is the opposite sector
    dy = py[b]
    dy -= py[a]
    r2 = dx * dx
    r2 += dy * dy
    turn = np.arctan2(dy, dx)
    key_ab = a * N_SECTORS                           # slot (a, sector of b seen from a)
    key_ba = b * N_SECTORS                           # slot (b, sector of a seen from b)
    if frame is None:
        turn *= 3.0 / np.pi
        octant = np.floor(turn, out=turn).astype(np.intp)
        octant += 3
        key_ab += _SECTOR_AB[octant]
        key_ba += _SECTOR_BA[octant]
    else:                                            # a sees b at turn, b sees a at turn + pi
        key_ab += _frame_sector(turn - frame[a], 0)
        key_ba += _frame_sector(turn - frame[b], 3)
    # start every slot at the largest double below r_cut^2: a candidate at or beyond r_cut can
    # then never equal its slot's minimum, and one just inside still wins an otherwise empty slot
    best = np.full(n * N_SECTORS, np.nextafter(r_cut * r_cut, 0.0))
    np.minimum.at(best, key_ab, r2)
    np.minimum.at(best, key_ba, r2)
    out = np.full(n * N_SECTORS, -1, dtype=np.intp)
    win = np.flatnonzero(r2 == best[key_ab])
    out[key_ab[win]] = b[win]
    win = np.flatnonzero(r2 == best[key_ba])
    out[key_ba[win]] = a[win]
    return out.reshape(n, N_SECTORS)


def _frame_sector(angle: np.ndarray, shift: int) -> np.ndarray:
    """Sector 0..5 of directions `angle` + shift x 60 degrees (angle in radians, any real)."""
    angle *= 3.0 / np.pi
    s = np.floor(angle, out=angle).astype(np.intp)
    s += shift
    s %= N_SECTORS
    return s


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


# --- the border loop -----------------------------------------------------------------------------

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


# --- curvature, normals, polygons ----------------------------------------------------------------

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
