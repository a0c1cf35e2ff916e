"""leadercells.measure.events.quantities: the per-sample numbers (edge and interior order, site
and ring divergence, the density behind, the followers' strip, the grid-free divergence) on
known answers. Each fails under one of the mutants the review ran: edge and interior swapped,
site and ring swapped, the density behind negated or read ahead, border normals pointing inward."""

import numpy as np
import pytest
from testkit.events import config, disc_maps

from leadercells.measure import events as ev


def test_map_quantities_edge_interior_site_ring_behind_known_answers():
    cfg = config()
    # order 0.9 within 50 um of the border (the border runs along v = +30: distance |v - 30|),
    # 0.2 deeper; divergence 0.5 /h within the 20 um site, -0.1 /h in the ring; density 1 + v/100
    maps, U, V = disc_maps(
        cfg, border_distance=lambda U, V: np.abs(V - 30.0),
        order=lambda U, V: np.where(np.abs(V - 30.0) <= 50.0, 0.9, 0.2),
        divergence=lambda U, V: np.where(np.hypot(U, V) <= 20.0, 0.5, -0.1),
        density_rel=lambda U, V: 1.0 + V / 100.0)
    q = ev.map_quantities(maps, ev.map_axis(cfg), cfg)
    assert q["order_edge"][0] == pytest.approx(0.9)
    assert q["order_interior"][0] == pytest.approx(0.2)
    assert q["divergence_site"][0] == pytest.approx(0.5)
    assert q["divergence_ring"][0] == pytest.approx(-0.1)
    # the half-disc behind (v < 0) of density 1 + v/100: its mean is 1 + mean(v)/100 < 1
    disc = np.hypot(U, V) <= 100.0
    behind = disc & (V < 0)
    assert q["density_behind"][0] == pytest.approx(1.0 + V[behind].mean() / 100.0)
    assert q["density_behind"][0] < 0.7


def test_followers_density_in_the_strip_directly_behind():
    # a column of followers behind the cell (along -e_v), their density 1 - v/100: 1.1 .. 2.0
    v = -np.arange(10.0, 101.0, 10.0)
    xy = np.column_stack([np.zeros_like(v), v])
    rho = 1.0 - v / 100.0
    follower = np.ones(v.size, bool)
    # decoys: followers ahead (v > 0) and beside the strip (|u| > 20), a border cell inside it
    xy = np.vstack([xy, [[0.0, 30.0], [0.0, 60.0], [25.0, -30.0], [-40.0, -50.0], [5.0, -40.0]]])
    rho = np.concatenate([rho, [9.0, 9.0, 9.0, 9.0, 9.0]])
    follower = np.concatenate([follower, [True, True, True, True, False]])
    got = ev.follower_density_behind(xy, rho, follower, (0.0, 0.0), (0.0, 1.0), 40.0, 80.0)
    assert got == pytest.approx(np.mean(1.0 - v[v >= -80] / 100.0))       # 1.45: v = -10 .. -80
    # the same sheet turned by 90 degrees, with the outward direction turned with it
    R = np.array([[0.0, -1.0], [1.0, 0.0]])
    assert ev.follower_density_behind(xy @ R.T, rho, follower, (0.0, 0.0), R @ [0.0, 1.0],
                                      40.0, 80.0) == pytest.approx(got)
    # turned round, the strip holds the two followers that were ahead
    assert ev.follower_density_behind(xy, rho, follower, (0.0, 0.0), (0.0, -1.0), 40.0, 80.0) == 9.0
    # nobody behind: NaN
    assert np.isnan(ev.follower_density_behind(xy, rho, follower, (0.0, 500.0), (0.0, -1.0), 40.0, 80.0))


def test_local_divergence_of_a_source_is_twice_its_rate():
    rng = np.random.default_rng(3)
    site = np.array([50.0, -20.0])
    xy = site + rng.uniform(-60, 60, size=(300, 2))
    k = 0.3
    vel = k * (xy - site) + np.array([2.0, -1.0])       # a source at the site, on a drift
    assert ev.local_divergence(xy, vel, site, 30.0) == pytest.approx(2 * k, rel=1e-9)
    rot = np.column_stack([-(xy - site)[:, 1], (xy - site)[:, 0]])  # a rotation: no divergence
    assert ev.local_divergence(xy, rot, site, 30.0) == pytest.approx(0.0, abs=1e-9)
    # only the cells within the radius count: a sink outside it changes nothing
    far = np.hypot(*(xy - site).T) > 30.0
    vel2 = np.where(far[:, None], -5.0 * (xy - site), vel)
    assert ev.local_divergence(xy, vel2, site, 30.0) == pytest.approx(2 * k, rel=1e-9)
    assert np.isnan(ev.local_divergence(xy[:2], vel[:2], site, 1e3))      # fewer than 3 cells
