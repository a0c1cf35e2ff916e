"""Density: the pair sum returns the number density of a uniform sheet; the grid agrees with it."""

import numpy as np
import pytest
from conftest import CONFIG

import leadercells as lc
from leadercells.model.density import grid_density, pair_density
from leadercells.model.seeding import seed_monolayer


def test_pair_density_of_a_uniform_lattice_is_its_number_density():
    d = 17.0
    a = np.arange(-30, 31) * d
    X, Y = np.meshgrid(a, a)
    x = np.c_[X.ravel(), Y.ravel()]
    rho = pair_density(x, 35.0)
    centre = np.hypot(*x.T) < 100
    np.testing.assert_allclose(rho[centre], 1 / d ** 2, rtol=1e-4)


@pytest.mark.parametrize("h", [4.0, 8.0])
def test_grid_density_within_one_percent_of_pair_sum(h):
    p = lc.resolve_params(CONFIG, "33kPa")
    x = seed_monolayer(p, np.random.default_rng(0)).x
    exact = pair_density(x, p.sigma_G)
    err = np.abs(grid_density(x, p.sigma_G, h) / exact - 1)
    assert err.max() < 0.02 and err.mean() < 0.01
