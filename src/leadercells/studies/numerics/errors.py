"""Error metrics of the numerics study: pathwise (same noise path) and statistical (ensembles)
errors, the observed order of a scheme and the Pareto front of cost against error."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np


def pathwise_error(x: np.ndarray, x_ref: np.ndarray) -> float:
    """RMS over cells of |x_i - x_ref_i| (same cells, same order), in the units of x.

    x, x_ref: (N, 2). NaN if either has non-finite entries or the shapes differ.
    """
    x, x_ref = np.asarray(x, float), np.asarray(x_ref, float)
    if x.shape != x_ref.shape or not (np.isfinite(x).all() and np.isfinite(x_ref).all()):
        return float("nan")
    return float(np.sqrt(np.mean(np.sum((x - x_ref) ** 2, axis=-1))))


def pathwise_error_stats(x: np.ndarray, x_ref: np.ndarray, jump: float = 1.0) -> dict:
    """rms (`pathwise_error`), median and max over cells of |x_i - x_ref_i|, and n_jump: the
    cells off by more than `jump` (the few cells whose discontinuous force events, a neighbour
    crossing r_cut or switching sector, fell on a different step). NaN if not comparable."""
    x, x_ref = np.asarray(x, float), np.asarray(x_ref, float)
    rms = pathwise_error(x, x_ref)
    if not np.isfinite(rms):
        return {"rms": np.nan, "median": np.nan, "max": np.nan, "n_jump": np.nan}
    e = np.sqrt(np.sum((x - x_ref) ** 2, axis=-1))
    return {"rms": rms, "median": float(np.median(e)), "max": float(e.max(initial=0.0)),
            "n_jump": int((e > jump).sum())}


def statistical_error(values: Sequence[float], reference: Sequence[float],
                      significance: float = 0.05, n_tests: int = 1) -> dict:
    """One measurement of a setting against the reference ensemble (values over seeds).

    error = |mean - mean_ref| / sd_ref (the difference in units of the reference's seed-to-seed
    spread); resolution = the standard error of that ratio, sqrt(1/n_ref + sd^2 / (sd_ref^2 n))
    (about sqrt(2/n) for equal spreads); z = (mean - mean_ref) / sqrt(sd_ref^2/n_ref + sd^2/n);
    consistent = |z| <= the two-sided normal bound at significance / n_tests (Bonferroni).
    Non-finite values are dropped. If sd_ref = 0 the pooled sd of both sides is the unit; if both
    are 0, error 0 when the means agree and inf otherwise.
    """
    from scipy.stats import norm

    a = np.asarray([v for v in values if np.isfinite(v)], float)
    b = np.asarray([v for v in reference if np.isfinite(v)], float)
    out = {"n": len(a), "n_ref": len(b), "mean": np.nan, "mean_ref": np.nan, "sd_ref": np.nan,
           "error": np.nan, "resolution": np.nan, "z": np.nan, "consistent": False}
    if len(a) < 1 or len(b) < 2:
        return out
    ma, mb = a.mean(), b.mean()
    sa = a.std(ddof=1) if len(a) > 1 else 0.0
    sb = b.std(ddof=1)
    diff = ma - mb
    se = math.sqrt(sb ** 2 / len(b) + sa ** 2 / len(a))
    zcrit = norm.ppf(1 - significance / (2 * max(1, n_tests)))
    scale = sb if sb > 0 else math.sqrt((sb ** 2 + sa ** 2) / 2)   # pooled if sd_ref = 0
    if scale > 0:
        err, res = abs(diff) / scale, se / scale
    else:
        err, res = (0.0 if diff == 0 else math.inf), 0.0
    z = diff / se if se > 0 else (0.0 if diff == 0 else math.copysign(math.inf, diff))
    out.update(mean=ma, mean_ref=mb, sd_ref=sb, error=err, resolution=res, z=z,
               consistent=bool(abs(z) <= zcrit))
    return out


def observed_order(dt: Sequence[float], error: Sequence[float]) -> tuple[float, float, int]:
    """Least-squares slope p and prefactor C of log error = log C + p log dt.

    Non-finite and non-positive errors are dropped. Returns (p, C, points used); NaN with fewer
    than two points.
    """
    dt, e = np.asarray(dt, float), np.asarray(error, float)
    ok = np.isfinite(dt) & np.isfinite(e) & (e > 0) & (dt > 0)
    if ok.sum() < 2 or np.unique(dt[ok]).size < 2:
        return float("nan"), float("nan"), int(ok.sum())
    p, logc = np.polyfit(np.log(dt[ok]), np.log(e[ok]), 1)
    return float(p), float(np.exp(logc)), int(ok.sum())


def pareto_front(cost: Sequence[float], error: Sequence[float]) -> np.ndarray:
    """Boolean mask of the points no other point beats on both cost and error (both minimised).

    A point is dominated if another is <= on both and < on one. Non-finite points are never on
    the front.
    """
    c, e = np.asarray(cost, float), np.asarray(error, float)
    ok = np.isfinite(c) & np.isfinite(e)
    front = np.zeros(len(c), dtype=bool)
    for i in np.flatnonzero(ok):
        others = ok.copy()
        others[i] = False
        dominated = others & (c <= c[i]) & (e <= e[i]) & ((c < c[i]) | (e < e[i]))
        front[i] = not dominated.any()
    return front

