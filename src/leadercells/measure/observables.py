"""The 16 h observables of docs/model.md section 9, from a run Dataset or from plain arrays.

Two levels, freud-style:

* array functions (``polygon_area``, ``distance_to_polyline``, ``band_mask``, ``leader_percentage``,
  ``normalised_area``, ``radial_velocity``, ``piv_field``, ``piv_velocity``) take numpy arrays of
  positions (um), velocities (um/h) and flags, and know nothing about files;
* Dataset functions (``frame``, ``measure_run``) read an ``xarray.Dataset`` that follows
  ``docs/netcdf.md`` and hand plain arrays to the functions above.

This module never imports the simulator. The shoelace area, polyline distance and point-in-polygon
test come from ``leadercells.geometry``, the base layer the simulator also uses (re-exported here).

Units: positions um, velocities um/h, times h, areas um^2.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..geometry import distance_to_polyline, points_in_polygon, polygon_area

# --------------------------------------------------------------------------------------------------
# Reading a frame
# --------------------------------------------------------------------------------------------------

_REQUIRED = ("x", "y", "vx", "vy", "border", "border_rank", "leader", "detached")
_OPTIONAL = ("H", "density")  # filled with NaN when a run file lacks them


def frame_times(ds) -> np.ndarray:
    """Frame times of ``ds`` in hours, shape (T,), float64 (timedelta coordinates converted)."""
    t = np.asarray(ds["time"].values)
    if np.issubdtype(t.dtype, np.timedelta64):
        t = t / np.timedelta64(1, "h")
    return t.astype(np.float64)


def frame_index(ds, t: float, tol: float | None = None) -> int:
    """Index of the frame nearest to time ``t`` (h).

    The nearest frame is accepted if it lies within ``tol`` h of ``t``. Default ``tol``:
    ``max(1e-6, 0.5 * smallest spacing between frame times)`` (``1e-6`` if there is one frame), so
    asking for 15.8333 h finds a frame stored at 15.833333 h, but asking for 8 h in a run recorded
    only at 0, 15.83 and 16 h is an error. Raises ValueError naming ``t`` and the available times.
    """
    times = frame_times(ds)
    if times.size == 0:
        raise ValueError(f"no frames in dataset (asked for t = {t} h)")
    if tol is None:
        spacing = np.diff(np.sort(times))
        tol = max(1e-6, 0.5 * float(spacing.min())) if spacing.size else 1e-6
    i = int(np.argmin(np.abs(times - t)))
    if abs(times[i] - t) > tol:
        shown = ", ".join(f"{v:.6g}" for v in times[:20]) + (" ..." if times.size > 20 else "")
        raise ValueError(
            f"no frame within {tol:.3g} h of t = {t} h; nearest is {times[i]:.6g} h; "
            f"available times (h): {shown}"
        )
    return i


def frame(ds, t: float, tol: float | None = None) -> dict:
    """The frame nearest to ``t`` (h) as plain arrays of the M ALIVE cells (finite x and y).

    Returns a dict: ``time`` (float, h, the frame's own time), ``ids`` (M,) int64 persistent ids,
    ``xy`` (M, 2) um, ``v`` (M, 2) um/h, ``border`` (M,) bool, ``border_rank`` (M,) int (-1 off the
    loop), ``leader`` (M,) bool, ``detached`` (M,) bool, ``H`` (M,) 1/um, ``density`` (M,) 1/um^2
    (the last two NaN if the file lacks them). See ``frame_index`` for the tolerance rule.
    """
    missing = [name for name in _REQUIRED if name not in ds.variables]
    if missing:
        raise KeyError(f"dataset lacks required variable(s) {missing} (see docs/netcdf.md)")
    i = frame_index(ds, t, tol)
    snap = ds.isel(time=i)

    def col(name, dtype):
        return np.asarray(snap[name].values).astype(dtype)

    x, y = col("x", np.float64), col("y", np.float64)
    alive = np.isfinite(x) & np.isfinite(y)
    ids = np.asarray(ds["cell"].values if "cell" in ds.coords else np.arange(x.size)).astype(np.int64)
    out = {
        "time": float(frame_times(ds)[i]),
        "ids": ids[alive],
        "xy": np.column_stack([x, y])[alive],
        "v": np.column_stack([col("vx", np.float64), col("vy", np.float64)])[alive],
        "border": col("border", np.int64)[alive] != 0,
        "border_rank": col("border_rank", np.int64)[alive],
        "leader": col("leader", np.int64)[alive] != 0,
        "detached": col("detached", np.int64)[alive] != 0,
    }
    for name in _OPTIONAL:
        out[name] = col(name, np.float64)[alive] if name in ds.variables else np.full(alive.sum(), np.nan)
    return out


# --------------------------------------------------------------------------------------------------
# Geometry on the border polygon
# --------------------------------------------------------------------------------------------------

def border_polygon(xy: np.ndarray, border_rank: np.ndarray) -> np.ndarray:
    """The border loop, shape (L, 2) um: cells with ``border_rank >= 0`` sorted by rank.

    ``xy`` (M, 2), ``border_rank`` (M,). The loop is closed implicitly (last vertex joins the first).
    """
    rank = np.asarray(border_rank)
    on = np.flatnonzero(rank >= 0)
    return np.asarray(xy, dtype=np.float64)[on[np.argsort(rank[on], kind="stable")]]


def band_mask(xy: np.ndarray, loop_xy: np.ndarray, inner: float = 50.0, outer: float = 100.0) -> np.ndarray:
    """Cells in the band behind the border: inside the polygon ``loop_xy`` (L, 2) and at a distance
    d from its polyline with ``inner <= d <= outer`` (um). ``xy`` (M, 2). Returns (M,) bool.
    An empty or degenerate loop (< 3 vertices) gives an all-False mask."""
    pts = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    if np.asarray(loop_xy).shape[0] < 3:
        return np.zeros(pts.shape[0], dtype=bool)
    d = distance_to_polyline(pts, loop_xy)
    return points_in_polygon(pts, loop_xy) & (d >= inner) & (d <= outer)


# --------------------------------------------------------------------------------------------------
# Scalar observables
# --------------------------------------------------------------------------------------------------

def leader_percentage(leader: np.ndarray, border: np.ndarray) -> tuple[float, float]:
    """(100 x leaders / border cells, 100 x leaders / all cells) for one frame.

    ``leader``, ``border``: (M,) bool over the cells counted (normally the alive ones). Leaders are
    counted as flagged (by the contract every leader is a border cell). NaN for an empty denominator.
    """
    leader = np.asarray(leader, dtype=bool)
    border = np.asarray(border, dtype=bool)
    n_lead, n_border, n_all = int(leader.sum()), int(border.sum()), leader.size
    pct_border = 100.0 * n_lead / n_border if n_border else float("nan")
    pct_all = 100.0 * n_lead / n_all if n_all else float("nan")
    return pct_border, pct_all


def normalised_area(loop_t: np.ndarray, loop_0: np.ndarray) -> float:
    """|area(loop_t)| / |area(loop_0)| of two border loops (L, 2) um. NaN if the t = 0 area is 0
    (fewer than 3 vertices). Absolute areas, so the loop orientation does not matter."""
    a0 = abs(polygon_area(loop_0))
    return abs(polygon_area(loop_t)) / a0 if a0 > 0 else float("nan")


def radial_velocity(xy: np.ndarray, v: np.ndarray, centre, mask: np.ndarray | None = None) -> float:
    """Mean radial velocity (um/h): mean over the masked cells of v_i . r_hat_i.

    ``xy`` (M, 2) um, ``v`` (M, 2) um/h, ``centre`` (2,) um (``measure_run`` uses the centroid of the
    alive, non-detached cells), ``mask`` (M,) bool or None for all cells. r_hat_i = (x_i - centre) /
    |x_i - centre|; cells sitting exactly on the centre, or with non-finite v, are left out.
    NaN if no cell is left.
    """
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    v = np.asarray(v, dtype=np.float64).reshape(-1, 2)
    keep = np.ones(xy.shape[0], dtype=bool) if mask is None else np.asarray(mask, dtype=bool).copy()
    r = xy - np.asarray(centre, dtype=np.float64)
    norm = np.hypot(r[:, 0], r[:, 1])
    keep &= (norm > 0) & np.isfinite(v).all(axis=1)
    if not keep.any():
        return float("nan")
    return float(np.mean(np.einsum("ij,ij->i", v[keep], r[keep]) / norm[keep]))


def piv_field(xy0, xy1, ids0, ids1, dt_h: float, grid: float = 16.0):
    """Coarse-grained (PIV-like) velocity field from two frames ``dt_h`` hours apart.

    ``xy0`` (M0, 2) and ``xy1`` (M1, 2) um, with persistent ids ``ids0`` (M0,) and ``ids1`` (M1,).
    Cells present in both frames are matched by id (a cell that divided in between has no id in the
    later frame, and its daughters none in the earlier, so both are dropped). Each displacement
    x1 - x0 is placed at its midpoint (x0 + x1) / 2 and binned on a lab-fixed square grid of side
    ``grid`` um (bin (i, j) covers [i g, (i+1) g) x [j g, (j+1) g)). The bin velocity is the mean
    displacement of its cells divided by ``dt_h``.

    Returns ``(centres (K, 2) um, velocity (K, 2) um/h, counts (K,))`` over the K occupied bins.
    """
    if not dt_h > 0:
        raise ValueError(f"dt_h must be > 0 h, got {dt_h}")
    xy0, xy1 = np.asarray(xy0, float).reshape(-1, 2), np.asarray(xy1, float).reshape(-1, 2)
    _, i0, i1 = np.intersect1d(np.asarray(ids0), np.asarray(ids1), assume_unique=True, return_indices=True)
    disp, mid = xy1[i1] - xy0[i0], 0.5 * (xy0[i0] + xy1[i1])
    ok = np.isfinite(disp).all(axis=1)
    disp, mid = disp[ok], mid[ok]
    if disp.shape[0] == 0:
        return np.empty((0, 2)), np.empty((0, 2)), np.empty(0, dtype=np.int64)
    bins = np.floor(mid / grid).astype(np.int64)
    keys, inv, counts = np.unique(bins, axis=0, return_inverse=True, return_counts=True)
    inv = inv.ravel()
    vel = np.column_stack([np.bincount(inv, weights=disp[:, k], minlength=keys.shape[0]) for k in (0, 1)])
    vel /= counts[:, None] * dt_h
    return (keys + 0.5) * grid, vel, counts


def piv_velocity(xy0, xy1, ids0, ids1, dt_h: float, grid: float = 16.0,
                 region: Callable[[np.ndarray], np.ndarray] | None = None) -> float:
    """PIV speed (um/h): the mean, over occupied bins whose centre is selected by ``region``, of the
    bin speed |bin velocity| of ``piv_field(xy0, xy1, ids0, ids1, dt_h, grid)``.

    ``region``: callable taking bin centres (K, 2) um and returning (K,) bool (``measure_run`` passes
    the 50-100 um band of the later frame's border polygon); None selects every occupied bin.
    Each bin counts once whatever its number of cells. NaN if no bin is selected.
    """
    centres, vel, _ = piv_field(xy0, xy1, ids0, ids1, dt_h, grid)
    sel = np.ones(centres.shape[0], dtype=bool) if region is None else np.asarray(region(centres), dtype=bool)
    if not sel.any():
        return float("nan")
    return float(np.mean(np.hypot(vel[sel, 0], vel[sel, 1])))


# --------------------------------------------------------------------------------------------------
# One run
# --------------------------------------------------------------------------------------------------

from .columns import MEASUREMENTS  # noqa: E402, F401 (the names, re-exported here)


def measure_run(ds, t: float = 16.0, band: tuple[float, float] = (50.0, 100.0),
                piv_interval: float = 1 / 6, piv_grid: float = 16.0, tol: float | None = None) -> dict:
    """All section-9 scalar observables of one run at time ``t`` (h).

    Uses three frames, each the nearest to its time within ``tol`` (see ``frame_index``): 0, t -
    ``piv_interval`` and t. Raises ValueError if one is missing, or if the PIV frame is not earlier
    than the t frame. The PIV time step is the actual difference of the two frame times.

    Returns a dict of floats/ints:
      time_h            time of the frame used (h)
      n_cells           alive cells (detached included)
      n_detached, detached_pct   detached cells, and 100 x n_detached / n_cells
      n_border, n_leaders        cells flagged border / leader
      leader_pct_border, leader_pct_all   100 x leaders / border cells, / all alive cells
      area_um2, area0_um2        border-polygon area at t and at 0 (um^2)
      normalised_area   area_um2 / area0_um2
      radial_velocity   mean v . r_hat (um/h) over alive, non-detached cells inside the border polygon
                        at band[0]-band[1] um from it; r_hat from the centroid of alive non-detached cells
      piv_velocity      mean bin speed (um/h) over PIV bins (piv_grid um) whose centre is in that band
      n_band, n_piv_bins         cells / PIV bins entering the two band averages
      piv_dt_h          the PIV time step used (h)
    """
    def get(when, role):
        try:
            return frame(ds, when, tol)
        except ValueError as err:
            raise ValueError(f"measure_run: {role} frame missing: {err}") from None

    ft = get(t, "measurement")
    f0 = get(0.0, "t = 0")
    fp = get(t - piv_interval, "PIV (t - piv_interval)")
    if not fp["time"] < ft["time"]:
        raise ValueError(
            f"PIV frame for t - piv_interval = {t - piv_interval:.6g} h resolved to {fp['time']:.6g} h, "
            f"not earlier than the t frame {ft['time']:.6g} h; record frames at both times"
        )
    inner, outer = band
    loop_t, loop_0 = border_polygon(ft["xy"], ft["border_rank"]), border_polygon(f0["xy"], f0["border_rank"])
    attached = ~ft["detached"]
    centre = ft["xy"][attached].mean(axis=0) if attached.any() else np.full(2, np.nan)
    in_band = band_mask(ft["xy"], loop_t, inner, outer) & attached
    pct_border, pct_all = leader_percentage(ft["leader"], ft["border"])

    dt_h = ft["time"] - fp["time"]
    centres, vel, _ = piv_field(fp["xy"], ft["xy"], fp["ids"], ft["ids"], dt_h, piv_grid)
    bin_sel = band_mask(centres, loop_t, inner, outer)
    piv = float(np.mean(np.hypot(vel[bin_sel, 0], vel[bin_sel, 1]))) if bin_sel.any() else float("nan")

    n_cells, n_det = int(ft["xy"].shape[0]), int(ft["detached"].sum())
    area, area0 = abs(polygon_area(loop_t)), abs(polygon_area(loop_0))
    return {
        "time_h": ft["time"],
        "n_cells": n_cells,
        "n_detached": n_det,
        "detached_pct": 100.0 * n_det / n_cells if n_cells else float("nan"),
        "n_border": int(ft["border"].sum()),
        "n_leaders": int(ft["leader"].sum()),
        "leader_pct_border": pct_border,
        "leader_pct_all": pct_all,
        "area_um2": area,
        "area0_um2": area0,
        "normalised_area": area / area0 if area0 > 0 else float("nan"),
        "radial_velocity": radial_velocity(ft["xy"], ft["v"], centre, in_band),
        "piv_velocity": piv,
        "n_band": int(in_band.sum()),
        "n_piv_bins": int(bin_sel.sum()),
        "piv_dt_h": float(dt_h),
    }
