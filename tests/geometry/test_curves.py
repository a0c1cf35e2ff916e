"""leadercells.geometry.curves: curvature (circle and tangent methods, their order on an ellipse),
the second derivative along a loop, circular smoothing; known answers."""

import numpy as np
import pytest
from testkit import ellipse

from leadercells import geometry as g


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


def test_tangent_curvature_on_a_circle_is_the_turn_over_the_arc():
    # on a regular L-gon of radius R the tangent turns by 4 pi / L between i-1 and i+1 over two
    # chords 2 R sin(pi / L): H = -(pi / L) / (R sin(pi / L)), exactly
    R, L = 37.0, 24
    th = np.linspace(0, 2 * np.pi, L, endpoint=False) + 0.3
    loop = np.c_[R * np.cos(th), R * np.sin(th)]
    np.testing.assert_allclose(g.tangent_curvature(loop), -(np.pi / L) / (R * np.sin(np.pi / L)),
                               rtol=1e-12)


@pytest.mark.parametrize("method", ["circle", "tangent"])
def test_curvature_on_an_ellipse_converges_at_second_order(method):
    # H varies along the loop (-a/b^2 at the ends of the major axis, -b/a^2 at the minor)
    curvature = {"circle": g.circle_curvature, "tangent": g.tangent_curvature}[method]
    err = []
    for n in (100, 200, 400):
        xy, H, _ = ellipse(150.0, 100.0, n)
        err.append(np.abs(curvature(xy) / H - 1).max())
    assert err[1] < 1e-3 and err[0] / err[1] == pytest.approx(4, rel=0.05)
    assert err[1] / err[2] == pytest.approx(4, rel=0.05)


def test_second_derivative_along_an_ellipse():
    # non-uniform spacing along the arc (uniform in the ellipse's parameter): the closed-form
    # d2H/ds2 within 0.3 percent of its range at 200 points, second order in the spacing
    err = []
    for n in (100, 200, 400):
        xy, H, d2H = ellipse(150.0, 100.0, n)
        err.append(np.abs(g.second_derivative_along(H, xy) - d2H).max() / np.abs(d2H).max())
    assert err[1] < 3e-3 and err[0] / err[1] == pytest.approx(4, rel=0.05)
    # a quadratic in s has the constant second derivative 2 c on any spacing
    s = np.cumsum(np.r_[0.0, np.random.default_rng(1).uniform(1, 3, 30)])
    xy = np.c_[s, np.zeros_like(s)]
    d2 = g.second_derivative_along(3.0 * s ** 2 - s, xy)
    np.testing.assert_allclose(d2[1:-1], 6.0, rtol=1e-9)


def test_smooth_circular_is_a_wrapping_moving_average():
    v = np.array([0.0, 0.0, 3.0, 0.0, 0.0, 0.0, 6.0])
    np.testing.assert_allclose(g.smooth_circular(v, 3), [2, 1, 1, 1, 0, 2, 2])
    np.testing.assert_allclose(g.smooth_circular(v, 4), g.smooth_circular(v, 5))  # rounded up to odd
    np.testing.assert_allclose(g.smooth_circular(v, 5),
                               np.array([9, 9, 3, 3, 9, 6, 6]) / 5)
    assert g.smooth_circular(v, 0) is v and g.smooth_circular(v, 1) is v
    rng = np.random.default_rng(0)
    w = rng.normal(size=50)
    assert g.smooth_circular(w, 7).mean() == pytest.approx(w.mean())     # mass kept round the loop
    np.testing.assert_allclose(g.smooth_circular(np.full(9, 2.5), 5), 2.5)
