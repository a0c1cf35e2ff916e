"""The sheet's front and flow as the finger measure reads them (docs/morphology.md): array
functions on one frame, positions um, velocities um/h.

* ``roughness``: w = sd of r(theta) and the dominant Fourier mode of the outline;
* ``velocity_correlation_length``: the length over which the velocity fluctuations left after the
  radial expansion stay correlated (1/e of the correlation function).
"""

from __future__ import annotations

import numpy as np

from ..geometry import polygon_area
from .finger_measure import resample_loop
from .morphology import loop_array, polygon_centroid


def roughness(loop_xy, max_mode: int = 32, spacing: float = 0.5) -> dict:
    """The front's roughness: w (um) = sd of r(theta), r about the area centroid, and its dominant
    Fourier mode k in 2..max_mode (the largest 2 |c_k| / c_0, with c_k = (1/2 pi) integral of
    r exp(-i k theta) dtheta along the outline, as ``morphology.facet_measure``; mode 1 is the
    centroid's offset, 0 there). Averages over theta run along the outline resampled every
    `spacing` um (a stretch that turns back counts with its sign). Returns w, mode, mode_amp;
    NaN for fewer than 3 vertices, and where the outline does not wind once round its centroid
    (a crescent: r(theta) is not defined there)."""
    a = loop_array(loop_xy)
    nan = {"w": float("nan"), "mode": float("nan"), "mode_amp": float("nan")}
    if len(a) < 3 or polygon_area(a) <= 0:
        return nan
    pts, _, _ = resample_loop(a, spacing)
    c = polygon_centroid(a)
    p = np.vstack([pts, pts[:1]]) - c
    theta = np.unwrap(np.arctan2(p[:, 1], p[:, 0]))
    dth = np.diff(theta)
    rr = np.hypot(p[:, 0], p[:, 1])
    mid_r, mid_t = 0.5 * (rr[1:] + rr[:-1]), 0.5 * (theta[1:] + theta[:-1])
    total = dth.sum()
    if abs(total) < np.pi:              # winding number 0: the centroid lies outside the outline
        return nan
    mean_r = np.sum(mid_r * dth) / total
    var = np.sum((mid_r - mean_r) ** 2 * dth) / total
    k = np.arange(2, max_mode + 1)
    ck = np.abs((mid_r[None, :] * np.exp(-1j * k[:, None] * mid_t[None, :]) * dth).sum(axis=1))
    j = int(np.argmax(ck))
    return {"w": float(np.sqrt(max(var, 0.0))), "mode": int(k[j]),
            "mode_amp": float(2.0 * ck[j] / abs(np.sum(mid_r * dth)))}


def velocity_correlation_length(xy, v, centre, bin_width: float = 16.0,
                                r_max: float | None = None) -> dict:
    """The velocity correlation length (um) of a field: points xy (K, 2) um (PIV bins), velocities
    v (K, 2) um/h, the sheet's centre (2,) um.

    The radial expansion is subtracted first: the radial velocity's least-squares quadratic in r
    (v_r = c0 + c1 r + c2 r^2, r about `centre`) along r_hat, then the mean of what is left (a
    drift). C(R) = <dv_i . dv_j> over the pairs whose distance falls in the bin
    [R_k - w/2, R_k + w/2), R_k = k w, w = `bin_width`, divided by <dv . dv>, and placed at the
    pairs' mean distance (on a grid of bins the diagonal pairs pull it above R_k); C = 1 at 0.
    The length is where C first falls below 1/e (linear between bins), NaN if it never does
    within r_max (default: half the field's largest extent). Returns length, R (um, the bins' mean
    pair distance), C, pairs (per bin)."""
    from scipy.spatial import cKDTree

    xy = np.asarray(xy, float).reshape(-1, 2)
    v = np.asarray(v, float).reshape(-1, 2)
    ok = np.isfinite(xy).all(axis=1) & np.isfinite(v).all(axis=1)
    xy, v = xy[ok], v[ok]
    out = {"length": float("nan"), "R": np.zeros(0), "C": np.zeros(0), "pairs": np.zeros(0)}
    if len(xy) < 4:
        return out
    rel = xy - np.asarray(centre, float).reshape(2)
    rad = np.hypot(rel[:, 0], rel[:, 1])
    rhat = np.divide(rel, rad[:, None], out=np.zeros_like(rel), where=rad[:, None] > 0)
    vr = np.einsum("ij,ij->i", v, rhat)
    basis = np.column_stack([np.ones_like(rad), rad, rad ** 2])
    coef = np.linalg.lstsq(basis, vr, rcond=None)[0]
    dv = v - (basis @ coef)[:, None] * rhat
    dv -= dv.mean(axis=0)
    var = float(np.einsum("ij,ij->", dv, dv) / len(dv))
    if not var > 0:
        return out
    if r_max is None:
        r_max = 0.5 * float(np.ptp(xy, axis=0).max())
    pairs = cKDTree(xy).query_pairs(r_max, output_type="ndarray")
    dist = np.hypot(*(xy[pairs[:, 0]] - xy[pairs[:, 1]]).T)
    prod = np.einsum("ij,ij->i", dv[pairs[:, 0]], dv[pairs[:, 1]])
    nb = int(np.floor(r_max / bin_width - 0.5)) + 1
    k = np.floor(dist / bin_width + 0.5).astype(int)
    keep = (k >= 1) & (k < nb)
    cnt = np.bincount(k[keep], minlength=nb)
    tot = np.bincount(k[keep], prod[keep], minlength=nb)
    R = np.divide(np.bincount(k[keep], dist[keep], minlength=nb), cnt,
                  out=bin_width * np.arange(nb, dtype=float), where=cnt > 0)
    C = np.divide(tot, cnt * var, out=np.full(nb, np.nan), where=cnt > 0)
    R[0], C[0], cnt[0] = 0.0, 1.0, len(dv)
    target = np.exp(-1.0)
    below = np.flatnonzero(C[1:] < target) + 1
    length = float("nan")
    if below.size:
        j = int(below[0])
        c0, c1 = C[j - 1], C[j]
        length = float(R[j - 1] + (c0 - target) / (c0 - c1) * (R[j] - R[j - 1]))
    return {"length": length, "R": R, "C": C, "pairs": cnt}
