"""Morphology measures on synthetic shapes and point sets with known answers."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

from leadercells.measure import morphology as m


def polygon(R, sides=6, per_side=14, phase=0.0):
    """A regular polygon of circumradius R (um), `per_side` vertices per side, counter-clockwise."""
    ang = phase + 2 * np.pi * np.arange(sides) / sides
    v = R * np.stack([np.cos(ang), np.sin(ang)], axis=1)
    t = np.arange(per_side) / per_side
    return np.concatenate([v[i] + np.outer(t, v[(i + 1) % sides] - v[i]) for i in range(sides)])


def circle(R, n=90, noise=0.0, seed=0):
    th = 2 * np.pi * np.arange(n) / n
    xy = R * np.stack([np.cos(th), np.sin(th)], axis=1)
    return xy + np.random.default_rng(seed).normal(0.0, noise, xy.shape)


def bumpy_circle(k, R=250.0, height=60.0, width=12.0, n=720):
    """A circle with k Gaussian bumps (height um, angular sd width/R) at angles 2 pi j / k."""
    th = 2 * np.pi * np.arange(n) / n
    r = R + sum(height * np.exp(-0.5 * (np.angle(np.exp(1j * (th - 2 * np.pi * j / k))) * R
                                        / width) ** 2) for j in range(k))
    return np.stack([r * np.cos(th), r * np.sin(th)], axis=1)


def triangular_lattice(a=18.0, m_rows=12):
    """A hexagonal patch of a triangular lattice of spacing a (um)."""
    i, j = np.meshgrid(np.arange(-m_rows, m_rows + 1), np.arange(-m_rows, m_rows + 1))
    keep = np.abs(i + j) <= m_rows
    return a * np.stack([(i + 0.5 * j)[keep], (j * np.sqrt(3) / 2)[keep]], axis=1)


def rotate(xy, phi):
    c, s = np.cos(phi), np.sin(phi)
    return xy @ np.array([[c, -s], [s, c]]).T


# --- fingers ----------------------------------------------------------------------------------

@pytest.mark.parametrize("phase", [0.0, 0.4])
def test_regular_hexagon_has_no_fingers(phase):
    # corners of 120 degrees stand (1/sin 60 - 1) 75 um = 11.6 um beyond the front: below 20
    f = m.fingers(polygon(250.0, phase=phase))
    assert f["n"] == 0 and np.isnan(f["mean_depth"]) and not f["on_finger"].any()
    # with a threshold below the corner depth the six corners become fingers, at that depth
    f = m.fingers(polygon(250.0, phase=phase), depth=8.0)
    assert f["n"] == 6
    assert f["mean_depth"] == pytest.approx(75.0 * (1 / np.sin(np.pi / 3) - 1), abs=3.0)


@pytest.mark.parametrize("R", [150.0, 250.0, 400.0])
def test_circle_with_small_noise_has_no_fingers(R):
    assert m.fingers(circle(R))["n"] == 0
    assert m.fingers(circle(R, noise=3.0, seed=int(R)))["n"] == 0


@pytest.mark.parametrize("k", [1, 3, 5, 8])
def test_circle_with_k_bumps_has_k_fingers_and_their_leaders(k):
    loop = bumpy_circle(k)
    leader = np.zeros(len(loop), dtype=bool)
    leader[::90] = True                               # at 0, 45, 90, ... degrees
    f = m.fingers(loop, leader)
    assert f["n"] == k
    assert 40.0 < f["mean_depth"] <= 60.0             # the bumps are 60 um tall, cut at their base
    on_bump = [j for j in range(8) if (45 * j) % (360 / k) == 0]
    assert f["leader_fraction"] == pytest.approx(len(on_bump) / 8)


@pytest.mark.parametrize("length", [30.0, 100.0, 200.0])
def test_long_narrow_finger_has_its_full_length(length):
    # a 20 um wide finger on a circle: a smoothing average along the arc length would follow it
    # (its front rises with it) and report about 21 um whatever its length; the opening cuts it
    # off at its base
    R, w = 250.0, 20.0
    th0 = np.arcsin(w / 2 / R)
    th = np.linspace(th0, 2 * np.pi - th0, 400)[1:-1]
    x0 = R * np.cos(th0)
    xs = np.linspace(x0, x0 + length, 20)
    loop = np.concatenate([np.stack([xs, np.full(20, -w / 2)], axis=1),
                           np.stack([xs[::-1], np.full(20, w / 2)], axis=1),
                           np.stack([R * np.cos(th), R * np.sin(th)], axis=1)])
    f = m.fingers(loop)
    assert f["n"] == 1
    assert f["mean_depth"] == pytest.approx(length, abs=4.0)


def test_fingers_of_degenerate_loops_and_bad_leader_shape():
    assert m.fingers(np.zeros((2, 2)))["n"] == 0
    assert m.fingers(circle(30.0))["n"] == 0          # narrower than the window: no front
    with pytest.raises(ValueError, match="leader"):
        m.fingers(circle(250.0), np.zeros(3, dtype=bool))


# --- facets -----------------------------------------------------------------------------------

def test_circle_facet_is_zero_and_noisy_circle_small():
    assert m.facet_measure(circle(250.0, n=360)) < 1e-6
    assert m.facet_measure(circle(250.0, noise=3.0)) < 0.01


@pytest.mark.parametrize("phase", [0.0, 0.3])
def test_regular_hexagon_facet_matches_quadrature(phase):
    r = lambda t: np.cos(np.pi / 6) / np.cos(t % (np.pi / 3) - np.pi / 6)  # noqa: E731
    c0 = quad(r, 0, 2 * np.pi, limit=200)[0]
    c6 = quad(lambda t: r(t) * np.cos(6 * t), 0, 2 * np.pi, limit=200)[0]
    expected = 2 * c6 / c0                            # 0.0582
    assert expected == pytest.approx(0.0582, abs=1e-4)
    loop = polygon(250.0, phase=phase) + [40.0, -70.0]  # off the origin: about its centroid
    assert m.facet_measure(loop) == pytest.approx(expected, rel=1e-3)


def test_cosine_outline_gives_its_relative_amplitude():
    th = np.linspace(0, 2 * np.pi, 2000, endpoint=False)
    r = 200.0 * (1 + 0.1 * np.cos(6 * th + 0.7))
    assert m.facet_measure(np.stack([r * np.cos(th), r * np.sin(th)], axis=1)) == \
        pytest.approx(0.1, rel=2e-2)   # 2 % : the centroid of this outline is the origin


# --- lattice order ----------------------------------------------------------------------------

@pytest.mark.parametrize("phi", [0.0, 0.2, 1.0])
def test_triangular_lattice_psi6_is_one(phi):
    assert m.global_psi6(rotate(triangular_lattice(), phi)) == pytest.approx(1.0, abs=1e-9)


def test_random_points_psi6_near_zero_at_600():
    vals = [m.global_psi6(np.random.default_rng(s).uniform(0, 400, (600, 2))) for s in range(20)]
    assert 0.005 < np.mean(vals) < 0.04               # 0.020 +- 0.010 over 200 seeds (docs)


def test_psi6_of_square_lattice_is_lower_than_triangular():
    i, j = np.meshgrid(np.arange(20), np.arange(20))
    sq = 18.0 * np.stack([i.ravel(), j.ravel()], axis=1) + \
        np.random.default_rng(1).normal(0, 0.01, (400, 2))  # jitter: a generic Delaunay
    assert m.global_psi6(sq) < 0.5


# --- cohesion at contact and border spacing ---------------------------------------------------

def test_off_sheet_fraction_counts_cells_beyond_contact_distance():
    sheet = triangular_lattice(18.0, 8)
    far = np.array([[0.0, 8 * 18.0 * np.sqrt(3) / 2 + 40.0],       # 40 um above the top row
                    [250.0, 0.0], [250.0, 20.0]])                  # a pair 250 - 144 um away
    xy = np.concatenate([sheet, far])
    assert m.off_sheet_fraction(xy, 35.0) == pytest.approx(3 / len(xy))
    assert m.off_sheet_fraction(xy, 45.0) == pytest.approx(2 / len(xy))
    assert m.off_sheet_fraction(sheet, 17.9) == pytest.approx(1 - 1 / len(sheet))  # all apart
    assert m.off_sheet_fraction(sheet, 18.1) == 0.0
    pair = np.array([[0.0, 0.0], [10.0, 0.0], [200.0, 0.0], [0.0, 200.0]])
    assert m.off_sheet_fraction(pair, 10.0) == 0.75            # "shorter than": 10 is not
    assert m.off_sheet_fraction(pair, 10.5) == 0.5


def test_border_spacing_is_the_median_step_along_the_closed_loop():
    loop = np.array([[0, 0], [10, 0], [20, 0], [30, 0], [30, 40], [0, 40]], dtype=float)
    # steps 10, 10, 10, 40, 30, 40 (the closing one): median 20
    assert m.border_spacing(loop) == pytest.approx(20.0)
    assert np.isnan(m.border_spacing(np.zeros((1, 2))))


# --- a run ------------------------------------------------------------------------------------

def test_morphology_of_run_equals_the_array_functions_on_its_frame():
    import leadercells as lc
    from leadercells.measure.observables import border_polygon, frame

    ds = lc.simulate("33kPa", seed=2, hours=0.5, record=[0.0, 0.5],
                     overrides={"n_cells": 120, "diameter": 192.5})
    analysis = {"finger_depth": 5.0, "finger_window": 60.0, "contact_distance": 20.0}
    got = m.morphology_of_run(ds, 0.5, analysis)
    assert tuple(got) == m.MORPHOLOGY
    f = frame(ds, 0.5)
    loop = border_polygon(f["xy"], f["border_rank"])
    interior = f["xy"][(f["border_rank"] < 0) & ~f["detached"]]
    assert got["n_fingers"] == m.fingers(loop, depth=5.0, window=60.0, cells_xy=interior,
                                         min_cells=2)["n"]
    assert got["facet"] == m.facet_measure(loop)
    assert got["psi6"] == m.global_psi6(f["xy"])
    assert got["off_sheet_pct"] == 100 * m.off_sheet_fraction(f["xy"], 20.0)
    assert got["border_spacing"] == m.border_spacing(loop)
    assert m.morphology_of_run(ds, 0.5)["off_sheet_pct"] == \
        100 * m.off_sheet_fraction(f["xy"], 35.0)  # the default contact distance


def test_a_spike_of_border_cells_is_no_finger_but_a_wide_bump_is():
    """One cell standing proud of a circle cuts off a piece with no interior cell; a bump three
    cells wide holds interior cells. Only the second counts once interior cells are required."""
    from leadercells.measure.morphology import fingers
    theta = np.linspace(0, 2 * np.pi, 80, endpoint=False)
    R = 200.0
    loop = np.column_stack([R * np.cos(theta), R * np.sin(theta)])
    spike = loop.copy()
    spike[0] *= (R + 40.0) / R                          # one border cell 40 um proud
    # interior cells: a lattice inside the circle (none in the spike's thin triangle)
    g = np.arange(-R, R + 1, 18.0)
    X, Y = np.meshgrid(g, g)
    inner = np.column_stack([X.ravel(), Y.ravel()])
    inner = inner[np.hypot(*inner.T) < R - 10.0]
    assert fingers(spike, depth=20, window=150)["n"] == 1
    assert fingers(spike, depth=20, window=150, cells_xy=inner, min_cells=2)["n"] == 0
    # a bump 60 um wide and 50 um tall filled with cells
    r = R + 50.0 * np.exp(-0.5 * ((theta - np.pi) * R / 25.0) ** 2)
    bump = np.column_stack([r * np.cos(theta), r * np.sin(theta)])
    fill = np.array([[-(R + dr), dy] for dr in (12.0, 28.0) for dy in (-14.0, 0.0, 14.0)])
    n = fingers(bump, depth=20, window=150, cells_xy=np.vstack([inner, fill]), min_cells=2)["n"]
    assert n == 1


def one_frame_dataset(loop, inner):
    """A Dataset of one frame: the border loop ``loop`` (L, 2) um in order, interior cells
    ``inner`` (M, 2) um."""
    import xarray as xr

    xy = np.vstack([loop, inner])
    n = len(xy)
    rank = np.concatenate([np.arange(len(loop)), -np.ones(len(inner), int)]).astype(np.int16)
    tc = ("time", "cell")
    zeros = np.zeros((1, n), np.int8)
    return xr.Dataset({"x": (tc, xy[None, :, 0]), "y": (tc, xy[None, :, 1]),
                       "vx": (tc, np.zeros((1, n))), "vy": (tc, np.zeros((1, n))),
                       "border": (tc, (rank >= 0)[None].astype(np.int8)),
                       "border_rank": (tc, rank[None]), "leader": (tc, zeros),
                       "detached": (tc, zeros)}, coords={"time": [16.0], "cell": np.arange(n)})


def test_morphology_of_run_counts_only_fingers_with_finger_min_cells_interior_cells():
    """A circle with a wide bump full of cells and a one-cell spike: with finger_min_cells 2 the
    run has one finger (the bump), with 0 it has two: the key reaches the count."""
    theta = np.linspace(0, 2 * np.pi, 80, endpoint=False)
    R = 200.0
    r = R + 50.0 * np.exp(-0.5 * ((theta - np.pi) * R / 25.0) ** 2)
    loop = np.column_stack([r * np.cos(theta), r * np.sin(theta)])
    loop[0] *= (R + 40.0) / R                            # a spike at angle 0
    g = np.arange(-R, R + 1, 18.0)
    X, Y = np.meshgrid(g, g)
    inner = np.column_stack([X.ravel(), Y.ravel()])
    inner = inner[np.hypot(*inner.T) < R - 10.0]
    fill = np.array([[-(R + dr), dy] for dr in (12.0, 28.0) for dy in (-14.0, 0.0, 14.0)])
    ds = one_frame_dataset(loop, np.vstack([inner, fill]))
    base = {"finger_depth": 20.0, "finger_window": 150.0, "contact_distance": 35.0}
    assert m.morphology_of_run(ds, 16.0, {**base, "finger_min_cells": 2})["n_fingers"] == 1
    assert m.morphology_of_run(ds, 16.0, {**base, "finger_min_cells": 0})["n_fingers"] == 2
    assert m.morphology_of_run(ds, 16.0, {**base, "finger_min_cells": 7})["n_fingers"] == 0


def test_hole_area_pct_reads_a_planted_hole_and_nothing_else():
    """A hexagonal disc (spacing 20 um, radius 200 um) has no hole; the same disc with the
    cells within 80 um of a point 60 um off centre removed has one: its loop runs through the
    rim cells (80-100 um from that point) and the outer border through the outermost cells
    (190-200 um), so it reads between (80/200)^2 and (100/190)^2 of the area; an island
    left inside the hole is not the sheet, a detached piece outside counts nothing, and the
    measure is blind to a rigid motion. The lattice is jittered by up to 2 um, as a sheet's cells
    are: an exact lattice's Delaunay triangulation is degenerate (cocircular and collinear
    points), and after a rotation its border slivers split the alpha shape's outer loop."""
    from testkit import hex_disc

    disc = hex_disc(20.0, 200.0)
    disc = disc + np.random.default_rng(0).uniform(-2.0, 2.0, disc.shape)
    assert m.hole_area_pct(disc, 45.0) == pytest.approx(0.0, abs=1e-9)
    centre = np.array([60.0, 0.0])
    holed = disc[np.hypot(*(disc - centre).T) > 80.0]
    pct = m.hole_area_pct(holed, 45.0)
    assert 100 * (80 / 200) ** 2 < pct < 100 * (100 / 190) ** 2             # 16-28 %
    island = centre + np.array([[0.0, 0.0], [20.0, 0.0], [10.0, 17.3]])   # 3 cells in the hole
    far = np.array([[500.0, 0.0], [520.0, 0.0], [510.0, 17.3]])            # a piece off the sheet
    assert m.hole_area_pct(np.concatenate([holed, island, far]), 45.0) == pytest.approx(pct)
    c, s = np.cos(0.7), np.sin(0.7)
    moved = holed @ np.array([[c, s], [-s, c]]) + np.array([1234.0, -987.0])
    assert m.hole_area_pct(moved, 45.0) == pytest.approx(pct, rel=1e-9)
    # a gap narrower than edge_max is no hole: one cell out of the lattice
    assert m.hole_area_pct(disc[np.hypot(*disc.T) > 1.0], 45.0) == pytest.approx(0.0, abs=1e-9)
    assert np.isnan(m.hole_area_pct(disc[:2], 45.0))
