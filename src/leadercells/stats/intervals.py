"""Tests and intervals beyond the sweeps (``leadercells.stats``): the one-sample t-test
(``one_sample``), the least-squares trend (``trend``), the interval of a t-tested estimate
(``t_interval``), the detectable difference from an interval or a p (``detectable_from_interval``,
``detectable_from_p``) and the seeds at which a test would see an effect (``seeds_to_detect``)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from .sweeps import POWER, detectable_paired, is_constant


def one_sample(values, mu: float = 0.0, alternative: str = "two-sided", alpha: float = 0.05) -> dict:
    """Student's one-sample t-test of mean(values) against ``mu`` (``scipy.stats.ttest_1samp``).

    Returns a dict: n, mean, sd, statistic (t), df, p, min_detectable (the shift of the mean the
    test detects with 80 % power at ``alpha``, ``TTestPower``), ci_low, ci_high (the two-sided
    95 % t interval of the mean), note. Non-finite values are dropped; NaN p (and a note) with
    fewer than 2 values or zero variance."""
    from scipy.stats import ttest_1samp

    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    out = {"n": int(v.size), "mean": float(v.mean()) if v.size else np.nan,
           "sd": float(v.std(ddof=1)) if v.size > 1 else np.nan, "statistic": np.nan,
           "df": np.nan, "p": np.nan, "min_detectable": np.nan, "ci_low": np.nan,
           "ci_high": np.nan, "note": ""}
    if v.size < 2:
        out["note"] = "fewer than 2 values"
    elif is_constant(v):
        out["note"] = "zero variance: t undefined"
    else:
        from scipy.stats import t as t_dist

        res = ttest_1samp(v, mu, alternative=alternative)
        out.update(statistic=float(res.statistic), df=float(v.size - 1), p=float(res.pvalue))
        half = float(t_dist.ppf(0.975, v.size - 1) * out["sd"] / np.sqrt(v.size))
        out.update(ci_low=out["mean"] - half, ci_high=out["mean"] + half)
        a = alpha if alternative == "two-sided" else 2 * alpha
        out["min_detectable"] = detectable_paired(v.size, out["sd"], a)
    return out


def trend(df: pd.DataFrame, x: str, y: str, block: str | None = None, alpha: float = 0.05) -> dict:
    """The least-squares slope of ``df[y]`` on ``df[x]`` and its two-sided t-test.

    block: None (independent runs: y ~ x) or a column whose levels pair the runs (y ~ x + C(block):
    the slope within blocks, as the blocked statistics of a common-random-numbers sweep). Returns a
    dict: n, slope (units of y per unit of x), p, ci_low, ci_high (the slope's 95 % interval),
    significant, note."""
    import statsmodels.api as sm

    cols = [x, y] + ([block] if block else [])
    d = df[cols].copy()
    d[x], d[y] = pd.to_numeric(d[x], errors="coerce"), pd.to_numeric(d[y], errors="coerce")
    d = d[np.isfinite(d[x]) & np.isfinite(d[y])]
    out = {"n": len(d), "slope": np.nan, "p": np.nan, "ci_low": np.nan, "ci_high": np.nan,
           "significant": pd.NA, "note": ""}
    if len(d) < 3 or d[x].nunique() < 2:
        out["note"] = "fewer than 3 values or a single level"
        return out
    if is_constant(d[y].to_numpy()):
        out["note"] = "constant values: slope 0, t undefined"
        out["slope"] = 0.0
        return out
    X = d[[x]].to_numpy(float)
    if block:
        dummies = pd.get_dummies(d[block].astype(str), drop_first=True).to_numpy(float)
        X = np.column_stack([X, dummies])
    fit = sm.OLS(d[y].to_numpy(float), sm.add_constant(X, has_constant="add")).fit()
    lo, hi = fit.conf_int(0.05)[1]
    out.update(slope=float(fit.params[1]), p=float(fit.pvalues[1]), ci_low=float(lo), ci_high=float(hi))
    out["significant"] = bool(out["p"] < alpha)
    return out


def t_interval(estimate: float, statistic: float, df: float, level: float = 0.95) -> tuple[float, float]:
    """The ``level`` interval of an estimate whose t-test gave ``statistic`` on ``df`` degrees of
    freedom (a pairwise row of ``anova_bonferroni``: the difference of means, t, df): estimate
    +- t_q(df) x standard error, the standard error being |estimate / statistic|. NaN where the
    test has no t (or t = 0, where the estimate is 0 and the error unknown)."""
    from scipy.stats import t as t_dist

    est, t, df = float(estimate), float(statistic), float(df)
    if not (np.isfinite(est) and np.isfinite(t) and np.isfinite(df)) or t == 0 or df <= 0:
        return float("nan"), float("nan")
    half = float(t_dist.ppf(0.5 + level / 2, df)) * abs(est / t)
    return est - half, est + half


def detectable_from_interval(ci_low: float, ci_high: float, alpha: float = 0.05,
                             power: float = POWER, level: float = 0.95) -> float:
    """The difference a two-sided test at ``alpha`` detects with ``power``, for an estimate whose
    ``level`` interval is [ci_low, ci_high] (a bootstrap percentile interval over runs): (z_(1 -
    alpha/2) + z_power) x the standard error, the error being the half-width over z_((1+level)/2)
    (normal approximation)."""
    from scipy.stats import norm

    half = (float(ci_high) - float(ci_low)) / 2
    if not np.isfinite(half):
        return float("nan")
    se = half / norm.ppf(0.5 + level / 2)
    return float((norm.ppf(1 - alpha / 2) + norm.ppf(power)) * se)


def detectable_from_p(estimate: float, p: float, alpha: float = 0.05, power: float = POWER) -> float:
    """The same from an estimate and its two-sided p (a slope's t-test): the standard error
    |estimate| / z_(1 - p/2) (normal approximation). NaN where p is 0, 1 or missing."""
    from scipy.stats import norm

    est, p = abs(float(estimate)), float(p)
    if not (np.isfinite(est) and np.isfinite(p)) or not 0 < p < 1 or est == 0:
        return float("nan")
    se = est / norm.isf(p / 2)
    return float((norm.ppf(1 - alpha / 2) + norm.ppf(power)) * se)


def seeds_to_detect(n: int, detectable: float, effect: float) -> float:
    """Seeds per condition at which a test that detects ``detectable`` (at its level, 80 %
    power) on ``n`` seeds per condition would detect ``effect``: n (detectable / effect)^2, up to
    the next whole seed (every test here has a standard error proportional to 1/sqrt(seeds): runs
    are independent, and the t quantiles at n >= 24 lie within 3 % of the normal ones). inf for an
    effect of 0, NaN where either number is missing."""
    d, e = float(detectable), abs(float(effect))
    if not (np.isfinite(d) and np.isfinite(e)) or n <= 0:
        return float("nan")
    if e == 0:
        return float("inf")
    return float(max(1, int(np.ceil(n * (d / e) ** 2 - 1e-9))))
