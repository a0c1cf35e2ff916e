"""What a monolayer looks like: fingers, facets, lattice order and cohesion at contact.

Array functions on one frame (positions um), and ``morphology_of_run`` which reads the frame of a
run Dataset (docs/netcdf.md) and returns the summary columns ``MORPHOLOGY``:

* fingers (``fingers``): protrusions of the border beyond the local front, the sheet opened by a
  disc of diameter ``finger_window`` um (every protrusion narrower than that is cut off at its
  base); a finger is a cut-off piece that reaches at least ``finger_depth`` um beyond the front;
* facets (``facet_measure``): the relative amplitude of the 6th angular Fourier mode of the loop's
  radius r(theta) about its centroid;
* lattice order (``global_psi6``): |<psi6>| over all cells with Delaunay neighbours;
* cohesion at contact (``off_sheet_fraction``): the fraction of cells not joined to the largest
  piece by Delaunay edges shorter than ``contact_distance`` um; and the median distance between
  consecutive border cells (``border_spacing``).

The known values on synthetic shapes are in docs/morphology.md (tests/measure/test_morphology.py).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from ..config.params import ConfigError
from ..geometry import alpha_shape_loops, delaunay_edges, polygon_area
from .columns import MORPHOLOGY, TESTED  # noqa: F401 (the names, re-exported here)
from .observables import border_polygon, frame

#: Defaults of the analysis keys this module reads (config analysis: block).
DEFAULTS = {"finger_depth": 20.0, "finger_window": 150.0, "finger_min_cells": 2,
            "contact_distance": 35.0}


def loop_array(loop_xy) -> np.ndarray:
    """A closed loop (L, 2) um as a float64 array; ValueError naming its shape otherwise."""
    a = np.asarray(loop_xy, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] != 2:
        raise ValueError(f"loop_xy: expected shape (L, 2), got {a.shape}")
    return a


def _arc(loop_xy: np.ndarray) -> tuple[np.ndarray, float]:
    """Arc length (L,) um at each vertex from vertex 0, and the perimeter of the closed loop."""
    seg = np.hypot(*(np.roll(loop_xy, -1, axis=0) - loop_xy).T)
    return np.concatenate([[0.0], np.cumsum(seg)[:-1]]), float(seg.sum())


def border_spacing(loop_xy) -> float:
    """Median distance (um) between consecutive cells of the closed loop (L, 2); NaN if L < 2."""
    a = loop_array(loop_xy)
    if len(a) < 2:
        return float("nan")
    return float(np.median(np.hypot(*(np.roll(a, -1, axis=0) - a).T)))


def sheet_raster(loop_xy, grid: float = 2.0, margin: float = 0.0):
    """The region inside a closed loop (L, 2) um on a square grid of side `grid` um.

    Returns (inside (ny, nx) bool, origin (2,) um): pixel (r, c) is centred at origin + grid (c, r)
    and is inside by the even-odd rule. The grid covers the loop's bounding box plus `margin`.
    """
    a = loop_array(loop_xy)
    lo = a.min(axis=0) - margin - grid
    nx, ny = (np.ceil((a.max(axis=0) + margin + grid - lo) / grid).astype(int) + 1)
    cy = lo[1] + grid * np.arange(ny)
    # scanlines: each edge crossing a pixel row flips inside/outside for the pixels right of it
    b = np.roll(a, -1, axis=0)
    straddle = (a[:, 1][None, :] > cy[:, None]) != (b[:, 1][None, :] > cy[:, None])   # (ny, L)
    r, e = np.nonzero(straddle)
    t = (cy[r] - a[e, 1]) / (b[e, 1] - a[e, 1])
    x_cross = a[e, 0] + t * (b[e, 0] - a[e, 0])
    first = np.clip(np.ceil((x_cross - lo[0]) / grid).astype(int), 0, nx)  # first pixel right of it
    flips = np.zeros((ny, nx + 1), dtype=np.int32)
    np.add.at(flips, (r, first), 1)
    inside = (np.cumsum(flips, axis=1)[:, :nx] % 2).astype(bool)
    return inside, lo


def fingers(loop_xy, leader=None, depth: float = 20.0, window: float = 150.0,
            grid: float = 2.0, cells_xy=None, min_cells: int = 1) -> dict:
    """Fingers of a border loop (L, 2) um (its vertices are the border cells).

    The local front is the sheet opened by a disc of diameter `window`: the union of every disc of
    that diameter that fits inside the loop, i.e. the outline smoothed over `window` um, with
    every protrusion narrower than the window cut off at its base (a smoothing average along the
    arc length would instead follow a finger longer than the window). What the opening cuts off
    falls into connected pieces; a finger is a piece whose farthest point stands at least `depth`
    um beyond the front. Computed on a raster of `grid` um (Euclidean distance transforms).
    leader: optional (L,) bool, the loop vertices that are leaders.
    cells_xy: optional (N, 2) um, the interior cells (attached, not on the loop); with it a finger
    must also hold at least `min_cells` of them (centres in the piece or within 1.5 pixels of
    it). The outline joins cell centres, so one cell standing proud of its neighbours, or a
    single-file chain of cells, makes a piece whose cells are all border cells: a spike, not a
    multicellular finger.
    Returns a dict: n (number of fingers), mean_depth (um, mean over fingers of their largest
    distance from the front; NaN without fingers), on_finger ((L,) bool, vertices within 1.5
    grid of a finger), leader_fraction (leaders on a finger / leaders; NaN without leaders or
    without `leader`). Fewer than 3 vertices, or a sheet too narrow to hold the disc: no fingers.
    """
    from scipy import ndimage

    a = loop_array(loop_xy)
    n = len(a)
    out = {"n": 0, "mean_depth": float("nan"), "on_finger": np.zeros(n, dtype=bool),
           "leader_fraction": float("nan")}
    if n >= 3 and abs(polygon_area(a)) > 0:
        inside, lo = sheet_raster(a, grid, margin=2.0 * grid)
        radius = 0.5 * window / grid                      # pixels
        core = ndimage.distance_transform_edt(inside) > radius          # the disc centres
        if core.any():
            front = ndimage.distance_transform_edt(~core) <= radius      # the opened sheet
            beyond = ndimage.distance_transform_edt(~front) * grid       # um from the front
            pieces, k = ndimage.label(inside & ~front)
            if k:
                tip = ndimage.maximum(beyond, pieces, index=np.arange(1, k + 1))
                ok = tip >= depth
                if cells_xy is not None and min_cells > 0:
                    pts = np.asarray(cells_xy, dtype=np.float64).reshape(-1, 2)
                    pc = np.rint((pts - lo) / grid).astype(int)
                    inb = ((pc >= 0) & (pc < np.array(inside.shape[::-1]))).all(axis=1)
                    # a cell near the base sits on the piece's edge: count it within 1.5 pixels
                    grown = ndimage.grey_dilation(pieces, size=(3, 3))
                    held = grown[pc[inb, 1], pc[inb, 0]]
                    count = np.bincount(held, minlength=k + 1)[1:]
                    ok &= count >= min_cells
                deep = np.flatnonzero(ok) + 1
                out["n"] = len(deep)
                if len(deep):
                    out["mean_depth"] = float(tip[deep - 1].mean())
                    finger = np.isin(pieces, deep)
                    near = ndimage.distance_transform_edt(~finger) <= 1.5
                    c = np.clip(np.rint((a - lo) / grid).astype(int), 0,
                                np.array(inside.shape[::-1]) - 1)
                    out["on_finger"] = near[c[:, 1], c[:, 0]]
    if leader is not None:
        lead = np.asarray(leader, dtype=bool)
        if lead.shape != (n,):
            raise ValueError(f"leader: expected shape ({n},), got {lead.shape}")
        if lead.any():
            out["leader_fraction"] = float(out["on_finger"][lead].mean())
    return out


def polygon_centroid(loop_xy) -> np.ndarray:
    """(2,) um: the area centroid of a closed polygon (L, 2) (the vertex mean if degenerate)."""
    a = loop_array(loop_xy)
    b = np.roll(a, -1, axis=0)
    cross = a[:, 0] * b[:, 1] - b[:, 0] * a[:, 1]
    area = polygon_area(a)
    if len(a) < 3 or abs(area) < 1e-12:
        return a.mean(axis=0)
    return ((a + b) * cross[:, None]).sum(axis=0) / (6.0 * area)


def facet_measure(loop_xy, mode: int = 6, spacing: float = 0.5) -> float:
    """Six-fold anisotropy of a closed outline (L, 2) um: 2 |c_6| / c_0.

    c_k = (1/2 pi) integral of r(theta) exp(-i k theta) dtheta, r and theta about the polygon's
    centroid: the relative amplitude a of r(theta) ~ r_mean (1 + a cos 6 (theta - theta_0)). The
    integral runs along the outline resampled every ~`spacing` um (midpoint rule, so a stretch
    that turns back counts with its sign). A circle gives 0; NaN for fewer than 3 vertices.
    """
    a = loop_array(loop_xy)
    if len(a) < 3:
        return float("nan")
    s, perimeter = _arc(a)
    m = max(720, int(np.ceil(perimeter / spacing)))
    u = (np.arange(m + 1)) * (perimeter / m)
    sp = np.concatenate([s, [perimeter]])
    c = polygon_centroid(a)
    px = np.interp(u, sp, np.append(a[:, 0], a[0, 0])) - c[0]
    py = np.interp(u, sp, np.append(a[:, 1], a[0, 1])) - c[1]
    theta = np.unwrap(np.arctan2(py, px))
    dtheta = np.diff(theta)
    mid_r = 0.5 * (np.hypot(px[1:], py[1:]) + np.hypot(px[:-1], py[:-1]))
    mid_t = 0.5 * (theta[1:] + theta[:-1])
    c0 = np.sum(mid_r * dtheta)
    ck = np.sum(mid_r * np.exp(-1j * mode * mid_t) * dtheta)
    return float(2.0 * abs(ck) / abs(c0)) if c0 != 0 else float("nan")


def global_psi6(xy) -> float:
    """|<psi6>| over all cells: psi6_i = mean over Delaunay neighbours j of exp(6 i theta_ij).

    xy: (N, 2) um. A triangular lattice gives 1 (any orientation); NaN for fewer than 3 cells.
    """
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    if len(xy) < 3:
        return float("nan")
    e, _ = delaunay_edges(xy)
    d = xy[e[:, 1]] - xy[e[:, 0]]
    bond = np.exp(6j * np.arctan2(d[:, 1], d[:, 0]))          # the same seen from either end
    n = len(xy)
    total = np.bincount(e[:, 0], bond.real, n) + np.bincount(e[:, 1], bond.real, n) \
        + 1j * (np.bincount(e[:, 0], bond.imag, n) + np.bincount(e[:, 1], bond.imag, n))
    count = np.bincount(e.ravel(), minlength=n)
    psi = np.divide(total, count, out=np.zeros(n, dtype=complex), where=count > 0)
    return float(abs(psi.mean()))


def off_sheet_fraction(xy, contact_distance: float = 35.0) -> float:
    """Fraction of cells not joined to the largest piece by edges shorter than contact_distance.

    xy: (N, 2) um. The pieces are the connected components of "closer than contact_distance" (the
    Delaunay graph holds the Euclidean minimum spanning tree, so its short edges suffice). 0 for
    one cohesive sheet; NaN for no cells.
    """
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    n = len(xy)
    if n == 0:
        return float("nan")
    if n < 3:
        close = n == 2 and np.hypot(*(xy[1] - xy[0])) < contact_distance
        return 0.0 if n == 1 or close else 0.5
    e, _ = delaunay_edges(xy)
    e = e[np.hypot(*(xy[e[:, 1]] - xy[e[:, 0]]).T) < contact_distance]
    graph = coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(n, n))
    _, labels = connected_components(graph, directed=False)
    return 1.0 - np.bincount(labels).max() / n


def hole_area_pct(xy, edge_max: float = 45.0) -> float:
    """The holes of the sheet: the area of the alpha shape's holes (``geometry.alpha_shape_loops``
    at `edge_max` um: its clockwise loops, gaps that no triangle with edges <= edge_max covers) in
    the largest piece, as % of the area inside that piece's outer border. xy: (N, 2) um. 0 for a
    sheet without a gap wider than about edge_max, NaN for fewer than 3 cells. A torn sheet (a
    crack or a hole opening inside it) reads high; cells off the sheet count nothing here."""
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    if len(xy) < 3:
        return float("nan")
    loops, labels = alpha_shape_loops(xy, edge_max)
    if not loops:
        return float("nan")
    outer = loops[0]
    piece = labels[outer[0]]
    area = [polygon_area(xy[lp]) for lp in loops]
    holes = sum(-a for lp, a in zip(loops, area) if a < 0 and labels[lp[0]] == piece)
    return float(100.0 * holes / area[0])


def analysis_values(analysis: Mapping | None) -> dict:
    """finger_depth, finger_window, contact_distance (um) and finger_min_cells from an analysis
    block, with defaults.

    Raises ConfigError naming the key if a length is not a number > 0 or finger_min_cells < 0.
    """
    analysis = analysis or {}
    out = {}
    for key, default in DEFAULTS.items():
        v = analysis.get(key, default)
        counts = key == "finger_min_cells"          # a number of cells: 0 counts every spike
        if (isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v)
                or (v < 0 if counts else v <= 0)):
            raise ConfigError(f"analysis.{key}: expected a number {'>= 0 (cells)' if counts else '> 0 (um)'}"
                              f", got {v!r}")
        out[key] = float(v)
    return out


def morphology_of_run(ds, t: float = 16.0, analysis: Mapping | None = None,
                      tol: float | None = None) -> dict:
    """The `MORPHOLOGY` columns of a run Dataset at the frame nearest t (h).

    n_fingers, finger_mean_depth (um), leader_finger_pct (100 x leaders on a finger / leaders),
    facet (1), psi6 (1), off_sheet_pct (100 x `off_sheet_fraction` at contact_distance),
    border_spacing (um). analysis: the config's analysis block (finger_depth, finger_window,
    contact_distance; defaults `DEFAULTS`).
    """
    a = analysis_values(analysis)
    f = frame(ds, t, tol)
    on = np.flatnonzero(f["border_rank"] >= 0)
    order = on[np.argsort(f["border_rank"][on], kind="stable")]
    loop = border_polygon(f["xy"], f["border_rank"])
    interior = f["xy"][(f["border_rank"] < 0) & ~f["detached"]]
    fing = fingers(loop, f["leader"][order], a["finger_depth"], a["finger_window"],
                   cells_xy=interior, min_cells=int(round(a["finger_min_cells"])))
    return {
        "n_fingers": int(fing["n"]),
        "finger_mean_depth": fing["mean_depth"],
        "leader_finger_pct": 100.0 * fing["leader_fraction"],
        "facet": facet_measure(loop),
        "psi6": global_psi6(f["xy"]),
        "off_sheet_pct": 100.0 * float(off_sheet_fraction(f["xy"], a["contact_distance"])),
        "border_spacing": border_spacing(loop),
    }
