"""leadercells.geometry.triangulation: the alpha-shape loops of a disc, a detached piece, a hole."""

import numpy as np
from testkit import hex_disc

from leadercells import geometry as g


def disc_with_ring(radius, d):
    """A hexagonal disc of spacing d inside a ring of points at `radius`; (points, ring size)."""
    pts = hex_disc(d, radius - 0.6 * d - 1e-6)
    th = np.linspace(0, 2 * np.pi, int(2 * np.pi * radius / d), endpoint=False)
    return np.vstack([np.c_[radius * np.cos(th), radius * np.sin(th)], pts]), len(th)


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
