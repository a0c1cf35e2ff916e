"""The margins' arithmetic (leadercells.claims.effects, read through claims.margins) on hand-built
summary tables, against values computed by hand: standardised differences and their one-sided
bounds."""
import math

import numpy as np
import pytest
from testkit.claims import subs_table, sweep_table

from leadercells.claims import margins as mg


def test_pooled_sd_by_hand():
    # [1, 2, 3]: ss 2; [4, 6, 8]: ss 8; pooled = sqrt(10 / 4)
    assert mg.pooled_sd([np.array([1.0, 2, 3]), np.array([4.0, 6, 8])]) == pytest.approx(math.sqrt(2.5))
    assert math.isnan(mg.pooled_sd([np.array([1.0]), np.array([2.0, 3.0])]))


def test_standardised_difference_sign_and_scale():
    df = subs_table({"21kPa": [4, 5, 6], "9.4kPa": [1, 2, 3]})   # sd 1 each, means 5 and 2
    assert mg.standardised_difference(df, "leader_pct_border", "21kPa", "9.4kPa") == pytest.approx(3.0)
    assert mg.standardised_difference(df, "leader_pct_border", "9.4kPa", "21kPa") == pytest.approx(-3.0)
    # units: scaling the measurement changes nothing
    df10 = df.assign(leader_pct_border=10 * df["leader_pct_border"])
    assert mg.standardised_difference(df10, "leader_pct_border", "21kPa", "9.4kPa") == pytest.approx(3.0)


def test_highest_is_the_smaller_gap_and_negative_when_not_on_top():
    df = subs_table({"9.4kPa": [1, 2, 3], "21kPa": [4, 5, 6], "33kPa": [3, 4, 5]})
    # 21 vs 9.4: 3 sd; 21 vs 33: 1 sd -> 1
    assert mg.highest(df, "leader_pct_border", "21kPa") == pytest.approx(1.0)
    # 33 is not on top: 33 - 21 = -1 sd
    assert mg.highest(df, "leader_pct_border", "33kPa") == pytest.approx(-1.0)


def test_order_needs_every_consecutive_pair():
    df = subs_table({"33kPa": [7, 8, 9], "21kPa": [4, 5, 6], "9.4kPa": [1, 2, 3]})
    assert mg.order(df, "leader_pct_border", ["33kPa", "21kPa", "9.4kPa"]) == pytest.approx(3.0)
    df2 = subs_table({"33kPa": [7, 8, 9], "21kPa": [0, 1, 2], "9.4kPa": [1, 2, 3]})
    assert mg.order(df2, "leader_pct_border", ["33kPa", "21kPa", "9.4kPa"]) == pytest.approx(-1.0)


def test_similar_within_tolerance_is_positive():
    df = subs_table({"9.4kPa": [1, 2, 3], "33kPa": [1.5, 2.5, 3.5]})    # |d| = 0.5
    assert mg.similar(df, "leader_pct_border", ["9.4kPa", "33kPa"], 1.0) == pytest.approx(0.5)
    assert mg.similar(df, "leader_pct_border", ["9.4kPa", "33kPa"], 0.2) == pytest.approx(-0.3)


def test_flat_spread_over_levels():
    # level means 2, 3, 5 with sd 1 in each level: spread 3 sd
    df = sweep_table({100: [1, 2, 3], 500: [2, 3, 4], 900: [4, 5, 6]})
    assert mg.flat(df, "leader_pct_border", "Fcable", 1.0) == pytest.approx(1.0 - 3.0)
    same = sweep_table({100: [1, 2, 3], 900: [1, 2, 3]})
    assert mg.flat(same, "leader_pct_border", "Fcable", 1.0) == pytest.approx(1.0)


def test_slope_is_the_fitted_change_across_the_range_in_sd():
    # area = 1 + 0.001 (Fmax - 1600) + noise of sd 0.1 at each level: change 0.9 over 900, 9 sd
    noise = [-0.1, 0.0, 0.1]
    df = sweep_table({1600: [1.0 + e for e in noise], 2500: [1.9 + e for e in noise]}, "Fmax",
                     "normalised_area")
    assert mg.slope(df, "normalised_area", "Fmax") == pytest.approx(9.0)
    falling = sweep_table({1600: [1.9 + e for e in noise], 2500: [1.0 + e for e in noise]}, "Fmax",
                          "normalised_area")
    assert mg.slope(falling, "normalised_area", "Fmax") == pytest.approx(-9.0)


def test_zero_sd_gives_signed_infinity_and_too_few_runs_nan():
    df = subs_table({"21kPa": [5, 5], "9.4kPa": [2, 2]})
    assert mg.standardised_difference(df, "leader_pct_border", "21kPa", "9.4kPa") == math.inf
    df1 = subs_table({"21kPa": [5], "9.4kPa": [2, 3]})
    assert math.isnan(mg.highest(df1, "leader_pct_border", "21kPa"))


T95_4 = 2.131847        # t(0.95, 4): two groups of three runs


T95_22 = 1.717144       # t(0.95, 22): two groups of twelve


def test_lower_bound_is_the_one_sided_t_test():
    df = subs_table({"21kPa": [2, 3, 4], "9.4kPa": [0, 1, 2]})        # d = 2, sd 1
    se = math.sqrt(2 / 3)
    assert mg.highest(df, "leader_pct_border", "21kPa") == pytest.approx(2.0)
    assert mg.highest(df, "leader_pct_border", "21kPa", alpha=0.05) == pytest.approx(2 - T95_4 * se, abs=1e-5)
    # the bound clears 0 exactly when scipy's one-sided two-sample t-test rejects at 0.05
    from scipy.stats import ttest_ind
    p = ttest_ind([2, 3, 4], [0, 1, 2], alternative="greater").pvalue
    assert (p < 0.05) == (mg.highest(df, "leader_pct_border", "21kPa", alpha=0.05) > 0)


def test_equivalence_needs_enough_runs_to_hold():
    # equal means: point margin = tolerance; at 3 runs a side the interval is wider than +-1 sd
    three = subs_table({"9.4kPa": [0, 1, 2], "33kPa": [0, 1, 2]})
    assert mg.similar(three, "leader_pct_border", ["9.4kPa", "33kPa"], 1.0) == pytest.approx(1.0)
    eq3 = mg.similar(three, "leader_pct_border", ["9.4kPa", "33kPa"], 1.0, alpha=0.05)
    assert eq3 == pytest.approx(1 - T95_4 * math.sqrt(2 / 3), abs=1e-5) and eq3 < 0
    rng = np.random.default_rng(1)
    a = rng.normal(0, 1, 12)
    twelve = subs_table({"9.4kPa": list(a), "33kPa": list(a - a.mean() + a.mean())})
    eq12 = mg.similar(twelve, "leader_pct_border", ["9.4kPa", "33kPa"], 1.0, alpha=0.05)
    assert eq12 == pytest.approx(1 - T95_22 * math.sqrt(2 / 12), abs=1e-5) and eq12 > 0


def test_flat_and_slope_bounds_by_hand():
    df = sweep_table({100: [1, 2, 3], 900: [1, 2, 3]})                 # flat, sd 1
    assert mg.flat(df, "leader_pct_border", "Fcable", 1.0, alpha=0.05) == \
        pytest.approx(1 - T95_4 * math.sqrt(2 / 3), abs=1e-5)
    rise = sweep_table({0: [0, 1, 2], 1: [2, 3, 4]}, x="Fmax")          # change 2 sd over the range
    sxx = 6 * 0.25
    assert mg.slope(rise, "leader_pct_border", "Fmax", alpha=0.05) == \
        pytest.approx(2 - T95_4 * 1 / math.sqrt(sxx), abs=1e-5)
