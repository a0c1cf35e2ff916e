"""leadercells.model.seeding: the seeded monolayer's neighbour distances and angles match Table 1."""

import numpy as np
import pytest
from testkit import CONFIG

import leadercells as lc


@pytest.mark.parametrize("substrate,dist_mean,dist_sd", [("9.4kPa", 19.56, 4.84),
                                                         ("21kPa", 17.69, 3.99),
                                                         ("33kPa", 18.50, 4.26)])
def test_seeding_matches_table1(substrate, dist_mean, dist_sd):
    from leadercells.measure.seeding_stats import neighbour_stats
    from leadercells.model.seeding import seed_monolayer
    p = lc.resolve_params(CONFIG, substrate)
    d, a = [], []
    for seed in range(2):
        st = seed_monolayer(p, np.random.default_rng(seed))
        s = neighbour_stats(st.x, r_cut=35.0)
        d.append(s["distances"])
        a.append(s["angles"])
    d, a = np.concatenate(d), np.concatenate(a)
    assert d.mean() == pytest.approx(dist_mean, rel=0.1)
    assert d.std() == pytest.approx(dist_sd, rel=0.1)
    assert a.mean() == pytest.approx(60.0, rel=0.1)
    assert a.std() == pytest.approx(19.2, rel=0.1)
