"""The numbers each sample gives (docs/events.md, "The event table"): means of its maps over parts
of the map disc, and two that read the cells themselves: the followers' density directly behind
the cell and the divergence of the cells' own displacements around it. Plain arrays in, plain
numbers out; the known-answer tests are in tests/measure/events/."""

from __future__ import annotations

import numpy as np

from ..fields import linear_flow

#: per-sample numbers of the maps, by event type
MAP_QUANTITIES = {"onset": ("order_100um", "order_edge", "order_interior", "density_behind"),
                  "division": ("divergence_site", "divergence_ring")}
#: per-sample numbers read from the cells, by event type
CELL_QUANTITIES = {"onset": ("follower_density_behind",), "division": ("divergence_cells",)}
#: per-event numbers over its lags, by event type: the change of the followers' density from the
#: earliest onset lag to the onset (on the lag-0 row), and whether the divergence at the site is
#: negative at every lag before the division (on the row of the last lag before it)
DERIVED = {"onset": ("follower_density_change",), "division": ("dip_site", "dip_cells")}


def quantities(event: str) -> tuple[str, ...]:
    """Every per-sample number of an event type, in table order."""
    return MAP_QUANTITIES[event] + CELL_QUANTITIES[event] + DERIVED[event]


def disc_mean(values: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Mean of the finite ``values`` (S, n, n) where ``mask`` ((n, n) or (S, n, n)) holds, per
    sample (S,); NaN for a sample without any."""
    ok = mask & np.isfinite(values)
    n = ok.sum(axis=(1, 2))
    s = np.where(ok, values, 0.0).sum(axis=(1, 2))
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(n > 0, s / n, np.nan)


def map_quantities(maps: dict, axis: np.ndarray, cfg: dict) -> dict:
    """The ``MAP_QUANTITIES`` of maps (S, n, n) indexed [sample, v, u] (v up = outward):

    order_100um: the order parameter over the map disc; order_edge / order_interior: over the disc
    points whose bin lies within / farther than ``edge_width`` of the border polyline;
    density_behind: the grid's relative density over the half-disc behind (v < 0);
    divergence_site / divergence_ring: the divergence within ``site_radius`` of the centre / over
    the rest of the disc."""
    U, V = np.meshgrid(axis, axis)
    r = np.hypot(U, V)
    disc = r <= cfg["map_radius"] + 1e-9
    site = r <= cfg["site_radius"] + 1e-9
    dist = maps["border_distance"]
    return {"order_100um": disc_mean(maps["order"], disc),
            "order_edge": disc_mean(maps["order"], disc & (dist <= cfg["edge_width"])),
            "order_interior": disc_mean(maps["order"], disc & (dist > cfg["edge_width"])),
            "density_behind": disc_mean(maps["density_rel"], disc & (V < 0)),
            "divergence_site": disc_mean(maps["divergence"], site),
            "divergence_ring": disc_mean(maps["divergence"], disc & ~site)}


def follower_density_behind(xy, density_rel, follower, centre, e_v, width: float,
                            depth: float):
    """Mean relative density of the followers in the strip directly behind a cell.

    ``xy`` (M, 2) um, ``density_rel`` (M,), ``follower`` (M,) bool of the frame's cells; the cell
    at ``centre`` (2,) um with outward unit direction ``e_v`` (2,). The strip runs along the inward
    normal: -depth <= v < 0 and |u| <= width / 2 (u across e_v). NaN if it holds no follower with
    a density (or the centre or direction is not finite). Returns a float; with ``centre`` and
    ``e_v`` (R, 2), the R cells at once, (R,)."""
    centre, e_v = np.asarray(centre, float), np.asarray(e_v, float)
    one = centre.ndim == 1
    centre, e_v = centre.reshape(-1, 2), e_v.reshape(-1, 2)
    d = np.asarray(xy, float).reshape(-1, 2)[None, :, :] - centre[:, None, :]    # (R, M, 2)
    v = d[..., 0] * e_v[:, None, 0] + d[..., 1] * e_v[:, None, 1]
    u = d[..., 0] * e_v[:, None, 1] - d[..., 1] * e_v[:, None, 0]
    rho = np.asarray(density_rel, float).ravel()
    with np.errstate(invalid="ignore"):
        inside = (np.asarray(follower, bool) & np.isfinite(rho))[None, :] & (v < 0) \
            & (v >= -depth) & (np.abs(u) <= 0.5 * width)
    inside &= (np.isfinite(centre).all(axis=1) & np.isfinite(e_v).all(axis=1))[:, None]
    out = np.array([rho[row].mean() if row.any() else np.nan for row in inside])   # as one cell
    return float(out[0]) if one else out


def in_strip_behind(xy, centre, e_v, width: float, depth: float) -> np.ndarray:
    """(M,) bool: the points ``xy`` (M, 2) um in the strip directly behind a cell at ``centre``
    (2,) um with outward unit direction ``e_v`` (2,): -depth <= v < 0 and |u| <= width / 2, v
    along e_v, u across it (the strip of ``follower_density_behind``)."""
    d = np.asarray(xy, float).reshape(-1, 2) - np.asarray(centre, float)
    e = np.asarray(e_v, float)
    v = d[:, 0] * e[0] + d[:, 1] * e[1]
    u = d[:, 0] * e[1] - d[:, 1] * e[0]
    return (v < 0) & (v >= -depth) & (np.abs(u) <= 0.5 * width)


def local_divergence(mid, vel, centre, radius: float) -> float:
    """Grid-free divergence (1/h) at ``centre`` (2,) um: the trace of the velocity gradient of the
    linear field v = a + A (x - centre) fitted by least squares to the cells whose displacement
    midpoints ``mid`` (K, 2) um lie within ``radius`` um, with velocities ``vel`` (K, 2) um/h
    (``linear_flow``). NaN with fewer than 3 cells or cells on a line."""
    if not np.isfinite(centre).all():
        return float("nan")
    mid = np.asarray(mid, float)
    near = np.hypot(*(mid - np.asarray(centre, float)).T) <= radius
    grad = linear_flow(mid[near], np.asarray(vel, float)[near], centre)
    return float(np.trace(grad)) if grad is not None else float("nan")


def region_order(order: np.ndarray, border_distance: np.ndarray, inside: np.ndarray,
                 edge_width: float, deep: float) -> dict:
    """Sheet-wide means of an order-parameter grid (ny, nx) over its bins inside the sheet
    (``inside`` bool, bins with a finite ``border_distance`` um): ``order_edge`` within
    ``edge_width`` of the border, ``order_deep`` farther than ``deep``, ``order_sheet`` all."""
    ok = inside & np.isfinite(order) & np.isfinite(border_distance)

    def mean(mask):
        m = ok & mask
        return float(order[m].mean()) if m.any() else float("nan")

    return {"order_edge": mean(border_distance <= edge_width),
            "order_deep": mean(border_distance > deep), "order_sheet": mean(np.ones_like(ok))}
