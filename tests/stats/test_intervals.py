"""leadercells.stats.intervals: one-sample tests and their power, trends and their blocked
version, the seeds a test needs; known answers."""

import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats as sps

from leadercells import stats
from leadercells import stats as st


def test_one_sample_known_answers_and_its_power():
    v = np.array([0.6, 0.7, 0.8, 0.9, 0.75, 0.65])
    out = st.one_sample(v, 0.5, alternative="greater")
    assert out["p"] == pytest.approx(sps.ttest_1samp(v, 0.5, alternative="greater").pvalue)
    assert (out["n"], out["df"]) == (6, 5) and out["mean"] == pytest.approx(v.mean())
    assert np.isnan(st.one_sample(np.full(4, 0.7), 0.5)["p"])            # no spread: no t
    assert "zero variance" in st.one_sample(np.full(4, 0.7), 0.5)["note"]
    assert np.isnan(st.one_sample([1.0], 0.5)["p"])
    rng = np.random.default_rng(2)
    n, trials = 6, 6000
    # one_sample's detectable shift of a one-sided test at alpha is the two-sided one at 2 alpha
    shift = st.detectable_paired(n, 1.0, 0.1)
    assert st.one_sample(np.array([0.1, -0.2, 0.3, 0.0, 0.4, -0.1]), 0.0, "greater", 0.05)[
        "min_detectable"] == pytest.approx(shift * np.std([0.1, -0.2, 0.3, 0.0, 0.4, -0.1], ddof=1))
    x = shift + rng.standard_normal((trials, n))
    p = sps.ttest_1samp(x, 0.0, axis=1, alternative="greater").pvalue
    assert (p < 0.05).mean() == pytest.approx(0.8, abs=0.02)


def test_trend_slope_and_its_blocked_version():
    x = np.repeat([1.0, 2.0, 3.0, 4.0], 5)
    seed = np.tile(np.arange(5), 4)
    rng = np.random.default_rng(0)
    y = 2.0 * x + 10.0 * seed + 0.1 * rng.standard_normal(x.size)     # a large seed effect
    df = pd.DataFrame({"x": x, "y": y, "seed": seed})
    free = st.trend(df, "x", "y")
    blocked = st.trend(df, "x", "y", block="seed")
    import statsmodels.api as sm
    fit = sm.OLS(y, sm.add_constant(x)).fit()
    assert free["slope"] == pytest.approx(fit.params[1]) and free["p"] == pytest.approx(fit.pvalues[1])
    assert blocked["slope"] == pytest.approx(2.0, abs=0.02) and blocked["p"] < 1e-10 < free["p"]
    assert st.trend(df.assign(y=1.0), "x", "y")["slope"] == 0.0
    assert np.isnan(st.trend(df.iloc[:2], "x", "y")["p"])


def test_seeds_to_detect_scales_with_the_square_of_the_ratio():
    assert stats.seeds_to_detect(24, 2.0, 1.0) == 96
    assert stats.seeds_to_detect(24, 1.0, 2.0) == 6
    assert stats.seeds_to_detect(24, 1.0, 0.0) == math.inf
    assert math.isnan(stats.seeds_to_detect(24, float("nan"), 1.0))
    # the exact detectable difference of a Bonferroni t-test at those seeds: the scaling errs on
    # the safe side (the t quantiles fall with n), by less than 3 %
    d24 = stats.detectable_ttest(24, 24, 1.0, 0.05 / 3)
    n = stats.seeds_to_detect(24, d24, d24 / 2)
    assert 0.97 * d24 / 2 < stats.detectable_ttest(n, n, 1.0, 0.05 / 3) <= d24 / 2
