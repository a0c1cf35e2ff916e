"""leadercells.measure.seeding_stats: the sector neighbours and neighbour statistics of Table 1
on lattices, random points and a hand-built star."""

import math

import numpy as np
import pandas as pd
import pytest
from testkit import brute_sector_neighbours, hex_disc

from leadercells.measure import seeding_stats as ss
from leadercells.measure.seeding_stats import seeding_runs, table1, table1_from_seeding


@pytest.mark.parametrize("rotation", [30.0, 17.0])
def test_sector_neighbours_hexagonal_lattice(rotation):
    a = 18.0
    xy = hex_disc(a, 8 * a * 0.8, rotation)
    idx, dist = ss.sector_neighbours(xy, 35.0, return_distance=True)
    interior = np.hypot(*xy.T) < 8 * a * 0.8 - 2.5 * a
    assert interior.sum() > 30
    np.testing.assert_allclose(dist[interior], a, rtol=1e-12)
    # each interior cell's six neighbours are distinct
    assert all(len(set(row)) == 6 for row in idx[interior])
    only_interior = np.where(interior[:, None], idx, -1)
    ang = ss.neighbour_angles(xy, only_interior)
    assert ang.size == 6 * interior.sum()
    np.testing.assert_allclose(ang, 60.0, atol=1e-9)
    # with r_cut below the second shell (sqrt(3) a), every neighbour of every cell is at distance a
    st = ss.neighbour_stats(xy, r_cut=25.0)
    assert st["distance_mean"] == pytest.approx(a) and st["distance_sd"] == pytest.approx(0, abs=1e-9)
    assert st["angle_mean"] == pytest.approx(60) and st["angle_sd"] == pytest.approx(0, abs=1e-9)
    assert st["n_full_cells"] >= interior.sum()


def test_sector_neighbours_equal_brute_force_on_random_points():
    rng = np.random.default_rng(5)
    xy = rng.uniform(0, 150, (160, 2))
    idx = ss.sector_neighbours(xy, 35.0)
    np.testing.assert_array_equal(idx, brute_sector_neighbours(xy, 35.0))
    st = ss.neighbour_stats(xy, 35.0)
    assert st["distances"].size == (idx >= 0).sum()
    full = (idx >= 0).all(axis=1).sum()
    assert full > 10 and st["angles"].size == 6 * full
    np.testing.assert_allclose(st["angles"].reshape(-1, 6).sum(axis=1), 360.0)
    assert st["distance_sd"] == pytest.approx(np.std(st["distances"]))


def test_neighbour_stats_empty_and_single():
    st = ss.neighbour_stats(np.array([[0.0, 0.0]]))
    assert math.isnan(st["distance_mean"]) and st["distances"].size == 0 and st["n_full_cells"] == 0


def test_sector_neighbours_of_a_hand_built_star():
    # cell 0 at the origin; in sector k a near cell at 30 + 60 k degrees, 10 + k um away, and a
    # farther decoy in the same sector; sector 5's only cell is beyond r_cut = 35 um
    pts, expected = [[0.0, 0.0]], []
    for k in range(5):
        near, far = np.radians(60 * k + 30), np.radians(60 * k + 50)
        expected.append(len(pts))
        pts += [[(10 + k) * np.cos(near), (10 + k) * np.sin(near)],
                [(20 + k) * np.cos(far), (20 + k) * np.sin(far)]]
    pts.append([36.0 * np.cos(np.radians(330)), 36.0 * np.sin(np.radians(330))])
    xy = np.array(pts)
    idx, dist = ss.sector_neighbours(xy, 35.0, return_distance=True)
    np.testing.assert_array_equal(idx[0], expected + [-1])
    np.testing.assert_allclose(dist[0, :5], [10, 11, 12, 13, 14])
    assert np.isnan(dist[0, 5])
    # the near cell of sector 0 (at 30 degrees from the origin) sees the origin at 210 degrees
    assert idx[1, 3] == 0 and dist[1, 3] == pytest.approx(10.0)
    # every neighbour's angle lies in its sector
    ang = np.degrees(np.arctan2(*(xy[idx[0, :5]] - xy[0]).T[::-1])) % 360
    np.testing.assert_array_equal(ang // 60, np.arange(5))


def _seeded_run(substrate, seed, jitter):
    from testkit.runs import synthetic_run

    ds = synthetic_run(substrate, seed=seed)
    rng = np.random.default_rng(seed)
    for v in ("x", "y"):
        ds[v].values[0] += (jitter * rng.standard_normal(ds[v].shape[1])).astype(np.float32)
    return ds


def test_table1_of_any_subset_of_runs_comes_from_the_per_run_seeding_table():
    runs = [_seeded_run(s, k, 1.5) for s in ("21kPa", "33kPa") for k in range(3)]
    seeding = seeding_runs(runs)
    assert list(seeding["seed"]) == [0, 1, 2, 0, 1, 2]
    pd.testing.assert_frame_equal(table1_from_seeding(seeding), table1(runs), check_exact=False,
                                  rtol=1e-12)
    part = table1_from_seeding(seeding[seeding["seed"].isin([0, 2])])
    direct = table1([r for r in runs if int(r.attrs["seed"]) in (0, 2)])
    pd.testing.assert_frame_equal(part, direct, check_exact=False, rtol=1e-12)
    assert part["n_seeds"].tolist() == [2, 2]
    assert part["distance_sd_um"].iloc[0] != table1(runs)["distance_sd_um"].iloc[0]
