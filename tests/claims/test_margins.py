"""The claims margins, constraints and distance of leadercells.claims.margins on hand-built
summary tables, against values computed by hand."""

import math

import numpy as np
import pandas as pd
import pytest

from leadercells.claims import margins as mg
from leadercells.claims.definitions import claim_part


def subs_table(values: dict, column="leader_pct_border") -> pd.DataFrame:
    """substrate -> list of values, one row per value."""
    return pd.DataFrame([{"substrate": s, "seed": i, column: v}
                         for s, vs in values.items() for i, v in enumerate(vs)])


def sweep_table(values: dict, x="Fcable", column="leader_pct_border") -> pd.DataFrame:
    return pd.DataFrame([{"substrate": "33kPa", x: lv, column: v}
                         for lv, vs in values.items() for v in vs])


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


def test_claims_loss_hinge_clipped_at_both_ends():
    loss, terms = mg.claims_loss({"a": 2.0, "b": 0.25, "c": -5.0, "d": float("nan"),
                                  "e": math.inf}, weights={"b": 2.0}, cap=1.0)
    assert terms == {"a": 0.0, "b": 1.5, "c": 2.0, "d": 2.0, "e": 0.0}
    assert loss == pytest.approx(5.5)
    _, terms = mg.claims_loss({"a": 0.5}, caps={"a": 2.0})
    assert terms["a"] == pytest.approx(1.5)


def test_margin_dispatch_reads_the_scene():
    tables = {"substrates": subs_table({"9.4kPa": [1, 2, 3], "21kPa": [4, 5, 6]}),
              "fcable": sweep_table({100: [1, 2, 3], 900: [2, 3, 4]})}
    assert mg.margin("claim1_top", tables) == pytest.approx(3.0)
    assert mg.margin(claim_part("claim1_top"), tables) == pytest.approx(3.0)
    assert mg.margin("claim6_flat", tables, tolerance=2.0) == pytest.approx(1.0)
    # a scene whose runs all went unstable has no measurement column: the margin is NaN
    unstable = {"substrates": pd.DataFrame({"substrate": ["21kPa"], "status": ["unstable"]})}
    assert math.isnan(mg.margin("claim1_top", unstable))
    with pytest.raises(KeyError, match=r"'claim9_top' is not a claim part \(known: claim1_top"):
        mg.margin("claim9_top", tables)


def test_sanity_constraints_by_hand():
    subs = pd.DataFrame({
        "substrate": ["9.4kPa", "9.4kPa", "21kPa", "21kPa"],
        "n_fingers": [0, 1, 3, 3],            # means 0.5, 3
        "off_sheet_pct": [1.0, 3.0, 0.0, 0.0],  # means 2, 0
        "psi6": [0.05, 0.05, 0.02, 0.04],
        "facet": [0.01, 0.01, 0.07, 0.07],
        "normalised_area": [1.2, 1.2, 2.0, 2.0],
    })
    c = mg.sanity_constraints(subs, {"min_fingers": 1.0, "max_off_sheet_pct": 2.5, "max_psi6": 0.1,
                                     "max_facet": 0.06, "area_range": [1.3, 3.5]})
    assert c["fingers"] == pytest.approx(0.5)          # 1 - 0.5: infeasible by half a finger
    assert c["off_sheet"] == pytest.approx(-0.5)       # 2 - 2.5
    assert c["psi6"] == pytest.approx(-0.05)
    assert c["facet"] == pytest.approx(0.01)
    assert c["area"] == pytest.approx(0.1)             # 1.3 - 1.2
    assert mg.sanity_constraints(subs.drop(columns="psi6"), {"min_fingers": 1, "max_off_sheet_pct": 2,
                                 "max_psi6": 0.1, "max_facet": 0.06,
                                 "area_range": [1.3, 3.5]})["psi6"] == math.inf


def test_log_distance_by_hand():
    base = {("Fmax", "21kPa"): 1900.0, ("U3", "21kPa"): 2.0}
    assert mg.log_distance(base, base) == 0.0
    assert mg.log_distance(base, {("Fmax", "21kPa"): 3800.0}) == pytest.approx(math.log(2))
    both = {("Fmax", "21kPa"): 950.0, ("U3", "21kPa"): 4.0}
    assert mg.log_distance(base, both) == pytest.approx(math.sqrt(2) * math.log(2))
    with pytest.raises(ValueError, match="positive"):
        mg.log_distance({("F0", "x"): 0.0}, {("F0", "x"): 1.0})


# --- interval readings and the held loss -------------------------------------------------------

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


def test_held_loss_ranks_the_count_first():
    many_weak = {"a": 0.01, "b": 0.01, "c": -10.0}      # two held, one hopeless
    one_strong = {"a": 1.0, "b": -0.01, "c": -0.01}      # one held, the others close
    assert mg.held_loss(many_weak, True)[1:] == (2, pytest.approx(-9.98))
    assert mg.held_loss(many_weak, True)[0] < mg.held_loss(one_strong, True)[0]
    # among equal counts, the larger sum of bounds ranks first
    assert mg.held_loss({"a": 0.5, "b": -1}, True)[0] < mg.held_loss({"a": 0.5, "b": -2}, True)[0]
    # NaN counts as not held and as -floor; an infeasible trial ranks behind every feasible one
    assert mg.held_loss({"a": float("nan")}, True)[1:] == (0, -10.0)
    worst_feasible = mg.held_loss({"a": -10.0, "b": float("nan")}, True)[0]
    assert mg.held_loss({"a": 1.0, "b": 1.0}, False, violation=0.1)[0] > worst_feasible
    assert mg.held_loss({"a": 1.0}, False, 0.1)[0] < mg.held_loss({"a": 1.0}, False, 5.0)[0]


def test_sanity_bounds_give_few_seeds_the_benefit_of_the_doubt():
    rows = [{"substrate": s, "n_fingers": f, "off_sheet_pct": 0.5, "psi6": 0.02, "facet": 0.02,
             "normalised_area": 2.0} for s, fs in (("21kPa", [0, 1, 1]), ("33kPa", [3, 3, 3]))
            for f in fs]
    limits = {"min_fingers": 1.0, "max_off_sheet_pct": 2.0, "max_psi6": 0.1, "max_facet": 0.06,
              "area_range": [1.3, 3.5]}
    df = pd.DataFrame(rows)
    plain = mg.sanity_constraints(df, limits)
    assert plain["fingers"] == pytest.approx(1 - 2 / 3)              # mean 0.67 < 1: infeasible
    # one-sided bound at 0.05: 2/3 + t(0.95, 2) sd / sqrt(3) = 0.667 + 2.92 x 0.577 / 1.732
    lenient = mg.sanity_constraints(df, limits, alpha=0.05)
    assert lenient["fingers"] == pytest.approx(1 - (2 / 3 + 2.919986 * np.std([0, 1, 1], ddof=1) / math.sqrt(3)), abs=1e-5)
    assert lenient["fingers"] < 0 < plain["fingers"]
    assert lenient["off_sheet"] == plain["off_sheet"]                # no spread: no slack
