"""The sector frame (lab | velocity | random): the sector search, rotation invariance of the forces
under each value, and the per-cell angles drawn at birth."""

from __future__ import annotations

import numpy as np
import pytest
from testkit import CONFIG, state_at

import leadercells as lc
from leadercells import geometry as g
from leadercells.config.params import ConfigError, Params
from leadercells.model import border as border_mod
from leadercells.model import forces
from leadercells.model.density import local_density
from leadercells.model.division import divide
from leadercells.model.neighbours import find_neighbours, sector_frame_angles

# exact density and full triangulation: the lab-grid density would break rotation invariance
P = Params(n_cells=150, diameter=213.0, density_method="pairs", border_method="full").replace(sector_frame="lab")  # the lab frame; the tests set the others


@pytest.fixture(scope="module")
def sheet():
    """Positions (um) and velocities (um/h) of a 150-cell sheet after 1 h, and random eta."""
    ds = lc.simulate("33kPa", seed=4, hours=1.0, record=[1.0],
                     overrides={"n_cells": 150, "diameter": 213.0})
    x = np.stack([ds.x.values[-1], ds.y.values[-1]], axis=1).astype(float)
    v = np.stack([ds.vx.values[-1], ds.vy.values[-1]], axis=1).astype(float)
    ok = np.isfinite(x).all(axis=1)
    x, v = x[ok], v[ok]
    rng = np.random.default_rng(7)
    return x, v, rng.standard_normal(x.shape), rng.uniform(0, 2 * np.pi, len(x))


def rotation(phi):
    c, s = np.cos(phi), np.sin(phi)
    return np.array([[c, -s], [s, c]])


def force_of(x, v, eta, angle, p):
    """(c, R, neighbours) of Eq 1 at this state: sector neighbours, border, density, total force."""
    nb, _ = find_neighbours(x, p, None, sector_frame_angles(p, v, angle))
    brd = border_mod.detect_border(x, p, nb)
    geo = border_mod.border_geometry(x, brd.loop, p)
    c, R = forces.total_force(x, v, eta, forces.Inputs.of(nb, local_density(x, p), brd.loop, geo, p), p)
    return c, R, nb


def rotated_difference(sheet, frame, phi):
    """Largest |R(rotated state) - rotated R(state)| over cells, relative to the largest |R|."""
    x, v, eta, angle = sheet
    p = P.replace(sector_frame=frame)
    rot = rotation(phi)
    c0, R0, nb0 = force_of(x, v, eta, angle, p)
    c1, R1, nb1 = force_of(x @ rot.T, v @ rot.T, eta @ rot.T, angle + phi, p)
    same = {tuple(sorted(r[r >= 0])) for r in nb0} == {tuple(sorted(r[r >= 0])) for r in nb1}
    np.testing.assert_allclose(c1, c0) if same else None
    return np.abs(R1 - R0 @ rot.T).max() / np.abs(R0).max(), same


@pytest.mark.parametrize("frame", ["velocity", "random"])
@pytest.mark.parametrize("phi", [0.1234, 1.0, np.pi / 3, 2.5, -4.0])
def test_rotating_the_state_rotates_every_force(sheet, frame, phi):
    err, same = rotated_difference(sheet, frame, phi)
    assert same
    assert err < 1e-9


@pytest.mark.parametrize("k", [1, 2, 3, -1])
def test_lab_frame_is_invariant_under_multiples_of_60_degrees(sheet, k):
    err, same = rotated_difference(sheet, "lab", k * np.pi / 3)
    assert same
    assert err < 1e-9


@pytest.mark.parametrize("phi", [0.1234, 0.5, 2.5])
def test_lab_frame_is_not_invariant_under_a_generic_angle(sheet, phi):
    err, same = rotated_difference(sheet, "lab", phi)
    assert not same                                   # other cells are nearest in each sector
    assert err > 1e-2


def brute_sectors(xy, r_cut, frame):
    n = len(xy)
    out = np.full((n, 6), -1)
    best = np.full((n, 6), np.inf)
    for i in range(n):
        for j in range(n):
            d = xy[j] - xy[i]
            r = np.hypot(*d)
            if i == j or r >= r_cut:
                continue
            s = int(np.mod(np.arctan2(d[1], d[0]) - frame[i], 2 * np.pi) // (np.pi / 3)) % 6
            if r < best[i, s]:
                best[i, s], out[i, s] = r, j
    return out


def test_sector_search_with_per_cell_frames_equals_brute_force():
    rng = np.random.default_rng(3)
    xy = rng.uniform(0, 200, (250, 2))
    frame = rng.uniform(-7, 7, 250)                 # any real angle, not only [0, 2 pi)
    np.testing.assert_array_equal(g.sector_neighbours(xy, 35.0, frame=frame),
                                  brute_sectors(xy, 35.0, frame))
    # a zero frame is the lab frame
    np.testing.assert_array_equal(g.sector_neighbours(xy, 35.0, frame=np.zeros(250)),
                                  g.sector_neighbours(xy, 35.0))


def test_velocity_frame_follows_each_cells_velocity():
    v = np.array([[1.0, 0.0], [0.0, 2.0], [-3.0, -3.0], [0.0, 0.0]])
    p = P.replace(sector_frame="velocity")
    np.testing.assert_allclose(sector_frame_angles(p, v, None),
                               [0.0, np.pi / 2, -3 * np.pi / 4, 0.0])
    assert sector_frame_angles(P, v, None) is None
    with pytest.raises(ValueError, match="sector angle"):
        sector_frame_angles(P.replace(sector_frame="random"), v, None)


def test_sector_frame_is_validated():
    with pytest.raises(ConfigError, match="sector_frame: expected one of lab, velocity, random"):
        P.replace(sector_frame="cell")


def test_random_angles_are_drawn_at_birth_and_new_for_daughters():
    p = P.replace(sector_frame="random")
    st = lc.model.seeding.seed_monolayer(p, np.random.default_rng(0))
    lab = lc.model.seeding.seed_monolayer(P, np.random.default_rng(0))
    assert lab.sector_angle is None
    np.testing.assert_array_equal(st.x, lab.x)        # drawn after the seeding: same positions
    np.testing.assert_array_equal(st.eta, lab.eta)
    a = st.sector_angle
    assert a.shape == (p.n_cells,) and a.min() >= 0 and a.max() < 2 * np.pi
    assert abs(a.mean() - np.pi) < 0.5 and a.std() > 1.5  # uniform: mean pi, sd 1.81
    mothers = np.array([3, 10])
    born = divide(st, mothers, p, np.random.default_rng(1))
    assert len(born.sector_angle) == p.n_cells + 2
    keep = np.setdiff1d(np.arange(p.n_cells), mothers)
    np.testing.assert_array_equal(born.sector_angle[keep], a[keep])
    daughters = np.concatenate([mothers, [p.n_cells, p.n_cells + 1]])
    assert not np.isin(born.sector_angle[daughters], a).any()


def test_random_frame_runs_are_reproducible_and_differ_from_lab():
    over = {"n_cells": 120, "diameter": 192.5, "sector_frame": "random"}
    a = lc.simulate("33kPa", seed=1, hours=0.5, record=[0.0, 0.5], overrides=over)
    b = lc.simulate("33kPa", seed=1, hours=0.5, record=[0.0, 0.5], overrides=over)
    lab = lc.simulate("33kPa", seed=1, hours=0.5, record=[0.0, 0.5],
                      overrides={**over, "sector_frame": "lab"})
    np.testing.assert_array_equal(a.x.values, b.x.values)
    np.testing.assert_array_equal(a.x.values[0], lab.x.values[0])    # the same seeding
    assert not np.allclose(a.x.values[-1], lab.x.values[-1], equal_nan=True)


def test_verlet_list_holds_every_close_pair_through_repeated_divisions():
    # successive divisions without a rebuild: the second event's daughters must find the first
    # event's daughters (absent from the stored tree) and the moved mothers (stale in it)
    from leadercells.geometry import candidate_pairs
    from leadercells.model.neighbours import extend_for_division, find_neighbours

    p = lc.resolve_params(CONFIG, "21kPa", {"neighbour_skin": 6.0})
    rng = np.random.default_rng(5)
    x = rng.uniform(0, 300, (300, 2))
    st = state_at(x)
    _, cache = find_neighbours(st.x, p, None)
    radius = p.r_cut + p.neighbour_skin
    for event in range(6):
        near = np.argsort(np.hypot(*(st.x - st.x[-1]).T))[:3]     # next to the newest cell
        mothers = np.unique(near)
        n_before = st.n
        st = divide(st, mothers, p, rng)
        cache = extend_for_division(cache, st.x, mothers, n_before, radius)
        have = {tuple(sorted(pr)) for pr in cache.pairs.tolist()}
        need = {tuple(pr) for pr in candidate_pairs(st.x, p.r_cut).tolist()}
        assert need <= have, f"event {event}: {len(need - have)} close pairs missing"
