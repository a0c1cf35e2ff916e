"""Whole-sheet fields of one frame: coarse-grained velocity, its divergence and vorticity, the order
parameter and the relative density (docs/events.md).

Two levels, as in ``observables``:

* array functions (``velocity_grid``, ``divergence``, ``vorticity``, ``order_parameter``,
  ``relative_density``, ``bin_mean``) take numpy arrays and know nothing about files;
* ``field_frame(ds, t, piv_interval, piv_grid)`` reads a run Dataset (docs/netcdf.md) and returns
  every field of the frame at time ``t`` on one regular grid, as an ``xarray.Dataset``.

Grids are regular and lab-fixed: bin (i, j) (row i along y, column j along x) covers
[ox + j g, ox + (j+1) g) x [oy + i g, oy + (i+1) g) for the origin (ox, oy) and side g; arrays
of a grid have shape (ny, nx), NaN in bins without cells. Units: um, h.
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr
from scipy.spatial import QhullError

from ..geometry import delaunay_edges, distance_to_polyline
from .observables import border_polygon, frame, frame_index, frame_times, piv_field


def _grid_index(xy, grid: float, origin, shape):
    """(row, col) bin indices (K,) of points ``xy`` (K, 2) and a mask of those inside ``shape``."""
    col = np.floor((xy[:, 0] - origin[0]) / grid).astype(np.int64)
    row = np.floor((xy[:, 1] - origin[1]) / grid).astype(np.int64)
    inside = (row >= 0) & (row < shape[0]) & (col >= 0) & (col < shape[1])
    return row, col, inside


def grid_centres(grid: float, origin, shape) -> tuple[np.ndarray, np.ndarray]:
    """Bin-centre coordinates (um): x (nx,) and y (ny,) of a grid of side ``grid`` um whose bin
    (0, 0) has its lower-left corner at ``origin`` (2,) um, with ``shape`` (ny, nx)."""
    ny, nx = shape
    return origin[0] + (np.arange(nx) + 0.5) * grid, origin[1] + (np.arange(ny) + 0.5) * grid


def velocity_grid(xy0, xy1, ids0, ids1, dt_h: float, grid: float, origin=None, shape=None):
    """The PIV field of ``observables.piv_field`` on a regular full grid.

    ``xy0`` (M0, 2), ``xy1`` (M1, 2) um, persistent ids ``ids0`` (M0,), ``ids1`` (M1,), frames
    ``dt_h`` h apart, bins of side ``grid`` um. ``origin`` (2,) um: lower-left corner of bin (0, 0)
    (None: the lab lattice of ``piv_field``, multiples of ``grid``). ``shape`` (ny, nx): the grid
    size (None: just large enough for every occupied bin; then ``origin`` is moved down by whole
    bins if needed). Displacements whose midpoint falls outside a given ``shape`` are dropped.

    Returns ``(X, Y, VX, VY, count)``, each (ny, nx): bin-centre coordinates (um), bin velocity
    (um/h, NaN in empty bins) and the number of cells per bin.
    """
    off = np.zeros(2) if origin is None else np.asarray(origin, dtype=np.float64).reshape(2)
    xy0 = np.asarray(xy0, float).reshape(-1, 2) - off
    xy1 = np.asarray(xy1, float).reshape(-1, 2) - off
    centres, vel, counts = piv_field(xy0, xy1, ids0, ids1, dt_h, grid)
    keys = np.floor(centres / grid).astype(np.int64)                  # (K, 2) as (col, row)
    if shape is None:
        low = keys.min(axis=0) if keys.size else np.zeros(2, np.int64)
        high = keys.max(axis=0) if keys.size else np.zeros(2, np.int64)
        keys = keys - low
        off = off + low * grid
        shape = (int(high[1] - low[1] + 1), int(high[0] - low[0] + 1))
    ny, nx = int(shape[0]), int(shape[1])
    VX, VY = np.full((ny, nx), np.nan), np.full((ny, nx), np.nan)
    count = np.zeros((ny, nx), dtype=np.int64)
    ok = (keys[:, 0] >= 0) & (keys[:, 0] < nx) & (keys[:, 1] >= 0) & (keys[:, 1] < ny)
    col, row = keys[ok, 0], keys[ok, 1]
    VX[row, col], VY[row, col], count[row, col] = vel[ok, 0], vel[ok, 1], counts[ok]
    x, y = grid_centres(grid, off, (ny, nx))
    X, Y = np.meshgrid(x, y)
    return X, Y, VX, VY, count


def divergence(vx, vy, h: float) -> np.ndarray:
    """d vx/dx + d vy/dy (1/h for velocities in um/h) of fields (ny, nx) on a grid of side ``h`` um,
    by centred differences (``np.gradient``; one-sided on the outer rows and columns). A bin next
    to an empty (NaN) bin gets NaN."""
    return np.gradient(np.asarray(vx, float), h, axis=1) + np.gradient(np.asarray(vy, float), h, axis=0)


def vorticity(vx, vy, h: float) -> np.ndarray:
    """d vy/dx - d vx/dy (1/h) of fields (ny, nx) on a grid of side ``h`` um, as ``divergence``.
    A rigid rotation at angular velocity omega has vorticity 2 omega."""
    return np.gradient(np.asarray(vy, float), h, axis=1) - np.gradient(np.asarray(vx, float), h, axis=0)


def order_parameter(xy, v, centre) -> np.ndarray:
    """v_hat . r_hat per cell or bin: ``xy`` (K, 2) um, ``v`` (K, 2) um/h, ``centre`` (2,) um,
    r_hat = (xy - centre) / |xy - centre|. Returns (K,) in [-1, 1]; +1 moving straight away from
    the centre. NaN where v is zero or non-finite, or at the centre itself."""
    xy = np.asarray(xy, float).reshape(-1, 2)
    v = np.asarray(v, float).reshape(-1, 2)
    r = xy - np.asarray(centre, float).reshape(2)
    den = np.hypot(r[:, 0], r[:, 1]) * np.hypot(v[:, 0], v[:, 1])
    with np.errstate(invalid="ignore", divide="ignore"):
        out = np.einsum("ij,ij->i", r, v) / den
    out[~(den > 0)] = np.nan
    return out


def natural_neighbour_distance(xy, r_cut: float) -> np.ndarray:
    """Mean distance (um) from each point of ``xy`` (N, 2) um to its natural neighbours: the
    points it shares a Delaunay edge with, edges longer than ``r_cut`` um left out (the hull's
    long edges across the outside). NaN for a point without such an edge (or fewer than 3
    points, or all on a line)."""
    xy = np.asarray(xy, float).reshape(-1, 2)
    n = len(xy)
    out = np.full(n, np.nan)
    if n < 3:
        return out
    try:
        edges, _ = delaunay_edges(xy)
    except (QhullError, ValueError):        # collinear or degenerate points: no triangulation
        return out
    length = np.hypot(*(xy[edges[:, 0]] - xy[edges[:, 1]]).T)
    keep = length <= r_cut
    e, length = edges[keep], length[keep]
    total = np.bincount(e.ravel(), weights=np.repeat(length, 2), minlength=n)
    count = np.bincount(e.ravel(), minlength=n)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = np.where(count > 0, total / count, np.nan)
    return out


def relative_density(xy, rho0: float, r_cut: float) -> np.ndarray:
    """rho / rho0 per cell: ``xy`` (N, 2) um; rho = 2 / (sqrt(3) d^2) (1/um^2), the density of a
    hexagonal lattice of spacing d, with d the mean distance (um) to the cell's natural
    neighbours (``natural_neighbour_distance``: Delaunay edges within ``r_cut`` um). The paper's
    "function of the mean distance between a cell and its neighbors"; natural neighbours have no
    frame (a rotated sheet gives the same densities) and are symmetric. ``rho0`` 1/um^2.
    Returns (N,); NaN for a cell without any neighbour."""
    if not rho0 > 0:
        raise ValueError(f"rho0 must be > 0 1/um^2, got {rho0}")
    d = natural_neighbour_distance(xy, r_cut)
    with np.errstate(invalid="ignore", divide="ignore"):
        return 2.0 / (np.sqrt(3.0) * d**2) / rho0


def linear_flow(xy, v, centre):
    """The velocity gradient (2, 2) 1/h of the linear field v = a + G (x - centre) fitted by least
    squares to points ``xy`` (K, 2) um with velocities ``v`` (K, 2) um/h; G[i, j] = d v_i / d x_j,
    so its trace is the divergence and G[1, 0] - G[0, 1] the vorticity. None with fewer than 3
    finite points or points on a line."""
    xy, v = np.asarray(xy, float).reshape(-1, 2), np.asarray(v, float).reshape(-1, 2)
    ok = np.isfinite(xy).all(axis=1) & np.isfinite(v).all(axis=1)
    xy, v = xy[ok], v[ok]
    if len(xy) < 3:
        return None
    X = np.column_stack([np.ones(len(xy)), xy - np.asarray(centre, float)])
    coef, _, rank, _ = np.linalg.lstsq(X, v, rcond=None)
    if rank < 3:
        return None
    return coef[1:].T


def bin_mean(xy, values, grid: float, origin, shape) -> np.ndarray:
    """Mean of ``values`` (K,) over the points ``xy`` (K, 2) um falling in each bin of the grid
    (side ``grid`` um, lower-left corner ``origin``, ``shape`` (ny, nx)); non-finite values and
    points outside the grid are left out. Returns (ny, nx), NaN in bins without a value."""
    xy = np.asarray(xy, float).reshape(-1, 2)
    values = np.asarray(values, float).ravel()
    row, col, inside = _grid_index(xy, grid, origin, shape)
    ok = inside & np.isfinite(values)
    flat = row[ok] * shape[1] + col[ok]
    n = np.bincount(flat, minlength=shape[0] * shape[1])
    s = np.bincount(flat, weights=values[ok], minlength=shape[0] * shape[1])
    with np.errstate(invalid="ignore", divide="ignore"):
        return (s / n).reshape(shape)


def run_params(ds) -> dict:
    """The resolved model parameters of a run (the JSON attribute ``params``)."""
    try:
        return json.loads(ds.attrs["params"])
    except KeyError:
        raise KeyError("dataset lacks the attribute 'params' (see docs/netcdf.md)") from None


def piv_frames(times: np.ndarray, t: float, piv_interval: float) -> tuple[int, int]:
    """The two frame indices of the velocity at time ``t`` (h): the frames nearest to
    t -/+ piv_interval / 2, the window shifted to lie inside the record at its ends. ValueError if
    no two frames lie piv_interval apart (within half a frame spacing)."""
    if not piv_interval > 0:
        raise ValueError(f"piv_interval must be > 0 h, got {piv_interval}")
    lo = min(max(t - 0.5 * piv_interval, times[0]), times[-1] - piv_interval)
    lo = max(lo, times[0])
    i0 = int(np.argmin(np.abs(times - lo)))
    i1 = int(np.argmin(np.abs(times - (times[i0] + piv_interval))))
    spacing = float(np.min(np.diff(times))) if times.size > 1 else 0.0
    if i1 <= i0 or abs(times[i1] - times[i0] - piv_interval) > 0.5 * spacing + 1e-9:
        raise ValueError(f"no two frames {piv_interval} h apart around t = {t} h "
                         f"(record {times[0]:.6g}-{times[-1]:.6g} h)")
    return i0, i1


def sheet_fields(f0: dict, f1: dict, ft: dict, grid: float, rho0: float, r_cut: float,
                 border_distance: bool = True) -> dict:
    """The fields of ``field_frame`` as plain arrays, from three frames given as dicts with keys
    ``time`` (h), ``ids`` (M,), ``xy`` (M, 2) um, ``border_rank`` (M,), ``detached`` (M,) bool (as
    ``observables.frame`` returns them): ``f0`` and ``f1`` the two PIV frames, ``ft`` the frame
    of the density, the border and the centre.

    Returns a dict: ``origin`` (2,) um and ``shape`` (ny, nx) of the grid of side ``grid`` um,
    ``x`` (nx,), ``y`` (ny,) bin centres (um), ``centre`` (2,) um, and the (ny, nx) arrays ``vx``,
    ``vy``, ``speed`` (um/h), ``divergence``, ``vorticity`` (1/h), ``order``, ``density_rel``
    (1), ``count`` and ``border_distance`` (um, in the bins with cells in the PIV average, NaN
    elsewhere; all NaN if ``border_distance`` is False, which saves half the cost); and
    ``density_rel_cells`` (M,), the per-cell ``relative_density`` of ``ft`` that ``density_rel``
    averages.
    """
    everything = np.concatenate([f0["xy"], f1["xy"], ft["xy"]])
    if everything.shape[0] == 0:
        raise ValueError(f"no alive cell around t = {ft['time']} h")
    origin = np.floor(everything.min(axis=0) / grid) * grid
    top = np.floor((everything.max(axis=0) - origin) / grid + 1e-9).astype(np.int64)
    shape = (int(top[1]) + 1, int(top[0]) + 1)
    X, Y, VX, VY, count = velocity_grid(f0["xy"], f1["xy"], f0["ids"], f1["ids"],
                                        float(f1["time"] - f0["time"]), grid, origin, shape)
    attached = ~np.asarray(ft["detached"], dtype=bool)
    centre = ft["xy"][attached].mean(axis=0) if attached.any() else ft["xy"].mean(axis=0)
    bins = np.column_stack([X.ravel(), Y.ravel()])
    order = order_parameter(bins, np.column_stack([VX.ravel(), VY.ravel()]), centre).reshape(X.shape)
    rel = relative_density(ft["xy"], rho0, r_cut)
    loop = border_polygon(ft["xy"], ft["border_rank"])
    dist = np.full(X.size, np.nan)
    occupied = count.ravel() > 0
    if border_distance and loop.shape[0] >= 1:
        dist[occupied] = distance_to_polyline(bins[occupied], loop)
    return {"origin": origin, "shape": shape, "x": X[0], "y": Y[:, 0], "centre": centre,
            "vx": VX, "vy": VY, "speed": np.hypot(VX, VY), "divergence": divergence(VX, VY, grid),
            "vorticity": vorticity(VX, VY, grid), "order": order,
            "density_rel": bin_mean(ft["xy"], rel, grid, origin, shape), "count": count,
            "density_rel_cells": rel,
            "border_distance": dist.reshape(X.shape)}


FIELD_UNITS = {"vx": "um/h", "vy": "um/h", "speed": "um/h", "divergence": "1/h", "vorticity": "1/h",
               "order": "1", "density_rel": "1", "count": "1", "border_distance": "um"}


def field_frame(ds, t: float, piv_interval: float, piv_grid: float) -> xr.Dataset:
    """Every field of the whole sheet at the frame nearest to ``t`` (h), on one grid of side
    ``piv_grid`` um.

    The velocity is the PIV field (``velocity_grid``) of the displacements between the frames
    nearest to t - piv_interval/2 and t + piv_interval/2 (``piv_frames``: shifted inside the record
    at its ends), placed at the displacement midpoints. The sheet's centre is the centroid of the
    alive, non-detached cells of frame t; ``density_rel`` is the per-cell ``relative_density`` of
    frame t (``rho0`` and ``r_cut`` of the run's parameters) averaged over the cells of each bin.

    Returns a Dataset with dims (y, x), coords the bin centres (um), data vars ``vx``, ``vy``,
    ``speed`` (um/h), ``divergence``, ``vorticity`` (1/h), ``order`` (1: bin velocity against r_hat
    of the bin centre), ``density_rel`` (1), ``count`` (cells in the PIV average), and
    ``border_distance`` (um, from the bin centre to the border polyline of frame t, in the bins
    with cells); attrs ``time``
    (h, the frame's own time), ``centre_x``, ``centre_y`` (um), ``piv_t0``, ``piv_t1`` (h), ``grid``
    (um).
    """
    times = frame_times(ds)
    k = frame_index(ds, t)
    i0, i1 = piv_frames(times, float(times[k]), piv_interval)
    f0, f1 = frame(ds, times[i0]), frame(ds, times[i1])
    ft = f1 if k == i1 else (f0 if k == i0 else frame(ds, times[k]))
    params = run_params(ds)
    f = sheet_fields(f0, f1, ft, piv_grid, float(params["rho0"]), float(params["r_cut"]))
    dims = ("y", "x")
    return xr.Dataset(
        {name: (dims, f[name], {"units": unit}) for name, unit in FIELD_UNITS.items()},
        coords={"x": ("x", f["x"], {"units": "um"}), "y": ("y", f["y"], {"units": "um"})},
        attrs={"time": float(times[k]), "centre_x": float(f["centre"][0]),
               "centre_y": float(f["centre"][1]), "piv_t0": float(times[i0]),
               "piv_t1": float(times[i1]), "grid": float(piv_grid)},
    )
