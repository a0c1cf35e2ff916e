"""The band triangulation of the border gives the full triangulation's loop and detached cells.

Equivalences (band vs full on hand-built sheets and on every frame of real runs), the pieces of
the sector graph vs the pieces of "closer than edge_max", permutation cycles vs a walk, and the
fallback when the band is too thin; the leader threshold, strictly beyond -Hmax.
"""

import numpy as np
import pytest
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial.distance import pdist, squareform
from testkit.model import params

import leadercells as lc
from leadercells import geometry as g
from leadercells.model import border as bm
from leadercells.model.border import border_geometry
from leadercells.model.seeding import random_disc_points

P = lc.resolve_params(None, "33kPa")  # the band applies to sector neighbours, directed or symmetric


def rsa_disc(n, radius, d_min, seed):
    return random_disc_points(n, radius, d_min, np.random.default_rng(seed))


def both(x, p=P):
    """The band and the full detection; the band from sectors in p's frame (random frames: a
    seeded draw per cell, as a run's sector angles)."""
    frame = (np.random.default_rng(len(x)).uniform(0, 2 * np.pi, len(x))
             if p.sector_frame == "random" else None)
    nb = g.sector_neighbours(x, p.r_cut, frame=frame)
    return bm.detect_border(x, p, nb), bm.detect_border(x, p.replace(border_method="full"))


def assert_same(band, full):
    np.testing.assert_array_equal(band.loop, full.loop)
    np.testing.assert_array_equal(band.detached, full.detached)


@pytest.fixture(scope="module")
def sheet():
    return rsa_disc(700, 260.0, 13.0, 0)


def test_band_equals_full_on_a_disc(sheet):
    band, full = both(sheet)
    assert band.method == "band" and full.method == "full"
    assert_same(band, full)
    assert len(band.loop) > 40 and not band.detached.any()


def test_band_equals_full_with_a_notch_a_hole_and_detached_pieces(sheet):
    x = sheet[~((sheet[:, 0] > 150) & (np.abs(sheet[:, 1]) < 40))]      # a deep notch
    x = x[np.hypot(x[:, 0] + 60, x[:, 1]) > 70]                          # a hole
    far = np.array([[420.0, 0.0], [436.0, 5.0], [428.0, 20.0], [-420.0, 10.0]])
    x = np.vstack([x, far])
    band, full = both(x)
    assert band.method == "band"
    assert_same(band, full)
    assert band.detached.sum() == 4


def test_band_covers_a_small_sheet_whole():
    x = rsa_disc(40, 60.0, 14.0, 3)
    band, full = both(x)
    assert_same(band, full)


def test_thin_band_falls_back_to_the_full_triangulation(sheet, monkeypatch):
    monkeypatch.setattr(bm, "BAND_RINGS", 0)      # the edge cells alone: the loop hits the frontier
    band, full = both(sheet)
    assert band.method == "full"
    assert_same(band, full)


@pytest.mark.parametrize("over", [{}, {"symmetric": False},
                                  {"r_cut": 35.0, "border_edge_max": 35.0, "sector_frame": "lab"}])
def test_band_equals_full_on_every_frame_of_a_run(over):
    """Every recorded frame of a default run (and of directed and lab-frame ones): the band's
    loop and detached cells are the full triangulation's."""
    p = lc.resolve_params(None, "9.4kPa", over)
    ds = lc.simulate("9.4kPa", seed=2, hours=6.0, params=p)
    fallbacks = 0
    for k in range(ds.sizes["time"]):
        alive = np.isfinite(ds.x[k].values)
        x = np.stack([ds.x[k].values[alive], ds.y[k].values[alive]], axis=1).astype(float)
        band, full = both(x, p)
        assert_same(band, full)
        fallbacks += band.method != "band"
    assert fallbacks <= 0.1 * ds.sizes["time"]


def test_band_is_not_used_where_it_does_not_apply(sheet):
    nb = g.sector_neighbours(sheet, P.r_cut)
    assert bm.band_applies(P) and bm.band_applies(P.replace(symmetric=False))
    for over in ({"border_edge_max": 50.0}, {"neighbours": "delaunay"}, {"border_method": "full"}):
        p = P.replace(**over)
        assert not bm.band_applies(p)
        assert bm.detect_border(sheet, p, nb).method == "full"


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("edge_max", [20.0, 45.0])
def test_sector_graph_pieces_are_the_pieces_of_closer_than_edge_max(seed, edge_max):
    rng = np.random.default_rng(seed)
    x = rng.uniform(0, 1000, (400, 2))                   # sparse: many pieces
    nb = g.sector_neighbours(x, 45.0)
    labels = g.neighbour_components(nb, x, edge_max if edge_max < 45.0 else None)
    d = squareform(pdist(x))
    close = coo_matrix((d <= edge_max) & (d > 0))
    k, ref = connected_components(close, directed=False)
    assert k > 5
    # same partition: a bijection between the label sets
    pairs = set(zip(labels.tolist(), ref.tolist()))
    assert len(pairs) == len(set(labels.tolist())) == k


@pytest.mark.parametrize("seed", range(3))
def test_cycles_of_a_permutation(seed):
    rng = np.random.default_rng(seed)
    succ = rng.permutation(300)
    got = g.cycles(succ)
    seen, want = np.zeros(300, bool), []
    for s in range(300):
        if not seen[s]:
            c, e = [], s
            while not seen[e]:
                seen[e] = True
                c.append(e)
                e = succ[e]
            want.append(c)
    assert [c.tolist() for c in got] == want


def test_leader_threshold_is_strictly_beyond_minus_Hmax():
    from leadercells.model.border import leaders
    p = params(Hmax=0.045)
    H = np.array([-0.0451, -0.045, -0.0449, -0.2, 0.05, 0.0])
    np.testing.assert_array_equal(leaders(H, p), [True, False, False, True, False, False])
    # a smooth circle (H = -1/80) has no leader; pushing one cell out makes exactly it a leader,
    # at the curvature of the circle through it and its two loop neighbours (circumradius by hand)
    th = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    xy = 80.0 * np.c_[np.cos(th), np.sin(th)]
    loop = np.arange(40)
    assert not leaders(border_geometry(xy, loop, p).H, p).any()
    xy[7] *= 1.1
    geo = border_geometry(xy, loop, p)
    a, b, c = (np.hypot(*(xy[i] - xy[j])) for i, j in ((6, 7), (7, 8), (6, 8)))
    s = (a + b + c) / 2
    radius = a * b * c / (4 * np.sqrt(s * (s - a) * (s - b) * (s - c)))
    assert geo.H[7] == pytest.approx(-1 / radius, rel=1e-9) and -1 / radius < -p.Hmax
    np.testing.assert_array_equal(np.flatnonzero(leaders(geo.H, p)), [7])
