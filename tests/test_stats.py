"""Tests of leadercells.measure.stats: ANOVA F and p by hand, Bonferroni, degenerate inputs."""

import itertools
import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats as sps

from leadercells.measure.stats import COLUMNS, anova_bonferroni, stats_table

GROUPS = {"9.4kPa": [3.0, 4.5, 5.0, 4.0, 3.5, 4.2],
          "21kPa": [6.0, 7.5, 6.8, 7.1, 5.9, 6.6],
          "33kPa": [3.9, 4.4, 4.6, 4.0, 3.7, 4.3]}


def long_table(groups, group="substrate", value="leader_pct_border"):
    return pd.DataFrame([{group: k, value: v} for k, vs in groups.items() for v in vs])


def hand_anova(groups):
    allv = np.concatenate([np.asarray(v) for v in groups.values()])
    grand = allv.mean()
    ssb = sum(len(v) * (np.mean(v) - grand) ** 2 for v in groups.values())
    ssw = sum(((np.asarray(v) - np.mean(v)) ** 2).sum() for v in groups.values())
    dfb, dfw = len(groups) - 1, len(allv) - len(groups)
    F = (ssb / dfb) / (ssw / dfw)
    return F, dfb, dfw, sps.f.sf(F, dfb, dfw)


def test_anova_matches_hand_computation_and_f_oneway():
    out = anova_bonferroni(long_table(GROUPS), "substrate", "leader_pct_border")
    assert list(out.columns) == COLUMNS
    a = out.iloc[0]
    assert a["test"] == "anova" and a["measurement"] == "leader_pct_border"
    F, dfb, dfw, p = hand_anova(GROUPS)
    assert a["statistic"] == pytest.approx(F, rel=1e-10)
    assert (a["df"], a["df_resid"]) == (dfb, dfw)
    assert a["p"] == pytest.approx(p, rel=1e-8)
    ref = sps.f_oneway(*GROUPS.values())
    assert a["statistic"] == pytest.approx(ref.statistic, rel=1e-10)
    assert a["p"] == pytest.approx(ref.pvalue, rel=1e-8)
    assert bool(a["significant"]) is True and math.isnan(a["p_bonferroni"])


def test_pairwise_student_t_and_bonferroni():
    out = anova_bonferroni(long_table(GROUPS), "substrate", "leader_pct_border")
    pw = out[out["test"] == "pairwise"]
    assert len(pw) == 3
    # order of first appearance for string levels
    assert list(zip(pw["group_a"], pw["group_b"])) == list(itertools.combinations(GROUPS, 2))
    m = 3
    clipped = 0
    for _, r in pw.iterrows():
        a, b = GROUPS[r["group_a"]], GROUPS[r["group_b"]]
        ref = sps.ttest_ind(a, b, equal_var=True)
        assert r["statistic"] == pytest.approx(ref.statistic, rel=1e-10)
        assert r["p"] == pytest.approx(ref.pvalue, rel=1e-10)
        assert r["df"] == len(a) + len(b) - 2
        assert r["p_bonferroni"] == pytest.approx(min(1.0, m * ref.pvalue), rel=1e-10)
        assert bool(r["significant"]) == (min(1.0, m * ref.pvalue) < 0.05)
        assert r["mean_a"] == pytest.approx(np.mean(a)) and r["n_b"] == len(b)
        clipped += r["p_bonferroni"] == 1.0
    assert clipped == 1                                # 9.4 vs 33 kPa: 3 p > 1, clipped to 1
    sig = dict(zip(zip(pw["group_a"], pw["group_b"]), pw["significant"]))
    assert sig[("9.4kPa", "21kPa")] and sig[("21kPa", "33kPa")] and not sig[("9.4kPa", "33kPa")]


def test_awkward_names_and_numeric_levels_sorted():
    groups = {2500: [1.0, 2.0, 1.5], 1600: [2.0, 3.0, 2.2], 1900: [0.5, 1.1, 0.9]}
    df = long_table(groups, group="Fmax", value='leader % "border"')
    out = anova_bonferroni(df, "Fmax", 'leader % "border"')
    assert out.iloc[0]["statistic"] == pytest.approx(hand_anova(groups)[0], rel=1e-10)
    pw = out[out["test"] == "pairwise"]
    assert list(zip(pw["group_a"], pw["group_b"])) == [(1600, 1900), (1600, 2500), (1900, 2500)]


def test_categorical_level_order_is_respected():
    df = long_table(GROUPS)
    df["substrate"] = pd.Categorical(df["substrate"], categories=["33kPa", "21kPa", "9.4kPa"])
    pw = anova_bonferroni(df, "substrate", "leader_pct_border").query("test == 'pairwise'")
    assert list(pw["group_a"]) == ["33kPa", "33kPa", "21kPa"]


def test_fewer_than_two_groups():
    out = anova_bonferroni(long_table({"a": [1.0, 2.0, 3.0]}), "substrate", "leader_pct_border")
    assert len(out) == 1 and math.isnan(out.iloc[0]["statistic"]) and math.isnan(out.iloc[0]["p"])
    assert "fewer than 2 groups" in out.iloc[0]["note"] and pd.isna(out.iloc[0]["significant"])


def test_group_with_one_value():
    groups = {"a": [1.0, 2.0, 3.0], "b": [7.0], "c": [4.0, 5.0, 6.5]}
    out = anova_bonferroni(long_table(groups), "substrate", "leader_pct_border")
    a = out.iloc[0]
    assert math.isnan(a["statistic"]) and "'b' (n=1)" in a["note"]
    pw = out[out["test"] == "pairwise"].set_index(["group_a", "group_b"])
    for pair in [("a", "b"), ("b", "c")]:
        assert math.isnan(pw.loc[pair, "p"]) and "fewer than 2" in pw.loc[pair, "note"]
    ref = sps.ttest_ind(groups["a"], groups["c"]).pvalue
    assert pw.loc[("a", "c"), "p"] == pytest.approx(ref)
    assert pw.loc[("a", "c"), "p_bonferroni"] == pytest.approx(ref)   # m = 1 test with a p-value


def test_zero_variance_everywhere():
    out = anova_bonferroni(long_table({"a": [2.0, 2.0], "b": [2.0, 2.0], "c": [5.0, 5.0]}),
                           "substrate", "leader_pct_border")
    assert out["statistic"].isna().all() and out["p"].isna().all()
    assert "zero within-group variance" in out.iloc[0]["note"]
    assert (out.iloc[1:]["note"].str.contains("zero variance")).all()


def test_nonfinite_values_are_dropped_and_said_so():
    df = long_table(GROUPS)
    df.loc[[0, 7], "leader_pct_border"] = np.nan
    out = anova_bonferroni(df, "substrate", "leader_pct_border")
    kept = {k: [v for v in vs if not math.isnan(v)] for k, vs in
            df.groupby("substrate", sort=False)["leader_pct_border"].apply(list).items()}
    assert out.iloc[0]["statistic"] == pytest.approx(hand_anova(kept)[0], rel=1e-10)
    assert "dropped 2" in out.iloc[0]["note"]


def test_stats_table_concatenates_measurements():
    df = long_table(GROUPS)
    df["piv_velocity"] = df["leader_pct_border"] * 2 + 1
    tab = stats_table(df, "substrate", ["leader_pct_border", "piv_velocity"])
    assert len(tab) == 8 and list(tab.columns) == COLUMNS
    assert list(tab["test"]) == ["anova"] + ["pairwise"] * 3 + ["anova"] + ["pairwise"] * 3
    assert list(tab["measurement"].unique()) == ["leader_pct_border", "piv_velocity"]
    # an affine change of the data leaves F unchanged
    assert tab.iloc[4]["statistic"] == pytest.approx(tab.iloc[0]["statistic"], rel=1e-10)
    with pytest.raises(KeyError, match="nope"):
        stats_table(df, "substrate", ["nope"])
