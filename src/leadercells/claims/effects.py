"""The standardised effects the claims' margins are made of (``claims.margins``, by kind in
``claims.kinds``): on summary tables, in units of the pooled within-group standard deviation.

* `highest(df, value, top)`: min over the other groups of d(top, other);
* `order(df, value, [g1, g2, g3])`: min of d(g1, g2), d(g2, g3) (g1 > g2 > g3);
* `similar(df, value, (a, b), tolerance)`: tolerance - |d(a, b)|;
* `flat(df, value, x, tolerance)`: tolerance - (largest - smallest level mean) / pooled sd;
* `slope(df, value, x)`: the fitted change across the sweep over the pooled sd;

with d(a, b) = (mean a - mean b) / pooled sd of a and b; with `alpha`, each its lower confidence
bound at level 1 - alpha (``claims.margins`` says how).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from itertools import pairwise

import numpy as np
import pandas as pd

__all__ = ["flat", "highest", "order", "pooled_sd", "similar", "slope", "standardised_difference"]

def _groups(df: pd.DataFrame, group: str, value: str) -> dict:
    """level (as text) -> finite values of `value`."""
    y = pd.to_numeric(df[value], errors="coerce")
    out = {}
    for level, v in y.groupby(df[group].astype(str)):
        v = v.to_numpy(float)
        out[level] = v[np.isfinite(v)]
    return out


def pooled_sd(groups: Sequence[np.ndarray]) -> float:
    """sqrt(sum (n_i - 1) s_i^2 / sum (n_i - 1)): the within-group sd of a t-test or an ANOVA.
    NaN if a group has fewer than two values."""
    if not groups or any(len(g) < 2 for g in groups):
        return float("nan")
    ss = sum(float(np.sum((g - g.mean()) ** 2)) for g in groups)
    return math.sqrt(ss / sum(len(g) - 1 for g in groups))


def _ratio(diff: float, sd: float) -> float:
    if not (np.isfinite(diff) and np.isfinite(sd)):
        return float("nan")
    if sd == 0:
        return 0.0 if diff == 0 else math.copysign(math.inf, diff)
    return diff / sd


def _level(groups: dict, level) -> np.ndarray:
    return groups.get(str(level), np.empty(0))


def _t(alpha: float | None, df: int) -> float:
    """The one-sided t quantile t(1 - alpha, df) (0 without alpha: the point estimate)."""
    if alpha is None:
        return 0.0
    from scipy.stats import t

    return float(t.ppf(1.0 - float(alpha), df))


def _difference(g: dict, a, b) -> tuple[float, float, int]:
    """(d, se, df) of levels a and b: d = (mean a - mean b) / pooled sd, se = sqrt(1/na + 1/nb)
    (d's standard error in sd units), df = na + nb - 2. d NaN with fewer than two runs a side."""
    va, vb = _level(g, a), _level(g, b)
    if len(va) < 2 or len(vb) < 2:
        return float("nan"), float("nan"), 0
    d = _ratio(float(va.mean() - vb.mean()), pooled_sd([va, vb]))
    return d, math.sqrt(1.0 / len(va) + 1.0 / len(vb)), len(va) + len(vb) - 2


def standardised_difference(df: pd.DataFrame, value: str, a, b, group: str = "substrate",
                            alpha: float | None = None) -> float:
    """(mean of a - mean of b) / pooled sd of a and b; with `alpha`, its lower confidence bound
    d - t(1 - alpha, na + nb - 2) sqrt(1/na + 1/nb)."""
    d, se, dof = _difference(_groups(df, group, value), a, b)
    if not np.isfinite(d) or alpha is None:
        return d
    return d - _t(alpha, dof) * se


def highest(df: pd.DataFrame, value: str, top, others: Sequence | None = None,
            group: str = "substrate", alpha: float | None = None) -> float:
    """min over `others` (default: every other level) of d(top, other) (or its lower bound)."""
    levels = list(_groups(df, group, value)) if others is None else [str(o) for o in others]
    rest = [lv for lv in levels if lv != str(top)]
    if not rest:
        return float("nan")
    return min(standardised_difference(df, value, top, o, group, alpha) for o in rest)


def order(df: pd.DataFrame, value: str, levels: Sequence, group: str = "substrate",
          alpha: float | None = None) -> float:
    """min over consecutive pairs of d(levels[i], levels[i + 1]) (or its lower bound): positive
    iff the means fall in the order given."""
    return min(standardised_difference(df, value, a, b, group, alpha)
               for a, b in pairwise(levels))


def similar(df: pd.DataFrame, value: str, pair: Sequence, tolerance: float,
            group: str = "substrate", alpha: float | None = None) -> float:
    """tolerance - |d(a, b)|: positive while the pair differs by less than `tolerance` pooled sd;
    with `alpha`, tolerance - (|d| + t se): positive iff the 1 - 2 alpha interval of d lies
    within +-tolerance (equivalence by two one-sided tests)."""
    d, se, dof = _difference(_groups(df, group, value), pair[0], pair[1])
    spread = abs(d) + (_t(alpha, dof) * se if alpha is not None and np.isfinite(d) else 0.0)
    return float(tolerance) - spread


def _sweep(df: pd.DataFrame, value: str, x: str):
    g = _groups(df.assign(**{x: pd.to_numeric(df[x])}), x, value)
    return g, pooled_sd(list(g.values()))


def flat(df: pd.DataFrame, value: str, x: str, tolerance: float,
         alpha: float | None = None) -> float:
    """tolerance - (largest - smallest mean over the levels of x) / pooled sd over the levels;
    with `alpha`, the spread plus t(1 - alpha, N - k) sqrt(1/n_max + 1/n_min) (the equivalence
    reading of `similar`, applied to the two extreme levels; k levels, N runs)."""
    g, sd = _sweep(df, value, x)
    if len(g) < 2 or not np.isfinite(sd):
        return float("nan")
    groups = list(g.values())
    means = [v.mean() for v in groups]
    spread = _ratio(float(max(means) - min(means)), sd)
    if alpha is not None and np.isfinite(spread):
        hi, lo = groups[int(np.argmax(means))], groups[int(np.argmin(means))]
        dof = sum(len(v) for v in groups) - len(groups)
        spread += _t(alpha, dof) * math.sqrt(1.0 / len(hi) + 1.0 / len(lo))
    return float(tolerance) - spread


def slope(df: pd.DataFrame, value: str, x: str, alpha: float | None = None) -> float:
    """Least-squares slope of `value` on `x` times (max x - min x), over the pooled sd of the
    levels: the fitted change across the sweep in sd units (positive: rises with x). With
    `alpha`, minus t(1 - alpha, N - k) times its standard error, range / sqrt(sum (x - mean x)^2)
    in the same units."""
    g, sd = _sweep(df, value, x)
    xs = pd.to_numeric(df[x]).to_numpy(float)
    ys = pd.to_numeric(df[value], errors="coerce").to_numpy(float)
    ok = np.isfinite(xs) & np.isfinite(ys)
    if len(g) < 2 or not np.isfinite(sd) or np.ptp(xs[ok]) == 0:
        return float("nan")
    b = np.polyfit(xs[ok], ys[ok], 1)[0]
    change = _ratio(float(b * np.ptp(xs[ok])), sd)
    if alpha is None or not np.isfinite(change):
        return change
    sxx = float(np.sum((xs[ok] - xs[ok].mean()) ** 2))
    dof = int(ok.sum()) - len(g)
    return change - _t(alpha, dof) * float(np.ptp(xs[ok])) / math.sqrt(sxx)
