"""Statistics across the levels of a sweep (docs/model.md section 9): an ANOVA, then pairwise tests with Bonferroni
correction, and for every test that is not significant the smallest difference it could have
detected at 80 % power.

Two designs:

* independent runs (the default; every run its own random streams): one-way ANOVA and Student's
  two-sample t-tests, as below;
* blocked by seed (``block="seed"``, for an experiment with ``common_random_numbers: true``, where
  the same seed's runs at every level share their streams): repeated-measures ANOVA
  (``statsmodels.stats.anova.AnovaRM``, subject = seed, within = the group) over the seeds that
  have a finite value at every level, and paired t-tests (``scipy.stats.ttest_rel``), df = n - 1.

* ANOVA: ``statsmodels.formula.api.ols`` + ``statsmodels.stats.anova.anova_lm``. The two columns are
  copied to internal names ``_y`` and ``_g`` before the formula is built, so any column name
  (``Fmax``, ``leader_pct_border``, names with spaces or quotes) and any level (``9.4kPa``, 1600) is
  safe; this does what ``C(Q("..."))`` quoting is for, without its escaping limits.
* Pairwise: Student's two-sample t-test (``scipy.stats.ttest_ind(equal_var=True)``), chosen to share
  ANOVA's equal-variance assumption; df = n_a + n_b - 2.
* Bonferroni: ``statsmodels.stats.multitest.multipletests(method="bonferroni")`` over the m pairwise
  tests that produced a p-value, i.e. p_bonferroni = min(1, m p).

Smallest detectable difference (``min_detectable``, in the measurement's units, only on rows that
are not significant): the difference that the test, at its own alpha (alpha / m for a pairwise
test, m the Bonferroni count), would detect with 80 % power. Pairwise: Cohen's d from
``statsmodels.stats.power.TTestIndPower`` (``TTestPower`` for paired d_z) times the pooled sd
(the sd of the paired differences). ANOVA: Cohen's f from ``FTestAnovaPower`` (one-way; for the
repeated-measures F the exact noncentral-F power with noncentrality n k f^2 and df (k - 1,
(k - 1)(n - 1))), turned into the difference between two levels, the others midway, whose f that
is: delta = f sigma sqrt(2 k), sigma the square root of the residual (error) mean square. With
k = 2 both give the t-tests' numbers (tested).

Degenerate inputs never raise and never produce invented numbers: the affected rows carry NaN and a
``note`` saying why (non-finite values dropped, fewer than 2 groups, a group with fewer than 2
values, zero within-group variance).
"""

from __future__ import annotations

import functools
import itertools
import warnings

import numpy as np
import pandas as pd

COLUMNS = ["measurement", "test", "design", "group_a", "group_b", "n_a", "n_b", "mean_a", "mean_b",
           "statistic", "df", "df_resid", "p", "p_bonferroni", "significant", "min_detectable",
           "note"]
POWER = 0.8
INDEPENDENT, BLOCKED = "independent", "blocked by seed"


def _levels(series: pd.Series) -> list:
    """Level order: categorical order, else sorted if numeric, else order of first appearance."""
    if isinstance(series.dtype, pd.CategoricalDtype):
        present = set(series.dropna())
        return [c for c in series.cat.categories if c in present]
    uniq = list(pd.unique(series.dropna()))
    return sorted(uniq) if pd.api.types.is_numeric_dtype(series) else uniq


def _row(measurement, test, **kw) -> dict:
    row = dict.fromkeys(COLUMNS, np.nan)
    row.update(measurement=measurement, test=test, design=INDEPENDENT, group_a=None, group_b=None,
               significant=pd.NA, note="")
    row.update(kw)
    return row


def is_constant(v: np.ndarray) -> bool:
    return bool(np.all(v == v[0]))


# --- smallest detectable differences at 80 % power ----------------------------------------------

# The standardised effect sizes depend only on the design (sample sizes, alpha, power): cached,
# since a sweep asks for the same few hundreds of times.

@functools.cache
def _anova_f(k: int, n_total: int, alpha: float, power: float) -> float:
    from scipy.optimize import brentq
    from statsmodels.stats.power import FTestAnovaPower

    # FTestAnovaPower's own solve_power fails to bracket at a few runs per level: solve its power
    # function over a wide bracket instead
    test = FTestAnovaPower()
    return brentq(lambda e: _saturated(test.power(e, n_total, alpha, k_groups=k)) - power, 1e-6, 1e3)


def _saturated(p: float) -> float:
    """A power value, with NaN read as 1: statsmodels' noncentral F returns NaN for very large
    noncentralities (effect 24.7 at 2 groups of 3 runs), where the power is 1 to machine precision."""
    return 1.0 if np.isnan(p) else float(p)


@functools.cache
def _rm_anova_f(k: int, n: int, alpha: float, power: float) -> float:
    from scipy.optimize import brentq
    from scipy.stats import f as f_dist
    from scipy.stats import ncf

    d1, d2 = k - 1, (k - 1) * (n - 1)
    crit = f_dist.isf(alpha, d1, d2)
    return brentq(lambda e: _saturated(ncf.sf(crit, d1, d2, n * k * e * e)) - power, 1e-6, 1e3)


@functools.cache
def _ttest_d(n_a: int, n_b: int, alpha: float, power: float) -> float:
    from statsmodels.stats.power import TTestIndPower

    return TTestIndPower().solve_power(effect_size=None, nobs1=n_a, ratio=n_b / n_a, alpha=alpha,
                                       power=power)


@functools.cache
def _paired_d(n: int, alpha: float, power: float) -> float:
    from statsmodels.stats.power import TTestPower

    return TTestPower().solve_power(effect_size=None, nobs=n, alpha=alpha, power=power)


def detectable_anova(k: int, n_total: int, sd: float, alpha: float, power: float = POWER) -> float:
    """One-way ANOVA: the difference between two of k levels (others midway) detected with
    `power` at `alpha`, n_total runs, residual sd `sd` (units of the measurement)."""
    return float(_anova_f(int(k), int(n_total), float(alpha), float(power)) * sd * np.sqrt(2 * k))


def detectable_rm_anova(k: int, n: int, sd: float, alpha: float, power: float = POWER) -> float:
    """Repeated-measures ANOVA of n blocks x k levels, error sd `sd`: as `detectable_anova`.

    Power of F(k - 1, (k - 1)(n - 1)) with noncentrality n k f^2 (sphericity), solved for f.
    """
    return float(_rm_anova_f(int(k), int(n), float(alpha), float(power)) * sd * np.sqrt(2 * k))


def detectable_ttest(n_a: int, n_b: int, sd: float, alpha: float, power: float = POWER) -> float:
    """Two-sample Student t: the difference of means detected with `power`, pooled sd `sd`."""
    return float(_ttest_d(int(n_a), int(n_b), float(alpha), float(power)) * sd)


def detectable_paired(n: int, sd_diff: float, alpha: float, power: float = POWER) -> float:
    """Paired t over n blocks: the mean difference detected with `power`, sd of the differences."""
    return float(_paired_d(int(n), float(alpha), float(power)) * sd_diff)


# --- the tests ------------------------------------------------------------------------------

def _anova_reason(groups: dict) -> str:
    small = [f"{k!r} (n={len(v)})" for k, v in groups.items() if len(v) < 2]
    if len(groups) < 2:
        return f"fewer than 2 groups with data ({len(groups)})"
    if small:
        return "group(s) with fewer than 2 values: " + ", ".join(small)
    if all(is_constant(v) for v in groups.values()):
        return "zero within-group variance in every group: F undefined"
    return ""


def _anova(data: pd.DataFrame, groups: dict, measurement: str, alpha: float, note: str) -> dict:
    reason = _anova_reason(groups)
    notes = "; ".join(n for n in (note, reason) if n)
    if reason:
        return _row(measurement, "anova", note=notes)

    from statsmodels.formula.api import ols
    from statsmodels.stats.anova import anova_lm

    table = anova_lm(ols("_y ~ C(_g)", data=data).fit(), typ=1)
    F, p = float(table.loc["C(_g)", "F"]), float(table.loc["C(_g)", "PR(>F)"])
    row = _row(measurement, "anova", statistic=F, df=float(table.loc["C(_g)", "df"]),
               df_resid=float(table.loc["Residual", "df"]), p=p, significant=bool(p < alpha),
               note=notes)
    if not p < alpha:
        sd = float(np.sqrt(table.loc["Residual", "sum_sq"] / table.loc["Residual", "df"]))
        row["min_detectable"] = detectable_anova(len(groups), len(data), sd, alpha)
    return row


def _anova_rm(wide: pd.DataFrame, measurement: str, alpha: float, note: str) -> dict:
    """Repeated-measures ANOVA of a (seeds x levels) table with every cell finite."""
    groups = {c: wide[c].to_numpy() for c in wide.columns}
    reason = _anova_reason(groups)
    resid = (wide.sub(wide.mean(axis=1), axis=0).sub(wide.mean(axis=0), axis=1)
             + wide.to_numpy().mean()).to_numpy()                   # level x seed interaction
    if not reason and np.allclose(resid, 0, atol=1e-12 * max(1.0, np.abs(wide.to_numpy()).max())):
        reason = "zero residual variance: F undefined"
    notes = "; ".join(n for n in (note, reason) if n)
    if reason:
        return _row(measurement, "anova", design=BLOCKED, note=notes)

    from statsmodels.stats.anova import AnovaRM

    long = wide.reset_index(names="_s").melt(id_vars="_s", var_name="_g", value_name="_y")
    long["_g"] = long["_g"].map({c: i for i, c in enumerate(wide.columns)})
    res = AnovaRM(long, "_y", "_s", within=["_g"]).fit().anova_table.loc["_g"]
    F, p = float(res["F Value"]), float(res["Pr > F"])
    row = _row(measurement, "anova", design=BLOCKED, statistic=F, df=float(res["Num DF"]),
               df_resid=float(res["Den DF"]), p=p, significant=bool(p < alpha), note=notes)
    if not p < alpha:
        sd = float(np.sqrt((resid ** 2).sum() / res["Den DF"]))
        row["min_detectable"] = detectable_rm_anova(wide.shape[1], wide.shape[0], sd, alpha)
    return row


def pooled_sd(a: np.ndarray, b: np.ndarray) -> float:
    """The pooled sd of two samples, sqrt(((n_a - 1) s_a^2 + (n_b - 1) s_b^2) / (n_a + n_b - 2)):
    the sd of a two-sample Student t-test. NaN if a sample has fewer than two values."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if len(a) < 2 or len(b) < 2:
        return float("nan")
    return float(np.sqrt(((len(a) - 1) * a.var(ddof=1) + (len(b) - 1) * b.var(ddof=1))
                         / (len(a) + len(b) - 2)))


def _pairwise(groups: dict, levels: list, measurement: str) -> list[dict]:
    from scipy.stats import ttest_ind

    rows = []
    for a, b in itertools.combinations(levels, 2):
        va, vb = groups.get(a, np.empty(0)), groups.get(b, np.empty(0))
        row = _row(measurement, "pairwise", group_a=a, group_b=b, n_a=len(va), n_b=len(vb),
                   mean_a=float(va.mean()) if len(va) else np.nan,
                   mean_b=float(vb.mean()) if len(vb) else np.nan)
        if len(va) < 2 or len(vb) < 2:
            row["note"] = "a group with fewer than 2 values"
        elif is_constant(va) and is_constant(vb):
            row["note"] = "zero variance in both groups: t undefined"
        else:
            res = ttest_ind(va, vb, equal_var=True)
            row.update(statistic=float(res.statistic), df=float(len(va) + len(vb) - 2), p=float(res.pvalue))
            row["_power"] = functools.partial(detectable_ttest, len(va), len(vb), pooled_sd(va, vb))
        rows.append(row)
    return rows


def _pairwise_paired(wide: pd.DataFrame, measurement: str) -> list[dict]:
    from scipy.stats import ttest_rel

    rows = []
    n = len(wide)
    for a, b in itertools.combinations(wide.columns, 2):
        va, vb = wide[a].to_numpy(), wide[b].to_numpy()
        row = _row(measurement, "pairwise", design=BLOCKED, group_a=a, group_b=b, n_a=n, n_b=n,
                   mean_a=float(va.mean()) if n else np.nan,
                   mean_b=float(vb.mean()) if n else np.nan)
        if n < 2:
            row["note"] = "fewer than 2 seeds with values at both levels"
        elif is_constant(va - vb):
            row["note"] = "zero variance of the paired differences: t undefined"
        else:
            res = ttest_rel(va, vb)
            row.update(statistic=float(res.statistic), df=float(n - 1), p=float(res.pvalue))
            row["_power"] = functools.partial(detectable_paired, n, float(np.std(va - vb, ddof=1)))
        rows.append(row)
    return rows


def anova_bonferroni(df: pd.DataFrame, group: str, value: str, alpha: float = 0.05,
                     measurement: str | None = None, block: str | None = None) -> pd.DataFrame:
    """An ANOVA of ``df[value]`` across the levels of ``df[group]``, then every pairwise t-test
    with Bonferroni-corrected p.

    block: None for independent runs (one-way ANOVA, Student t); a column (e.g. "seed") whose
    values pair the runs across levels (repeated-measures ANOVA, paired t, over the blocks with a
    finite value at every level; the others are dropped and said so).
    Returns a long DataFrame with columns ``COLUMNS``: first one ``test == "anova"`` row (statistic
    = F, df = between-groups df, df_resid = residual df, p; group_a/group_b None, p_bonferroni NaN),
    then one ``"pairwise"`` row per pair of levels (statistic = t of a minus b, df, raw p,
    p_bonferroni). ``significant`` is p < alpha for the ANOVA row and p_bonferroni < alpha for the
    pairwise rows (NA where there is no p); ``min_detectable`` on the rows with a p that are not
    significant. ``measurement`` defaults to ``value``. Rows with a non-finite value are dropped
    (and said so in the ANOVA row's note).
    """
    for col in (group, value) + (() if block is None else (block,)):
        if col not in df.columns:
            raise KeyError(f"column {col!r} not in table; columns: {list(df.columns)}")
    measurement = value if measurement is None else measurement
    y = pd.to_numeric(df[value], errors="coerce").astype(float)
    finite = np.isfinite(y.to_numpy()) & df[group].notna().to_numpy()
    n_drop = int((~finite).sum())
    notes = [f"dropped {n_drop} non-finite value(s)"] if n_drop else []
    levels = _levels(df[group])
    data = pd.DataFrame({"_y": y[finite].to_numpy(), "_g": df[group][finite].to_numpy()})

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        if block is None:
            groups = {lv: data["_y"].to_numpy()[(data["_g"] == lv).to_numpy()] for lv in levels}
            groups = {lv: v for lv, v in groups.items() if len(v)}
            rows = [_anova(data, groups, measurement, alpha, "; ".join(notes))] \
                + _pairwise(groups, levels, measurement)
        else:
            data["_s"] = df[block][finite].to_numpy()
            if data.duplicated(["_s", "_g"]).any():
                raise ValueError(f"block {block!r}: a {block} has more than one run at a level")
            wide = data.pivot(index="_s", columns="_g", values="_y")
            wide = wide[[lv for lv in levels if lv in wide.columns]]
            full = wide.notna().all(axis=1)
            if (~full).any():
                notes.append(f"dropped {int((~full).sum())} {block}(s) without a value at every level")
            wide = wide[full]
            rows = [_anova_rm(wide, measurement, alpha, "; ".join(notes))] \
                + _pairwise_paired(wide, measurement)

        ps = np.array([r["p"] for r in rows[1:]], dtype=float)
        ok = np.isfinite(ps)
        if ok.any():
            from statsmodels.stats.multitest import multipletests

            corrected = multipletests(ps[ok], alpha=alpha, method="bonferroni")[1]
            for r, pc in zip([r for r, k in zip(rows[1:], ok) if k], corrected):
                r.update(p_bonferroni=float(pc), significant=bool(pc < alpha))
                if not pc < alpha:
                    r["min_detectable"] = r["_power"](alpha / int(ok.sum()))
    for r in rows:
        r.pop("_power", None)
    out = pd.DataFrame(rows, columns=COLUMNS)
    out["significant"] = out["significant"].astype("boolean")
    return out


def stats_table(summary_df: pd.DataFrame, group: str, measurements, alpha: float = 0.05,
                block: str | None = None) -> pd.DataFrame:
    """``anova_bonferroni`` for each column in ``measurements`` (with ``block``), concatenated
    into one long table (one ANOVA row then the pairwise rows per measurement)."""
    tables = [anova_bonferroni(summary_df, group, m, alpha=alpha, block=block) for m in measurements]
    if not tables:
        return pd.DataFrame(columns=COLUMNS)
    return pd.concat(tables, ignore_index=True)


# --- one-sample tests, trends ----------------------------------------------------------------


# --- intervals and the seeds a test needs -------------------------------------------------------


# --- the run bootstrap -------------------------------------------------------------------------


