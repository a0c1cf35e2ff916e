"""Geometry known answers: curvature, normals, loops, sector neighbours against brute force."""

import numpy as np
import pytest

from leadercells import geometry as g

from conftest import hex_disc


def disc_with_ring(radius, d):
    """A hexagonal disc of spacing d inside a ring of points at `radius`; (points, ring size)."""
    pts = hex_disc(d, radius - 0.6 * d - 1e-6)
    th = np.linspace(0, 2 * np.pi, int(2 * np.pi * radius / d), endpoint=False)
    return np.vstack([np.c_[radius * np.cos(th), radius * np.sin(th)], pts]), len(th)


@pytest.mark.parametrize("R", [40.0, 100.0, 250.0])
def test_circle_curvature_is_minus_one_over_R(R):
    th = np.linspace(0, 2 * np.pi, 50, endpoint=False)
    loop = np.c_[R * np.cos(th), R * np.sin(th)] + [13.0, -7.0]
    np.testing.assert_allclose(g.circle_curvature(loop), -1.0 / R, rtol=1e-9)
    np.testing.assert_allclose(g.circle_curvature(loop, k=3), -1.0 / R, rtol=1e-9)
    np.testing.assert_allclose(g.tangent_curvature(loop), -1.0 / R, rtol=2e-3)
    n = g.outward_normals(loop)
    np.testing.assert_allclose(n, (loop - [13.0, -7.0]) / R, atol=1e-12)


def test_notch_is_positive_and_tip_negative():
    # counter-clockwise square with a notch pushed inward on the bottom edge and a tip outward
    loop = np.array([[0, 0], [10, 0], [20, 6], [30, 0], [40, 0], [40, 40], [20, 50], [0, 40]],
                    float)
    H = g.circle_curvature(loop)
    assert H[2] > 0          # the notch (right turn on a CCW loop) is concave
    assert H[6] < 0          # the tip is convex
    assert g.tangent_curvature(loop)[2] > 0


def test_polygon_area_and_orientation():
    sq = np.array([[0, 0], [2, 0], [2, 3], [0, 3]], float)
    assert g.polygon_area(sq) == pytest.approx(6.0)
    assert g.polygon_area(sq[::-1]) == pytest.approx(-6.0)


def test_alpha_shape_outer_loop_of_a_disc():
    xy, n_ring = disc_with_ring(100.0, 10.0)
    loops, labels = g.alpha_shape_loops(xy, 16.0)
    outer = loops[0]
    assert set(outer) == set(range(n_ring))             # exactly the ring, each once
    assert g.polygon_area(xy[outer]) > 0                 # counter-clockwise
    assert len(set(labels)) == 1


def test_alpha_shape_detached_piece_and_hole():
    xy, n_ring = disc_with_ring(100.0, 10.0)
    far = np.array([[300.0, 0.0], [305.0, 8.0], [310.0, 0.0]])
    holed = xy[np.hypot(*xy.T) > 30]                     # an annulus: outer loop CCW, hole CW
    loops, labels = g.alpha_shape_loops(np.vstack([holed, far]), 16.0)
    areas = [g.polygon_area(np.vstack([holed, far])[lp]) for lp in loops]
    assert areas[0] > 0 and min(areas) < 0
    assert len(set(labels)) == 2


def brute_sectors(xy, r_cut):
    out = np.full((len(xy), 6), -1)
    best = np.full((len(xy), 6), np.inf)
    for i in range(len(xy)):
        for j in range(len(xy)):
            if i == j:
                continue
            d = xy[j] - xy[i]
            r = np.hypot(*d)
            if r >= r_cut:
                continue
            s = int(np.floor(np.arctan2(d[1], d[0]) / (np.pi / 3))) % 6
            if r < best[i, s]:
                best[i, s], out[i, s] = r, j
    return out


def test_sector_neighbours_equal_brute_force():
    rng = np.random.default_rng(1)
    xy = rng.uniform(0, 150, (180, 2))
    np.testing.assert_array_equal(g.sector_neighbours(xy, 35.0), brute_sectors(xy, 35.0))


def test_sector_neighbours_rotation_by_60_degrees_shifts_sectors():
    rng = np.random.default_rng(2)
    xy = rng.uniform(0, 150, (150, 2))
    c, s = np.cos(np.pi / 3), np.sin(np.pi / 3)
    rot = xy @ np.array([[c, s], [-s, c]])
    a = g.sector_neighbours(xy, 35.0)
    b = g.sector_neighbours(rot, 35.0)
    # sector k of the input is sector k+1 of the rotated input (ties at edges are measure-zero)
    np.testing.assert_array_equal(np.roll(a, 1, axis=1), b)


def test_distance_to_polyline_square():
    sq = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], float)
    pts = np.array([[5, 5], [5, -3], [13, 14], [0, 5]], float)
    np.testing.assert_allclose(g.distance_to_polyline(pts, sq), [5, 3, 5, 0])
