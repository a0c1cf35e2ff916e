"""Table 1 / Fig 1b-c statistics: nearest-sector-neighbour distances and angles of one frame,
and Table 1 of a set of runs (`table1`: the model's seeding beside the paper's).

Sector neighbours (docs/model.md section 2, the paper's rule): around each cell the plane is cut
into six lab-frame 60-degree sectors [0, 60), [60, 120), ..., [300, 360) degrees (direction from
the cell to the other cell, measured from +x counter-clockwise); the nearest cell of each sector
within ``r_cut`` is a neighbour. The relation is directed. The search is
``leadercells.geometry.sector_neighbours``, the one the simulator uses.

Caveat: cells exactly on a sector boundary (e.g. a perfect lattice whose bonds point at 0, 60, ...
degrees) are assigned by floating-point rounding; real configurations are not affected.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Iterable, Mapping

import numpy as np
import pandas as pd
import xarray as xr
from scipy.stats import norm

from .. import geometry
from ..core.io import read_dataset
from .observables import border_polygon, frame, polygon_area

DEFAULT_R_CUT = 35.0  # um, the sector-neighbour cutoff of the default parameters

#: The columns of table1.csv: per substrate, the model's seeding (t = 0) beside Table 1.
TABLE1_COLUMNS = [
    "substrate", "n_seeds",
    "diameter_config_um", "diameter_border_um", "diameter_border_sd_um", "diameter_paper_um",
    "n_cells_t0", "n_cells_config", "n_cells_paper",
    "distance_mean_um", "distance_sd_um", "distance_mean_paper_um", "distance_sd_paper_um",
    "angle_mean_deg", "angle_sd_deg", "angle_mean_paper_deg", "angle_sd_paper_deg",
    "n_distances", "n_angles",
]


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


# ---------------------------------------------------------------------------------------------
# Table 1 of a set of runs


def _open(run) -> xr.Dataset:
    """A run Dataset as given, or read from a netCDF path (docs/netcdf.md)."""
    return run if isinstance(run, xr.Dataset) else read_dataset(run)


def runs_by_substrate(runs) -> dict[str, list[xr.Dataset]]:
    """{substrate: [Dataset, ...]} from that mapping of paths/Datasets, or from a flat sequence of
    runs grouped by their ``substrate`` attribute; each list sorted by the runs' ``seed``
    attribute (stable, so runs without one keep their order)."""
    if isinstance(runs, Mapping):
        out = {str(s): [_open(r) for r in rs] for s, rs in runs.items()}
    else:
        out = {}
        for r in runs:
            ds = _open(r)
            out.setdefault(str(ds.attrs.get("substrate", "unknown")), []).append(ds)

    def seed(ds):
        try:
            return int(ds.attrs.get("seed"))
        except (TypeError, ValueError):
            return math.inf

    return {s: sorted(rs, key=seed) for s, rs in out.items() if rs}


def run_params(ds: xr.Dataset) -> dict:
    """The run's parameters (attrs ``params``, JSON), {} if absent or unreadable."""
    p = ds.attrs.get("params", {})
    if isinstance(p, str):
        try:
            p = json.loads(p)
        except ValueError:
            p = {}
    return p if isinstance(p, dict) else {}


def substrate_order(substrates: Iterable[str]) -> list[str]:
    """Substrates by stiffness ('9.4kPa' < '21kPa' < '33kPa') when every name is '<number>kPa',
    else in the order given."""
    names = list(dict.fromkeys(substrates))
    kpa = [re.fullmatch(r"\s*([0-9.]+)\s*kPa\s*", s) for s in names]
    if names and all(kpa):
        return [s for _, s in sorted(zip((float(m.group(1)) for m in kpa), names))]
    return names


def seeding_sample(runs: Iterable[xr.Dataset], r_cut: float) -> dict:
    """Pooled t = 0 sector-neighbour distances (um) and angles (degrees) of the runs, and each
    run's border-polygon diameter (um, of the polygon's area) and cell count."""
    dists, angles, diam, counts = [], [], [], []
    for ds in runs:
        fr = frame(ds, 0.0)
        st = neighbour_stats(fr["xy"], r_cut=r_cut)
        dists.append(np.asarray(st["distances"], float).ravel())
        angles.append(np.asarray(st["angles"], float).ravel())
        loop = border_polygon(fr["xy"], fr["border_rank"])
        diam.append(2.0 * math.sqrt(abs(polygon_area(loop)) / math.pi))
        counts.append(len(fr["xy"]))
    d, a = np.concatenate(dists), np.concatenate(angles)
    return {"distances": d[np.isfinite(d)], "angles": a[np.isfinite(a)],
            "diameters": np.asarray(diam), "counts": np.asarray(counts)}


#: The columns of a per-run seeding table (``seeding_runs``): what Table 1 is made of, per run, so
#: that Table 1 of any subset of runs is a sum over rows (``table1_from_seeding``). The distance
#: and angle samples enter as their count, mean and sum of squared deviations from that mean.
SEEDING_COLUMNS = [
    "substrate", "seed", "n_distances", "distance_mean_um", "distance_m2_um2", "n_angles",
    "angle_mean_deg", "angle_m2_deg2", "diameter_border_um", "n_cells_t0", "diameter_config_um",
    "n_cells_config",
]


def _moments(values: np.ndarray) -> tuple[int, float, float]:
    v = np.asarray(values, float)
    if not v.size:
        return 0, float("nan"), float("nan")
    mean = float(v.mean())
    return int(v.size), mean, float(((v - mean) ** 2).sum())


def seeding_runs(runs, r_cut: float | None = None) -> pd.DataFrame:
    """One row per run (``SEEDING_COLUMNS``): its t = 0 sector-neighbour distances and angles as
    count, mean and sum of squared deviations, its border-polygon diameter and cell count, and the
    diameter and cell count its parameters asked for. ``runs`` and ``r_cut`` as for ``table1``;
    rows by substrate (``substrate_order``), then seed."""
    by_sub = runs_by_substrate(runs)
    if not by_sub:
        raise ValueError("seeding_runs: no runs given")
    order = substrate_order(by_sub)
    if r_cut is None:
        r_cut = float(run_params(by_sub[order[0]][0]).get("r_cut", DEFAULT_R_CUT))
    rows = []
    for s in order:
        for ds in by_sub[s]:
            sample = seeding_sample([ds], r_cut)
            nd, md, m2d = _moments(sample["distances"])
            na, ma, m2a = _moments(sample["angles"])
            params = run_params(ds)
            seed = ds.attrs.get("seed")
            rows.append({"substrate": s, "seed": np.nan if seed is None else int(seed),
                         "n_distances": nd, "distance_mean_um": md, "distance_m2_um2": m2d,
                         "n_angles": na, "angle_mean_deg": ma, "angle_m2_deg2": m2a,
                         "diameter_border_um": float(sample["diameters"][0]),
                         "n_cells_t0": int(sample["counts"][0]),
                         "diameter_config_um": float(params.get("diameter", np.nan)),
                         "n_cells_config": params.get("n_cells", np.nan)})
    return pd.DataFrame(rows, columns=SEEDING_COLUMNS)


def _pooled_fit(n, mean, m2) -> tuple[float, float, int]:
    """The normal fit (maximum likelihood: the mean and the sd with ddof = 0, as
    ``scipy.stats.norm.fit``) of the pooled samples of several runs, from each run's count, mean
    and sum of squared deviations (Chan's pairwise combination: no cancellation)."""
    n, mean, m2 = (np.asarray(a, float) for a in (n, mean, m2))
    keep = n > 0
    n, mean, m2 = n[keep], mean[keep], m2[keep]
    total = int(n.sum())
    if total < 2:
        return float("nan"), float("nan"), total
    mu = float((n * mean).sum() / total)
    ss = float(m2.sum() + (n * (mean - mu) ** 2).sum())
    return mu, float(np.sqrt(ss / total)), total


def table1_from_seeding(seeding: pd.DataFrame, paper: Mapping | None = None) -> pd.DataFrame:
    """Table 1 (``TABLE1_COLUMNS``) of the runs of a per-run seeding table (``seeding_runs``, or
    any subset of its rows): per substrate (``substrate_order``), the pooled distance and angle fits,
    the border diameter's mean and sd over runs, the mean cell count at t = 0, beside the paper's
    values (``paper`` as for ``table1``)."""
    if seeding is None or seeding.empty:
        raise ValueError("table1_from_seeding: no runs given")
    paper = paper or {}
    rows = []
    for s in substrate_order(seeding["substrate"].astype(str)):
        g = seeding[seeding["substrate"].astype(str) == s]
        ref = paper.get(s) or {}
        d_mu, d_sd, nd = _pooled_fit(g["n_distances"], g["distance_mean_um"], g["distance_m2_um2"])
        a_mu, a_sd, na = _pooled_fit(g["n_angles"], g["angle_mean_deg"], g["angle_m2_deg2"])
        diam = g["diameter_border_um"].to_numpy(float)
        diam = diam[np.isfinite(diam)]
        first = g.iloc[0]
        rows.append({
            "substrate": s,
            "n_seeds": len(g),
            "diameter_config_um": float(first["diameter_config_um"]),
            "diameter_border_um": float(diam.mean()) if len(diam) else np.nan,
            "diameter_border_sd_um": float(diam.std(ddof=1)) if len(diam) > 1 else np.nan,
            "diameter_paper_um": ref.get("diameter_um"),
            "n_cells_t0": float(g["n_cells_t0"].to_numpy(float).mean()),
            "n_cells_config": first["n_cells_config"],
            "n_cells_paper": ref.get("n_cells"),
            "distance_mean_um": d_mu, "distance_sd_um": d_sd,
            "distance_mean_paper_um": ref.get("distance_mean_um"),
            "distance_sd_paper_um": ref.get("distance_sd_um"),
            "angle_mean_deg": a_mu, "angle_sd_deg": a_sd,
            "angle_mean_paper_deg": ref.get("angle_mean_deg"),
            "angle_sd_paper_deg": ref.get("angle_sd_deg"),
            "n_distances": nd, "n_angles": na,
        })
    return pd.DataFrame(rows, columns=TABLE1_COLUMNS)


def table1(runs, paper: Mapping | None = None, r_cut: float | None = None) -> pd.DataFrame:
    """Table 1 of the runs: per substrate (`substrate_order`), the model's seeding at t = 0
    beside the paper's, one row each with the columns of TABLE1_COLUMNS.

    runs: {substrate: [run .nc paths or Datasets, one per seed]}, or a flat list of runs
    (grouped by their ``substrate`` attribute). paper: {substrate: {diameter_um, n_cells,
    distance_mean_um, distance_sd_um, angle_mean_deg, angle_sd_deg}} (Table 1 of the paper;
    missing values are left empty). r_cut: sector-neighbour cutoff (um); default the first run's
    ``params`` r_cut, else 35. Distances and angles are pooled over seeds and fitted with a
    normal (maximum likelihood); the diameter is that of the border polygon's area, mean and sd
    over seeds; n_cells_t0 is the mean cell count at t = 0. The same as
    ``table1_from_seeding(seeding_runs(runs, r_cut), paper)``, which is how it is computed.
    """
    return table1_from_seeding(seeding_runs(runs, r_cut), paper)
