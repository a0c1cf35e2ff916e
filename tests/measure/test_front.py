"""leadercells.measure.front: the front's roughness of a cosine outline, the velocity correlation
length of a planted field (recovered, bounded by the sheet, the radial expansion subtracted)."""

from __future__ import annotations

import numpy as np
import pytest
from testkit.fingers import noisy_circle, polar

from leadercells.measure import front


def planted_field(sigma, half=400.0, grid=16.0, seed=0, expansion=0.05):
    """Bins of side `grid` over a disc of radius `half`: a random velocity field whose two
    components are white noise smoothed by a Gaussian of sd `sigma` um, so that
    C(R) = exp(-R^2 / (4 sigma^2)) and C falls to 1/e at R = 2 sigma; plus a radial expansion
    v = expansion x r (1/h), which the measure must subtract."""
    from scipy.ndimage import gaussian_filter

    fine = 4.0
    n = int(2 * half / fine) + 1
    rng = np.random.default_rng(seed)
    comp = [gaussian_filter(rng.normal(size=(n, n)), sigma / fine, mode="wrap") for _ in range(2)]
    x = -half + fine * np.arange(n)
    step = int(round(grid / fine))
    X, Y = np.meshgrid(x[::step], x[::step])
    V = np.stack([c[::step, ::step] for c in comp], axis=-1)
    V /= V.std()
    keep = np.hypot(X, Y) <= half
    xy = np.column_stack([X[keep], Y[keep]])
    return xy, V[keep] * 5.0 + expansion * xy


def test_roughness_of_a_cosine_outline():
    R, a, k = 250.0, 0.04, 5
    rr = front.roughness(polar(lambda th: R * (1 + a * np.cos(k * th)), n=2000))
    assert rr["mode"] == k
    assert rr["mode_amp"] == pytest.approx(a, rel=0.05)
    assert rr["w"] == pytest.approx(R * a / np.sqrt(2), rel=0.05)
    assert front.roughness(noisy_circle(250.0, 720))["w"] < 0.01


def test_roughness_of_a_crescent_is_nan_without_a_warning():
    """A C-shaped outline (an annulus 150-200 um, 300 degrees of it) has its area centroid in its
    hole: r(theta) about it is not defined, and the measure says NaN rather than inf."""
    th = np.radians(np.linspace(30.0, 330.0, 400))
    loop = np.vstack([np.column_stack([200 * np.cos(th), 200 * np.sin(th)]),
                      np.column_stack([150 * np.cos(th[::-1]), 150 * np.sin(th[::-1])])])
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rr = front.roughness(loop)
    assert all(np.isnan(rr[k]) for k in ("w", "mode", "mode_amp"))


@pytest.mark.parametrize("sigma", [12.0, 25.0, 40.0])
def test_a_planted_velocity_correlation_length_is_recovered(sigma):
    got = [front.velocity_correlation_length(*planted_field(sigma, half=700.0, seed=s),
                                          centre=(0.0, 0.0), r_max=250.0)["length"]
           for s in range(2)]
    assert np.mean(got) == pytest.approx(2 * sigma, rel=0.10)


def test_a_sheet_400_um_across_cannot_show_a_200_um_correlation_length():
    """The bound docs/morphology.md states: on a disc 400 um across, a planted 1/e length of
    50 um reads within 10 %, one of 200 um (MDCK's, Petitjean et al. 2010) reads below 110 um."""
    short = [front.velocity_correlation_length(*planted_field(25.0, half=200.0, seed=s),
                                            centre=(0.0, 0.0))["length"] for s in range(4)]
    long = [front.velocity_correlation_length(*planted_field(100.0, half=200.0, seed=s),
                                           centre=(0.0, 0.0))["length"] for s in range(4)]
    assert np.mean(short) == pytest.approx(50.0, rel=0.10)
    assert max(long) < 110.0


def test_the_radial_expansion_is_subtracted():
    xy, v = planted_field(12.0, expansion=0.0)
    base = front.velocity_correlation_length(xy, v, (0.0, 0.0))["length"]
    swell = front.velocity_correlation_length(xy, v + 0.3 * xy, (0.0, 0.0))["length"]
    assert swell == pytest.approx(base, rel=0.05)
