"""leadercells.stats.sweeps: ANOVA F and p by hand, Bonferroni, degenerate inputs, the
repeated-measures (blocked) version, the smallest detectable differences and their power."""

import itertools
import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats as sps

from leadercells import stats as st
from leadercells.stats import COLUMNS, anova_bonferroni, pooled_sd, stats_table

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


SEED_EFFECT = np.array([0.0, 3.0, -2.0, 5.0, 1.0, -4.0])          # shared by every level


def blocked_table(shifts=(0.0, 0.6, 1.0), noise=0.3, seed=0):
    """Runs of 6 seeds x 3 levels: a large seed effect, small level shifts, small noise."""
    rng = np.random.default_rng(seed)
    rows = [{"Fmax": 1600 + 100 * k, "seed": s, "leader_pct_border":
             10 + SEED_EFFECT[s] + d + noise * rng.standard_normal()}
            for k, d in enumerate(shifts) for s in range(6)]
    return pd.DataFrame(rows)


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


def test_repeated_measures_anova_matches_hand_computation():
    df = blocked_table()
    out = anova_bonferroni(df, "Fmax", "leader_pct_border", block="seed")
    a = out.iloc[0]
    y = df.pivot(index="seed", columns="Fmax", values="leader_pct_border").to_numpy()  # (n, k)
    n, k = y.shape
    ss_cond = n * ((y.mean(axis=0) - y.mean()) ** 2).sum()
    resid = y - y.mean(axis=1, keepdims=True) - y.mean(axis=0) + y.mean()
    F = (ss_cond / (k - 1)) / ((resid ** 2).sum() / ((k - 1) * (n - 1)))
    assert a["design"] == "blocked by seed"
    assert a["statistic"] == pytest.approx(F, rel=1e-9)
    assert (a["df"], a["df_resid"]) == (k - 1, (k - 1) * (n - 1))
    assert a["p"] == pytest.approx(sps.f.sf(F, k - 1, (k - 1) * (n - 1)), rel=1e-8)
    pw = out[out["test"] == "pairwise"]
    for _, r in pw.iterrows():
        ref = sps.ttest_rel(y[:, [1600, 1700, 1800].index(r["group_a"])],
                            y[:, [1600, 1700, 1800].index(r["group_b"])])
        assert r["statistic"] == pytest.approx(ref.statistic, rel=1e-10)
        assert r["p_bonferroni"] == pytest.approx(min(1, 3 * ref.pvalue), rel=1e-10)
        assert r["df"] == n - 1


def test_blocking_finds_what_the_unpaired_test_misses():
    df = blocked_table()
    paired = anova_bonferroni(df, "Fmax", "leader_pct_border", block="seed").iloc[0]
    unpaired = anova_bonferroni(df, "Fmax", "leader_pct_border").iloc[0]
    assert paired["p"] < 0.01 < 0.5 < unpaired["p"]
    assert unpaired["design"] == "independent"
    assert unpaired["min_detectable"] > 1.0 > 0 and np.isnan(paired["min_detectable"])


def test_blocked_drops_seeds_missing_a_level():
    df = blocked_table()
    df.loc[(df["seed"] == 2) & (df["Fmax"] == 1700), "leader_pct_border"] = np.nan
    out = anova_bonferroni(df, "Fmax", "leader_pct_border", block="seed")
    assert out.iloc[0]["df_resid"] == 2 * 4                       # 5 seeds left
    assert "dropped 1 seed(s) without a value at every level" in out.iloc[0]["note"]
    assert (out.loc[out["test"] == "pairwise", "n_a"] == 5).all()


def test_detectable_differences_of_two_levels_equal_the_t_tests():
    # with k = 2 the F-test is the two-sided t-test: the same detectable difference
    from statsmodels.stats.power import TTestIndPower, TTestPower
    d_ind = TTestIndPower().solve_power(effect_size=None, nobs1=6, ratio=1, alpha=0.05, power=0.8)
    assert st.detectable_anova(2, 12, 2.0, 0.05) == pytest.approx(2.0 * d_ind, rel=1e-4)
    assert st.detectable_ttest(6, 6, 2.0, 0.05) == pytest.approx(2.0 * d_ind, rel=1e-12)
    d_z = TTestPower().solve_power(effect_size=None, nobs=6, alpha=0.05, power=0.8)
    # RM with k = 2: error sd = sd of the differences / sqrt 2
    assert st.detectable_rm_anova(2, 6, 1.0 / np.sqrt(2), 0.05) == pytest.approx(d_z, rel=1e-4)
    assert st.detectable_paired(6, 1.0, 0.05) == pytest.approx(d_z, rel=1e-12)
    # at two runs per level (the tiny workflow) too, where FTestAnovaPower.solve_power fails
    assert st.detectable_anova(2, 4, 1.0, 0.05) == pytest.approx(st.detectable_ttest(2, 2, 1.0, 0.05),
                                                                 rel=1e-4)
    assert st.detectable_rm_anova(2, 2, 1.0 / np.sqrt(2), 0.05) == \
        pytest.approx(st.detectable_paired(2, 1.0, 0.05), rel=1e-4)
    # three runs per level (the variant study's fmax scene), where statsmodels' noncentral F
    # returns NaN inside the solver's bracket
    assert st.detectable_anova(2, 6, 1.0, 0.05) == pytest.approx(st.detectable_ttest(3, 3, 1.0, 0.05),
                                                                 rel=1e-4)


@pytest.mark.parametrize("blocked", [False, True])
def test_detectable_anova_difference_has_80_percent_power(blocked):
    # Monte Carlo: levels at -delta/2, 0, +delta/2 with unit error; the F-test rejects 80 % of
    # the time at the detectable delta
    rng = np.random.default_rng(11)
    k, n, trials = 3, 6, 6000
    delta = (st.detectable_rm_anova if blocked else
             lambda k, n, sd, a: st.detectable_anova(k, k * n, sd, a))(k, n, 1.0, 0.05)
    mu = np.array([-delta / 2, 0.0, delta / 2])
    y = mu[None, None, :] + rng.standard_normal((trials, n, k))
    if blocked:
        y += 5.0 * rng.standard_normal((trials, n, 1))                # a seed effect
        r = y - y.mean(axis=2, keepdims=True) - y.mean(axis=1, keepdims=True) \
            + y.mean(axis=(1, 2), keepdims=True)
        F = (n * ((y.mean(axis=1) - y.mean(axis=(1, 2))[:, None]) ** 2).sum(axis=1) / (k - 1)) \
            / ((r ** 2).sum(axis=(1, 2)) / ((k - 1) * (n - 1)))
        crit = sps.f.isf(0.05, k - 1, (k - 1) * (n - 1))
    else:
        m = y.mean(axis=1)
        F = (n * ((m - m.mean(axis=1, keepdims=True)) ** 2).sum(axis=1) / (k - 1)) \
            / (((y - m[:, None, :]) ** 2).sum(axis=(1, 2)) / (k * n - k))
        crit = sps.f.isf(0.05, k - 1, k * n - k)
    assert (F > crit).mean() == pytest.approx(0.8, abs=0.02)


def test_min_detectable_only_where_not_significant_and_at_the_corrected_alpha():
    out = anova_bonferroni(long_table(GROUPS), "substrate", "leader_pct_border")
    pw = out[out["test"] == "pairwise"].set_index(["group_a", "group_b"])
    assert pw["min_detectable"][("9.4kPa", "21kPa")] != pw["min_detectable"][("9.4kPa", "21kPa")]
    a, b = np.array(GROUPS["9.4kPa"]), np.array(GROUPS["33kPa"])      # not significant
    pooled = np.sqrt((5 * a.var(ddof=1) + 5 * b.var(ddof=1)) / 10)
    from statsmodels.stats.power import TTestIndPower
    d = TTestIndPower().solve_power(effect_size=None, nobs1=6, ratio=1, alpha=0.05 / 3, power=0.8)
    assert pw["min_detectable"][("9.4kPa", "33kPa")] == pytest.approx(d * pooled, rel=1e-9)
    assert np.isnan(out.iloc[0]["min_detectable"])                    # the ANOVA is significant


def test_detectable_t_test_difference_has_80_percent_power_at_the_corrected_alpha():
    """The power the claims rely on (a 'similar' pair, Bonferroni over 3 pairs): Monte Carlo."""
    rng = np.random.default_rng(5)
    n, trials, alpha = 6, 6000, 0.05 / 3
    delta = st.detectable_ttest(n, n, 1.0, alpha)
    a = rng.standard_normal((trials, n))
    b = delta + rng.standard_normal((trials, n))
    p = sps.ttest_ind(a, b, axis=1).pvalue
    assert (p < alpha).mean() == pytest.approx(0.8, abs=0.02)


def test_the_pooled_sd_is_the_t_tests():
    a, b = np.array([1.0, 2.0, 3.0]), np.array([2.0, 4.0])       # s^2 = 1 and 2
    assert pooled_sd(a, b) == pytest.approx(math.sqrt((2 * 1 + 1 * 2) / 3))
    rng = np.random.default_rng(5)
    a, b = rng.normal(size=7), rng.normal(size=9)
    assert pooled_sd(a, b) == 1.068167191506004                 # the time-step check's, before
    assert math.isnan(pooled_sd(np.array([1.0]), b))
