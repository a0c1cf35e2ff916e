"""Statistics across the levels of a sweep (docs/model.md section 9): one-way ANOVA, then
pairwise tests with Bonferroni correction.

* ANOVA: ``statsmodels.formula.api.ols`` + ``statsmodels.stats.anova.anova_lm``. The two columns are
  copied to internal names ``_y`` and ``_g`` before the formula is built, so any column name
  (``Fmax``, ``leader_pct_border``, names with spaces or quotes) and any level (``9.4kPa``, 1600) is
  safe; this does what ``C(Q("..."))`` quoting is for, without its escaping limits.
* Pairwise: Student's two-sample t-test (``scipy.stats.ttest_ind(equal_var=True)``), chosen to share
  ANOVA's equal-variance assumption; df = n_a + n_b - 2.
* Bonferroni: ``statsmodels.stats.multitest.multipletests(method="bonferroni")`` over the m pairwise
  tests that produced a p-value, i.e. p_bonferroni = min(1, m p).

Degenerate inputs never raise and never produce invented numbers: the affected rows carry NaN and a
``note`` saying why (non-finite values dropped, fewer than 2 groups, a group with fewer than 2
values, zero within-group variance).
"""

from __future__ import annotations

import itertools
import warnings

import numpy as np
import pandas as pd

COLUMNS = ["measurement", "test", "group_a", "group_b", "n_a", "n_b", "mean_a", "mean_b",
           "statistic", "df", "df_resid", "p", "p_bonferroni", "significant", "note"]


def _levels(series: pd.Series) -> list:
    """Level order: categorical order, else sorted if numeric, else order of first appearance."""
    if isinstance(series.dtype, pd.CategoricalDtype):
        present = set(series.dropna())
        return [c for c in series.cat.categories if c in present]
    uniq = list(pd.unique(series.dropna()))
    return sorted(uniq) if pd.api.types.is_numeric_dtype(series) else uniq


def _row(measurement, test, **kw) -> dict:
    row = dict.fromkeys(COLUMNS, np.nan)
    row.update(measurement=measurement, test=test, group_a=None, group_b=None, significant=pd.NA, note="")
    row.update(kw)
    return row


def _constant(v: np.ndarray) -> bool:
    return bool(np.all(v == v[0]))


def _anova(data: pd.DataFrame, groups: dict, measurement: str, alpha: float, note: str) -> dict:
    small = [f"{k!r} (n={len(v)})" for k, v in groups.items() if len(v) < 2]
    reason = ""
    if len(groups) < 2:
        reason = f"fewer than 2 groups with data ({len(groups)})"
    elif small:
        reason = "group(s) with fewer than 2 values: " + ", ".join(small)
    elif all(_constant(v) for v in groups.values()):
        reason = "zero within-group variance in every group: F undefined"
    notes = "; ".join(n for n in (note, reason) if n)
    if reason:
        return _row(measurement, "anova", note=notes)

    from statsmodels.formula.api import ols
    from statsmodels.stats.anova import anova_lm

    table = anova_lm(ols("_y ~ C(_g)", data=data).fit(), typ=1)
    F, p = float(table.loc["C(_g)", "F"]), float(table.loc["C(_g)", "PR(>F)"])
    return _row(measurement, "anova", statistic=F, df=float(table.loc["C(_g)", "df"]),
                df_resid=float(table.loc["Residual", "df"]), p=p, significant=bool(p < alpha),
                note=notes)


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
        elif _constant(va) and _constant(vb):
            row["note"] = "zero variance in both groups: t undefined"
        else:
            res = ttest_ind(va, vb, equal_var=True)
            row.update(statistic=float(res.statistic), df=float(len(va) + len(vb) - 2), p=float(res.pvalue))
        rows.append(row)
    return rows


def anova_bonferroni(df: pd.DataFrame, group: str, value: str, alpha: float = 0.05,
                     measurement: str | None = None) -> pd.DataFrame:
    """One-way ANOVA of ``df[value]`` across the levels of ``df[group]``, then every pairwise
    Student t-test with Bonferroni-corrected p.

    Returns a long DataFrame with columns ``COLUMNS``: first one ``test == "anova"`` row (statistic
    = F, df = between-groups df, df_resid = residual df, p; group_a/group_b None, p_bonferroni NaN),
    then one ``"pairwise"`` row per pair of levels (statistic = t of a minus b, df, raw p,
    p_bonferroni). ``significant`` is p < alpha for the ANOVA row and p_bonferroni < alpha for the
    pairwise rows (NA where there is no p). ``measurement`` defaults to ``value``. Rows with a
    non-finite value are dropped (and said so in the ANOVA row's note).
    """
    for col in (group, value):
        if col not in df.columns:
            raise KeyError(f"column {col!r} not in table; columns: {list(df.columns)}")
    measurement = value if measurement is None else measurement
    y = pd.to_numeric(df[value], errors="coerce").astype(float)
    finite = np.isfinite(y.to_numpy()) & df[group].notna().to_numpy()
    n_drop = int((~finite).sum())
    note = f"dropped {n_drop} non-finite value(s)" if n_drop else ""
    levels = _levels(df[group])
    data = pd.DataFrame({"_y": y[finite].to_numpy(), "_g": df[group][finite].to_numpy()})
    groups = {lv: data["_y"].to_numpy()[(data["_g"] == lv).to_numpy()] for lv in levels}
    groups = {lv: v for lv, v in groups.items() if len(v)}

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        rows = [_anova(data, groups, measurement, alpha, note)] + _pairwise(groups, levels, measurement)

    ps = np.array([r["p"] for r in rows[1:]], dtype=float)
    ok = np.isfinite(ps)
    if ok.any():
        from statsmodels.stats.multitest import multipletests

        corrected = multipletests(ps[ok], alpha=alpha, method="bonferroni")[1]
        for r, pc in zip([r for r, k in zip(rows[1:], ok) if k], corrected):
            r.update(p_bonferroni=float(pc), significant=bool(pc < alpha))
    out = pd.DataFrame(rows, columns=COLUMNS)
    out["significant"] = out["significant"].astype("boolean")
    return out


def stats_table(summary_df: pd.DataFrame, group: str, measurements, alpha: float = 0.05) -> pd.DataFrame:
    """``anova_bonferroni`` for each column in ``measurements``, concatenated into one long table
    (one ANOVA row then the pairwise rows per measurement)."""
    tables = [anova_bonferroni(summary_df, group, m, alpha=alpha) for m in measurements]
    if not tables:
        return pd.DataFrame(columns=COLUMNS)
    return pd.concat(tables, ignore_index=True)
