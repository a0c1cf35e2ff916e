"""leadercells.geometry.sectors: the nearest cell per 60-degree sector against brute force, and
under a rotation by 60 degrees."""

import numpy as np
from testkit import brute_sector_neighbours

from leadercells import geometry as g


def test_sector_neighbours_equal_brute_force():
    rng = np.random.default_rng(1)
    xy = rng.uniform(0, 150, (180, 2))
    np.testing.assert_array_equal(g.sector_neighbours(xy, 35.0), brute_sector_neighbours(xy, 35.0))


def test_sector_neighbours_rotation_by_60_degrees_shifts_sectors():
    rng = np.random.default_rng(2)
    xy = rng.uniform(0, 150, (150, 2))
    c, s = np.cos(np.pi / 3), np.sin(np.pi / 3)
    rot = xy @ np.array([[c, s], [-s, c]])
    a = g.sector_neighbours(xy, 35.0)
    b = g.sector_neighbours(rot, 35.0)
    # sector k of the input is sector k+1 of the rotated input (ties at edges are measure-zero)
    np.testing.assert_array_equal(np.roll(a, 1, axis=1), b)
