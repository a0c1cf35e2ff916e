"""leadercells.model.division: eq. 7's density exponent in the division rate, daughters' ids,
parents and birth times."""

import numpy as np
import pytest
from testkit import CONFIG, state_at

import leadercells as lc
from leadercells.model.division import divide, dividing_cells, division_time


def test_division_rate_has_eq7s_density_exponent():
    # Eq 7 written out here: T(rho) = T0 (1 + (rho/rho0)^4); a cell divides with probability
    # dt / T per step. At rho = 0.5 rho0 and 1.5 rho0 the rates differ by (1 + 1.5^4)/(1 + 0.5^4)
    # = 5.71; exponent 2 would give 2.6, exponent 1 would give 1.67.
    p = lc.resolve_params(CONFIG, "33kPa", {"T0": 0.5})   # short T0: many events per draw
    rng = np.random.default_rng(0)
    n = 400_000
    counts = {}
    for ratio in (0.5, 1.5):
        rho = np.full(n, ratio * p.rho0)
        counts[ratio] = len(dividing_cells(rho, p.dt, p, rng))
        expected = n * p.dt / (0.5 * (1 + ratio ** 4))
        assert abs(counts[ratio] - expected) < 4 * np.sqrt(expected), ratio
    assert counts[0.5] / counts[1.5] == pytest.approx(6.0625 / 1.0625, rel=0.05)
    assert division_time(np.array([0.0, 1.0, 2.0]) * p.rho0, p) == pytest.approx(
        [0.5, 1.0, 8.5])


def test_divide_gives_new_ids_parents_and_birth_times():
    p = lc.resolve_params(CONFIG, "33kPa")
    st = state_at([[0, 0], [50, 0], [0, 50]], v=np.array([[1.0, 2], [3, 4], [5, 6]]))
    st.t = 2.5
    out = divide(st, np.array([1]), p, np.random.default_rng(0))
    assert out.n == 4 and out.next_id == 5
    np.testing.assert_array_equal(out.ids, [0, 3, 2, 4])
    np.testing.assert_array_equal(out.parent, [-1, 1, -1, 1])
    np.testing.assert_allclose(out.birth, [0, 2.5, 0, 2.5])
    assert np.hypot(*(out.x[1] - out.x[3])) == pytest.approx(p.division_distance)
    np.testing.assert_allclose((out.x[1] + out.x[3]) / 2, [50, 0])
    np.testing.assert_allclose(out.v[3], [3, 4])
