"""leadercells.geometry.polygons: area and orientation, the distance to a polyline (the closing
edge, the chunked path against brute force), points in a polygon; known answers."""

import numpy as np
import pytest
from testkit import SQUARE, circle

from leadercells import geometry as g


def test_polygon_area_and_orientation():
    sq = np.array([[0, 0], [2, 0], [2, 3], [0, 3]], float)
    assert g.polygon_area(sq) == pytest.approx(6.0)
    assert g.polygon_area(sq[::-1]) == pytest.approx(-6.0)


def test_distance_to_polyline_square():
    sq = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], float)
    pts = np.array([[5, 5], [5, -3], [13, 14], [0, 5]], float)
    np.testing.assert_allclose(g.distance_to_polyline(pts, sq), [5, 3, 5, 0])


def _seg_dist(p, a, b):
    ab, ap = b - a, p - a
    u = min(1.0, max(0.0, float(ap @ ab) / float(ab @ ab)))
    return float(np.hypot(*(ap - u * ab)))


def test_distance_to_polyline_square_known_answers():
    pts = np.array([[5, 5], [5, -3], [13, 14], [2, 5], [10, 5], [-4, 13], [0, 0], [7, 10.5]], float)
    want = np.array([5, 3, 5, 2, 0, 5, 0, 0.5])
    np.testing.assert_allclose(g.distance_to_polyline(pts, SQUARE), want, atol=1e-12)


def test_distance_to_polyline_closes_the_loop_and_chunks(monkeypatch):
    # (-1, 5) is 1 um from the closing edge (0,10)-(0,0); an open polyline would give sqrt(26)
    assert g.distance_to_polyline([[-1.0, 5.0]], SQUARE)[0] == pytest.approx(1.0)
    rng = np.random.default_rng(0)
    loop = circle(50, 37) + rng.normal(0, 3, (37, 2))
    pts = rng.uniform(-80, 80, (300, 2))
    brute = np.array([min(_seg_dist(p, loop[k], loop[(k + 1) % 37]) for k in range(37)) for p in pts])
    monkeypatch.setattr(g.polygons, "_CHUNK", 100)   # forces many chunks
    np.testing.assert_allclose(g.distance_to_polyline(pts, loop), brute, rtol=1e-12, atol=1e-12)


def test_polygon_area_disc_and_orientation():
    r = 150.0
    disc = circle(r, 2000)
    assert g.polygon_area(disc) == pytest.approx(np.pi * r**2, rel=5e-3)
    assert g.polygon_area(disc[::-1]) == pytest.approx(-np.pi * r**2, rel=5e-3)
    assert g.polygon_area(SQUARE) == pytest.approx(100.0)
    assert g.polygon_area(SQUARE[:2]) == 0.0


def test_points_in_polygon_square_and_concave():
    pts = np.array([[5, 5], [11, 5], [-1, 5], [5, 11], [9.9, 0.1]], float)
    assert g.points_in_polygon(pts, SQUARE).tolist() == [True, False, False, False, True]
    # a U shape: the notch (5, 8) is outside
    u = np.array([[0, 0], [10, 0], [10, 10], [7, 10], [7, 3], [3, 3], [3, 10], [0, 10]], float)
    assert g.points_in_polygon([[5, 8], [1, 8], [5, 1]], u).tolist() == [False, True, True]
