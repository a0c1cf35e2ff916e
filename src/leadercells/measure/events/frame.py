"""The event frame: maps of the sheet's fields around a sample cell, rotated so that its outward
direction points up (docs/events.md, "Maps around an event")."""

from __future__ import annotations

import numpy as np

from ...geometry import outward_normals
from ..fields import piv_frames, sheet_fields
from .config import map_axis
from .detect import tracked
from .runfile import RunArrays

#: the fields sampled into maps (``border_distance`` only where an onset needs it)
SAMPLED = ("order", "divergence", "vorticity", "density_rel", "vx", "vy", "border_distance")


def event_frame(centre, up, axis: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Lab positions of the event-frame map points.

    ``centre`` (2,) um, ``up`` (2,) the outward direction (normalised here), ``axis`` (n,) um the
    u and v coordinates. v runs along ``up``, u across it (u = v rotated by -90 degrees, so with
    up = +y, u = +x). Returns ``(points (n, n, 2) um indexed [v, u], e_u (2,), e_v (2,))``."""
    e_v = np.asarray(up, float) / np.hypot(*up)
    e_u = np.array([e_v[1], -e_v[0]])
    U, V = np.meshgrid(axis, axis)
    pts = np.asarray(centre, float) + U[..., None] * e_u + V[..., None] * e_v
    return pts, e_u, e_v


def sample_bins(field: np.ndarray, origin, grid: float, points: np.ndarray) -> np.ndarray:
    """Value of the bin of ``field`` (..., ny, nx) (side ``grid`` um, lower-left corner ``origin``)
    containing each of ``points`` (P..., 2) um; NaN outside the grid or for non-finite points.
    Returns shape (..., P...): the field's leading axes, then the points' shape."""
    field = np.asarray(field)
    ny, nx = field.shape[-2:]
    with np.errstate(invalid="ignore"):
        colf = np.floor((points[..., 0] - origin[0]) / grid)
        rowf = np.floor((points[..., 1] - origin[1]) / grid)
    inside = (rowf >= 0) & (rowf < ny) & (colf >= 0) & (colf < nx)
    row, col = np.where(inside, rowf, 0).astype(np.int64), np.where(inside, colf, 0).astype(np.int64)
    out = field[..., row, col].astype(np.float64)
    out[..., ~inside] = np.nan
    return out


def outward_directions(f: dict, centre) -> np.ndarray:
    """Outward unit direction (M, 2) of each alive cell of frame dict ``f``: the border loop's
    outward normal for a cell on the loop, r_hat from the sheet's ``centre`` for any other cell
    (a cell at the centre gets NaN)."""
    xy, rank = f["xy"], np.asarray(f["border_rank"])
    r = xy - np.asarray(centre, float)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = r / np.hypot(r[:, 0], r[:, 1])[:, None]
    on = np.flatnonzero(rank >= 0)
    if on.size >= 3:
        order = on[np.argsort(rank[on], kind="stable")]
        out[order] = outward_normals(xy[order])
    return out


def cell_flow(f0: dict, f1: dict) -> tuple[np.ndarray, np.ndarray]:
    """Each cell present in both PIV frames (matched by id): the midpoint of its displacement
    (K, 2) um and its velocity (K, 2) um/h over the two frames' time apart."""
    common, i0, i1 = np.intersect1d(f0["ids"], f1["ids"], assume_unique=True, return_indices=True)
    dt = float(f1["time"] - f0["time"])
    a, b = f0["xy"][i0], f1["xy"][i1]
    return 0.5 * (a + b), (b - a) / dt


def frame_data(run: RunArrays, k: int, cfg: dict, border_distance: bool = True) -> dict:
    """What every sample at frame ``k`` reads: ``fields`` (``fields.sheet_fields`` on the PIV grid,
    ``border_distance`` only if asked), ``frame`` (the frame dict of ``RunArrays.frame``),
    ``outward`` (M, 2) the outward direction of each alive cell (``outward_directions``),
    ``follower`` (M,) bool (alive cells neither on the border loop nor detached), ``density_rel``
    (M,) the per-cell relative density (``fields.relative_density``) and ``flow`` (midpoints,
    velocities) of the cells over the PIV window (``cell_flow``)."""
    i0, i1 = piv_frames(run.times, float(run.times[k]), cfg["piv_interval"])
    f0, f1, f = run.frame(i0), run.frame(i1), run.frame(k)
    fields = sheet_fields(f0, f1, f, cfg["piv_grid"], run.rho0, run.r_cut, border_distance)
    return {"fields": fields, "frame": f, "outward": outward_directions(f, fields["centre"]),
            "follower": (f["border_rank"] < 0) & ~f["detached"],
            "density_rel": fields["density_rel_cells"], "flow": cell_flow(f0, f1)}


def sample_frame(run: RunArrays, fd: dict, k: int, cols, cfg: dict, kids: dict):
    """The maps of the samples of cell columns ``cols`` (R,) at frame ``k`` (frame data ``fd``):
    centred on the mean position of each sample's ``tracked`` cells, v along their mean outward
    direction. Returns ``(maps (F, R, n, n) of SAMPLED, centre (R, 2) um, e_v (R, 2))``; the
    velocity maps are the components along u and along v (um/h); NaN beyond ``map_radius``."""
    axis = map_axis(cfg)
    U, V = np.meshgrid(axis, axis)
    outside = np.hypot(U, V) > cfg["map_radius"] + 1e-9
    f, fields = fd["frame"], fd["fields"]
    pos = np.full(run.ids.size, -1)
    pos[f["cols"]] = np.arange(f["cols"].size)
    alive = run.alive
    R = len(cols)
    centre, up = np.full((R, 2), np.nan), np.full((R, 2), np.nan)
    for r, c in enumerate(cols):
        cells = pos[tracked(int(c), int(k), alive, run.parent, kids)]
        if cells.size:
            centre[r], up[r] = f["xy"][cells].mean(axis=0), fd["outward"][cells].mean(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        e_v = up / np.hypot(up[:, 0], up[:, 1])[:, None]
    e_u = np.column_stack([e_v[:, 1], -e_v[:, 0]])
    pts = (centre[:, None, None, :] + U[None, ..., None] * e_u[:, None, None, :]
           + V[None, ..., None] * e_v[:, None, None, :])           # (R, n, n, 2)
    stack = np.stack([fields[name] for name in SAMPLED])         # (F, ny, nx)
    got = sample_bins(stack, fields["origin"], cfg["piv_grid"], pts)  # (F, R, n, n)
    iu, iv = SAMPLED.index("vx"), SAMPLED.index("vy")
    vx, vy = got[iu].copy(), got[iv]
    got[iu] = vx * e_u[:, 0, None, None] + vy * e_u[:, 1, None, None]
    got[iv] = vx * e_v[:, 0, None, None] + vy * e_v[:, 1, None, None]
    got[:, :, outside] = np.nan
    return got, centre, e_v


def sample_maps(run: RunArrays, samples, cfg: dict) -> dict:
    """Maps (S, n, n) float32 indexed [sample, v, u] of every field of ``SAMPLED`` for the rows of
    ``samples`` (columns ``event``, ``col``: the cell column, ``frame``), as ``sample_frame``
    makes them. ``border_distance`` is computed only at frames with an onset sample."""
    from .detect import children

    n = map_axis(cfg).size
    maps = np.full((len(SAMPLED), len(samples), n, n), np.nan, dtype=np.float32)
    if len(samples):
        kids = children(run.parent)
        cols, onset = samples["col"].to_numpy(int), (samples["event"] == "onset").to_numpy()
        for k, idx in samples.groupby("frame").indices.items():
            fd = frame_data(run, int(k), cfg, bool(onset[idx].any()))
            maps[:, idx] = sample_frame(run, fd, int(k), cols[idx], cfg, kids)[0]
    return dict(zip(SAMPLED, maps))
