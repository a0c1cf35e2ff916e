"""The Ornstein-Uhlenbeck noise (leadercells.model.noise): its stationary variance and
correlation, and the coarse noise that reproduces the fine path."""
import numpy as np
import pytest

from leadercells.model.noise import ou_update


def test_ou_update_stationary_variance_and_correlation():
    tau, dt = 1.39, 0.05
    rng = np.random.default_rng(0)
    eta = rng.standard_normal(20000) * np.sqrt(1 / (2 * tau))
    start = eta.copy()
    for _ in range(40):
        eta = ou_update(eta, dt, tau, rng.standard_normal(eta.shape))
    assert eta.var() == pytest.approx(1 / (2 * tau), rel=0.03)
    corr = np.corrcoef(start, eta)[0, 1]
    assert corr == pytest.approx(np.exp(-40 * dt / tau), abs=0.02)


def test_coarse_noise_reproduces_the_fine_ou_path():
    from leadercells.model.noise import coarse_noise
    rng = np.random.default_rng(0)
    tau, dtf, m = 1.39, 0.001, 20
    xi = rng.standard_normal((400, 7, 2))
    fine = coarse = np.full((7, 2), 0.3)
    for k in range(400):
        fine = ou_update(fine, dtf, tau, xi[k])
    xc = coarse_noise(xi, m, dtf, tau)
    assert xc.shape == (20, 7, 2)
    for k in range(20):
        coarse = ou_update(coarse, m * dtf, tau, xc[k])
    np.testing.assert_allclose(coarse, fine, atol=1e-12)
    big = coarse_noise(rng.standard_normal((50 * 2000, 1, 1)), 50, dtf, tau)
    assert big.var() == pytest.approx(1.0, rel=0.1)                # still standard normal
