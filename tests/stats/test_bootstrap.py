"""leadercells.stats.bootstrap: the run bootstrap resamples runs, not cells."""


import numpy as np
import pytest

from leadercells import stats as st
from leadercells.stats.bootstrap import bootstrap_difference, run_weights


def test_bootstrap_resamples_runs_not_cells():
    # run A: 100 event samples of 1; run B: 1 event sample of 0; controls 0 in both
    weights = run_weights(2, 4000, np.random.default_rng(0))
    got = bootstrap_difference([100.0, 0.0], [100, 1], [0.0, 0.0], [5, 5], weights)
    assert got["event_mean"] == pytest.approx(100 / 101) and got["difference"] == pytest.approx(100 / 101)
    # a quarter of the resamples hold run B twice (difference 0), a quarter run A twice (1)
    assert got["ci_low"] == 0.0 and got["ci_high"] == 1.0
    none = bootstrap_difference([0.0], [0], [1.0], [1], run_weights(1, 10, np.random.default_rng(0)))
    assert np.isnan(none["event_mean"]) and np.isnan(none["ci_low"])


def test_the_bootstrap_has_its_own_stream_per_label():
    a = st.bootstrap_rng(0, "9.4kPa").integers(0, 2**32, 3)
    assert (a == st.bootstrap_rng(0, "9.4kPa").integers(0, 2**32, 3)).all()
    assert not (a == st.bootstrap_rng(0, "21kPa").integers(0, 2**32, 3)).all()
    assert not (a == st.bootstrap_rng(1, "9.4kPa").integers(0, 2**32, 3)).all()
    assert not (a == np.random.default_rng([0, 1]).integers(0, 2**32, 3)).all()   # the old stream
