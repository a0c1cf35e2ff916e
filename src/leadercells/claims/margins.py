"""The claims' tests as continuous margins, the monolayer's sanity checks as constraints, and the
distance from Table 2: what the calibration minimises (docs/reproduction.md, "Calibration").

Plain functions on summary tables (pandas DataFrames with the columns of
results/<experiment>/summary.csv: `substrate`, the grid keys, the measurements). A margin is
positive where the claim holds and negative where it fails, in units of the pooled within-group
standard deviation of the measurement (the sd a two-sample t-test divides by), so margins of
different measurements add up:

* `highest(df, value, top)`: min over the other groups of d(top, other);
* `order(df, value, [g1, g2, g3])`: min of d(g1, g2), d(g2, g3) (g1 > g2 > g3);
* `similar(df, value, (a, b), tolerance)`: tolerance - |d(a, b)|;
* `flat(df, value, x, tolerance)`: tolerance - (largest - smallest level mean) / pooled sd over
  the levels of `x` (claim 6: leader % across Fcable 100-900);
* `slope(df, value, x)`: the least-squares slope of `value` on `x` times the range of `x`, over the
  pooled sd (claim 5: the area's rise across Fmax 1600-2500),

with d(a, b) = (mean a - mean b) / pooled sd of a and b. `margin(part, tables)` applies the
kind of a claim part of ``claims.definitions`` to its experiment's table. Where the pooled sd is 0, a non-zero
difference is +-inf (clipped by the loss's cap) and a zero one 0; with fewer than two finite values
in a group the margin is NaN, which the loss counts as the worst.

With `alpha` given, each margin is instead its lower confidence bound at level 1 - alpha (the
interval reading the calibration's `held` objective counts): a difference d of two groups of
na and nb runs becomes d - t(1 - alpha, na + nb - 2) sqrt(1/na + 1/nb) (positive iff a one-sided
t-test at alpha says the claimed sign); `similar` and `flat` become equivalence margins
(two one-sided tests, TOST): tolerance - (|d| + t se), positive iff the interval of the
difference lies within +-tolerance; `slope` becomes its fitted change minus t times the
change's standard error. `held_loss` counts the margins that clear 0 and ranks by that count first.

`claims_loss` turns margins into a loss, sum of weight x (cap - margin clipped to [-cap, cap])
(0 when every claim holds by at least its cap), `sanity_constraints` the sanity checks into constraint values
(feasible where <= 0) and `log_distance` measures how far a parameter set moved from Table 2.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from .definitions import KINDS, SANITY_DEFAULTS, SANITY_LIMITS, ClaimPart, claim_part

__all__ = ["KINDS", "claims_loss", "flat", "held_loss", "highest", "log_distance", "margin", "order",
           "pooled_sd", "sanity_constraints", "similar", "slope", "standardised_difference"]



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
               for a, b in zip(levels, levels[1:]))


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


def margin(part: ClaimPart | str, tables: Mapping[str, pd.DataFrame], tolerance: float = 1.0,
           alpha: float | None = None) -> float:
    """The margin of one claim part (a ``claims.definitions.ClaimPart`` or its name, as config
    calibration.loss.claims lists them) on tables = experiment (the part's scene) -> summary
    table; with `alpha`, its lower confidence bound (module docstring)."""
    p = claim_part(part) if isinstance(part, str) else part
    df = tables[p.experiment]
    kind, value = p.kind, p.observable
    if value not in df:                 # no run of the scene measured it (all unstable)
        return float("nan")
    if kind == "highest":
        return highest(df, value, p.top, alpha=alpha)
    if kind == "order":
        return order(df, value, p.order, alpha=alpha)
    if kind == "similar":
        return similar(df, value, p.pair, tolerance, alpha=alpha)
    if kind == "flat":
        return flat(df, value, p.x, tolerance, alpha=alpha)
    if kind == "slope":
        return slope(df, value, p.x, alpha=alpha)
    raise ValueError(f"margin kind {kind!r}: expected one of {', '.join(KINDS)}")


def claims_loss(margins: Mapping[str, float], weights: Mapping[str, float] | None = None,
                caps: Mapping[str, float] | None = None, cap: float = 1.0) -> tuple[float, dict]:
    """sum over margins of weight x (cap - margin clipped to [-cap, cap]), and each term.

    A margin at or above its cap costs nothing (a claim that holds by `cap` pooled sd earns no
    more); one at or below -cap, or NaN (the claim could not be judged), costs 2 x cap x weight, so
    no single claim outweighs the others however badly it fails.
    """
    terms = {}
    for name, m in margins.items():
        c = float((caps or {}).get(name, cap))
        w = float((weights or {}).get(name, 1.0))
        m = -c if math.isnan(m) else min(max(float(m), -c), c)
        terms[name] = w * (c - m)
    return float(sum(terms.values())), terms


def held_loss(bounds: Mapping[str, float], feasible: bool, violation: float = 0.0,
              cap: float = 1.0, floor: float = 10.0) -> tuple[float, int, float]:
    """The `held` objective of margins' lower confidence bounds: (loss, held, tie).

    held: how many bounds clear 0 (the claim's interval excludes failing); tie: the sum of the
    bounds clipped to [-floor, cap] (a NaN, a claim that could not be judged, counts -floor).
    loss = (P - held) + (P cap - tie) / (P (cap + floor)) x 0.999, with P the number of margins:
    the tie term lies in [0, 1), so a trial that holds more claims always ranks first, however
    much more the other gains on the rest; among equal counts the larger sum of margins wins.
    An infeasible trial (a sanity check failed) adds P + 1 + violation / (1 + violation), which
    ranks it behind every feasible one and still orders infeasible trials by how far out they are.
    """
    vals = [float(v) for v in bounds.values()]
    n = len(vals)
    held = sum(1 for v in vals if v > 0)              # NaN compares False: not held
    tie = float(sum(-floor if math.isnan(v) else min(max(v, -floor), cap) for v in vals))
    loss = (n - held) + 0.999 * (n * cap - tie) / (n * (cap + floor)) if n else 0.0
    if not feasible:
        v = max(float(violation), 0.0) if np.isfinite(violation) else 1e12
        loss += n + 1 + v / (1.0 + v)
    return float(loss), int(held), tie


def sanity_constraints(subs: pd.DataFrame, limits: Mapping | None = None,
                       alpha: float | None = None) -> dict:
    """The sanity checks of ``claims.definitions.SANITY_LIMITS`` (limits: config values over
    their defaults) as constraint values, feasible where <= 0, from the per-substrate means of
    the substrates table (as ``variant_scores.sanity`` reads them), one per limit under its
    constraint name:

    a ``min`` bound: the limit - the smallest mean (fingers); a ``max`` bound: the largest mean -
    the limit (off_sheet, psi6, facet); a ``range``: how far the mean of the substrate farthest
    out lies outside it (area; negative inside). A missing column or NaN mean gives +inf
    (infeasible).

    With `alpha`, each substrate's mean is first moved by t(1 - alpha, n - 1) sd / sqrt(n) towards
    its limit: a limit counts as broken only where a one-sided test at alpha says the substrate's
    mean breaks it (the search's few seeds give the benefit of the doubt; the race's last level
    judges on the means themselves).
    """
    key = subs["substrate"].astype(str)
    means = subs.groupby(key).mean(numeric_only=True)
    if alpha is not None:
        from scipy.stats import t as student

        n = subs.groupby(key).size()
        se = subs.groupby(key).std(numeric_only=True, ddof=1).div(np.sqrt(n), axis=0)
        slack = se.mul(student.ppf(1.0 - float(alpha), np.maximum(n - 1, 1)), axis=0).fillna(0.0)
    else:
        slack = means * 0.0

    def col(name, towards):
        if name not in means:
            return np.array([np.nan])
        return (means[name] + towards * slack[name]).to_numpy(float)

    def worst(v, fn):
        return float(fn(v)) if len(v) and np.all(np.isfinite(v)) else math.inf

    lim = {**SANITY_DEFAULTS, **(limits or {})}
    out = {}
    for s in SANITY_LIMITS:
        if s.bound == "min":
            out[s.constraint] = worst(col(s.column, +1), lambda v: float(lim[s.key]) - v.min())
        elif s.bound == "max":
            out[s.constraint] = worst(col(s.column, -1), lambda v: v.max() - float(lim[s.key]))
        else:
            lo, hi = (float(v) for v in lim[s.key])
            top = col(s.column, -1)
            out[s.constraint] = worst(col(s.column, +1),
                                      lambda v: max(lo - v.min(), float(np.max(top)) - hi))
    return out


def log_distance(base: Mapping[str, float], new: Mapping[str, float]) -> float:
    """sqrt(sum over the keys of new of ln(new / base)^2): 0 at Table 2, ln 2 = 0.69 for one value
    doubled or halved. Keys are e.g. (parameter, substrate) pairs; every value must be > 0."""
    s = 0.0
    for k, v in new.items():
        b = base[k]
        if not (b > 0 and v > 0):
            raise ValueError(f"log_distance: {k}: expected positive values, got {b!r} and {v!r}")
        s += math.log(v / b) ** 2
    return math.sqrt(s)
