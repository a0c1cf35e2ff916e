"""leadercells.studies.numerics.errors: the pathwise error (zero against itself, falling with
dt on a shared noise path), the Pareto front, the observed order, the statistical error."""

from __future__ import annotations

import numpy as np
import pytest
from testkit import CONFIG

import leadercells as lc
from leadercells.model.noise import coarse_noise
from leadercells.studies import numerics as nm


def test_pathwise_error_of_a_run_against_itself_is_zero_and_positive_when_perturbed():
    rng = np.random.default_rng(0)
    x = rng.normal(size=(50, 2)) * 100
    assert nm.pathwise_error(x, x) == 0.0
    y = x.copy()
    y[3] += [3.0, 4.0]                                   # one cell off by 5 um
    assert nm.pathwise_error(y, x) == pytest.approx(5.0 / np.sqrt(50))
    stats = nm.pathwise_error_stats(y, x, jump=1.0)
    assert stats["median"] == 0.0 and stats["max"] == pytest.approx(5.0) and stats["n_jump"] == 1
    assert np.isnan(nm.pathwise_error(x[:10], x))        # different cells: not comparable
    z = x.copy()
    z[0, 0] = np.nan
    assert np.isnan(nm.pathwise_error(z, x))


def test_pareto_front_of_a_known_point_set():
    cost = [1, 2, 3, 4, 2, 5, np.nan, 1]
    err = [9, 5, 2, 1, 6, 1, 0.1, 9]
    # (2,6) dominated by (2,5); (5,1) by (4,1); the NaN point is never on the front;
    # (1,9) twice: equal points do not dominate each other.
    assert nm.pareto_front(cost, err).tolist() == [True, True, True, True, False, False, False,
                                                   True]


@pytest.mark.parametrize("p", [0.5, 1.0, 2.0])
def test_observed_order_recovers_the_exponent(p):
    dt = np.array([1 / 600, 1 / 300, 1 / 120, 1 / 60, 1 / 24])
    got, c, n = nm.observed_order(dt, 3.0 * dt ** p)
    assert got == pytest.approx(p) and c == pytest.approx(3.0) and n == 5
    noisy = 3.0 * dt ** p * np.exp(np.random.default_rng(1).normal(0, 0.05, dt.size))
    assert nm.observed_order(dt, noisy)[0] == pytest.approx(p, abs=0.1)
    # zeros (the reference itself) and NaN (a failed run) are ignored
    e = 3.0 * dt ** p
    e[0], e[1] = 0.0, np.nan
    assert nm.observed_order(dt, e)[0] == pytest.approx(p)
    assert np.isnan(nm.observed_order(dt[:1], e[:1])[0])


def test_statistical_error_and_its_resolution():
    rng = np.random.default_rng(2)
    ref = rng.normal(10.0, 2.0, 6)
    same = nm.statistical_error(ref, ref)
    assert same["error"] == 0 and same["consistent"]
    assert same["resolution"] == pytest.approx(np.sqrt(2 / 6))   # equal spreads: sqrt(2/n)
    far = nm.statistical_error(ref + 5 * ref.std(ddof=1), ref)
    assert far["error"] == pytest.approx(5.0) and not far["consistent"]
    # Bonferroni: 2.3 standard errors fail a single test (bound 1.96) and pass one of six (2.64)
    shift = 2.3 * ref.std(ddof=1) * np.sqrt(2 / 6)
    assert not nm.statistical_error(ref + shift, ref, 0.05, 1)["consistent"]
    assert nm.statistical_error(ref + shift, ref, 0.05, 6)["consistent"]
    flat = nm.statistical_error([0, 0, 0], [0, 0, 0])
    assert flat["error"] == 0 and flat["consistent"]
    assert nm.statistical_error([1, 1], [0, 0, 0])["error"] == np.inf
    assert nm.statistical_error([1, 3], [2, 2, 2])["error"] == pytest.approx(0.0)
    assert nm.statistical_error([2, 4], [2, 2, 2])["error"] == pytest.approx(1 / 1.0)  # pooled sd 1


def test_exponential_pathwise_error_falls_with_dt_on_a_shared_noise_path():
    """A tiny monolayer (60 cells), division off, one noise path on the 1/1200 h grid, 0.25 h."""
    over = {"n_cells": 60, "diameter": 136.0, "T0": 1e12, "border_interval": 1,
            "density_interval": 1}
    window, fine = 0.25, 1 / 1200
    base = lc.resolve_params(CONFIG, "33kPa", over)
    xi = np.random.default_rng(7).standard_normal((round(window / fine), base.n_cells, 2))
    ends = {}
    for k in (1200, 240, 60):
        m = 1200 // k
        p = lc.resolve_params(CONFIG, "33kPa", {**over, "dt": 1 / k, "record_interval": window})
        ds = lc.simulate("33kPa", 0, hours=window, params=p, record=[0.0, window],
                         noise_xi=xi if m == 1 else coarse_noise(xi, m, fine, p.tau))
        ends[k] = np.c_[ds.x.values[-1], ds.y.values[-1]].astype(float)
    e240 = nm.pathwise_error(ends[240], ends[1200])
    e60 = nm.pathwise_error(ends[60], ends[1200])
    assert 0 < e240 < e60
    assert nm.pathwise_error(ends[1200], ends[1200]) == 0
