"""Tests of leadercells.measure.fields on hand-built fields and cell layouts with known answers."""

import json

import numpy as np
import pytest
import xarray as xr

from leadercells.measure import fields as fl
from leadercells.measure.observables import piv_field

G = 16.0  # um, bin side


def bin_centres(n=12, grid=G):
    """Cells at the centres of an n x n block of bins around the origin, (n*n, 2) um."""
    c = (np.arange(n) - n / 2 + 0.5) * grid
    X, Y = np.meshgrid(c, c)
    return np.column_stack([X.ravel(), Y.ravel()])


def linear_grid(A, dt=1 / 6):
    """velocity_grid of cells at bin centres displaced by A x dt (a linear velocity field A x)."""
    xy0 = bin_centres()
    xy1 = xy0 + dt * xy0 @ np.asarray(A, float).T
    ids = np.arange(len(xy0))
    return fl.velocity_grid(xy0, xy1, ids, ids, dt, G)


def interior(a):
    return a[1:-1, 1:-1]


def test_rigid_rotation_has_zero_divergence_and_vorticity_two_omega():
    omega = 0.3  # 1/h
    X, Y, VX, VY, count = linear_grid([[0.0, -omega], [omega, 0.0]])
    assert (count == 1).all()
    np.testing.assert_allclose(VX, -omega * Y, atol=1e-9)
    np.testing.assert_allclose(VY, omega * X, atol=1e-9)
    np.testing.assert_allclose(fl.divergence(VX, VY, G), 0.0, atol=1e-9)
    np.testing.assert_allclose(fl.vorticity(VX, VY, G), 2 * omega, rtol=1e-9)


def test_uniform_radial_expansion_has_divergence_2k_and_order_one():
    k = 0.2  # 1/h
    X, Y, VX, VY, _ = linear_grid([[k, 0.0], [0.0, k]])
    np.testing.assert_allclose(fl.divergence(VX, VY, G), 2 * k, rtol=1e-9)
    np.testing.assert_allclose(fl.vorticity(VX, VY, G), 0.0, atol=1e-9)
    order = fl.order_parameter(np.column_stack([X.ravel(), Y.ravel()]),
                               np.column_stack([VX.ravel(), VY.ravel()]), (0.0, 0.0))
    np.testing.assert_allclose(order, 1.0, rtol=1e-12)


def test_shear_flow_divergence_and_vorticity_signs():
    # v = (s y, 0): divergence 0, vorticity -s (clockwise)
    X, Y, VX, VY, _ = linear_grid([[0.0, 0.5], [0.0, 0.0]])
    np.testing.assert_allclose(interior(fl.divergence(VX, VY, G)), 0.0, atol=1e-9)
    np.testing.assert_allclose(fl.vorticity(VX, VY, G), -0.5, rtol=1e-9)


def test_velocity_grid_is_piv_field_on_a_full_grid():
    rng = np.random.default_rng(3)
    xy0 = rng.uniform(-90, 70, (300, 2))
    xy1 = xy0 + rng.normal(0, 2, xy0.shape)
    ids = np.arange(300)
    keep = rng.permutation(300)[:250]   # 50 cells gone in the later frame
    X, Y, VX, VY, count = fl.velocity_grid(xy0, xy1[keep], ids, ids[keep], 0.25, G)
    centres, vel, counts = piv_field(xy0, xy1[keep], ids, ids[keep], 0.25, G)
    occupied = count > 0
    assert occupied.sum() == len(centres) and count.sum() == counts.sum() == 250
    got = {(x, y): (vx, vy) for x, y, vx, vy in zip(X[occupied], Y[occupied], VX[occupied], VY[occupied])}
    for (cx, cy), (vx, vy) in zip(centres, vel):
        np.testing.assert_allclose(got[(cx, cy)], (vx, vy), rtol=1e-12)
    assert np.isnan(VX[~occupied]).all() and np.isnan(VY[~occupied]).all()
    # a shifted origin moves the lattice with it
    X2, Y2, *_ = fl.velocity_grid(xy0, xy1, ids, ids, 0.25, G, origin=(5.0, -3.0))
    assert ((X2 - 5.0) / G - 0.5) == pytest.approx(np.round((X2 - 5.0) / G - 0.5))
    assert ((Y2 + 3.0) / G - 0.5) == pytest.approx(np.round((Y2 + 3.0) / G - 0.5))


def test_order_parameter_known_answers():
    xy = np.array([[10.0, 0.0]] * 4 + [[0.0, 0.0]])
    v = np.array([[3.0, 0.0], [0.0, 2.0], [-1.0, 0.0], [0.0, 0.0], [1.0, 0.0]])
    np.testing.assert_allclose(fl.order_parameter(xy, v, (0.0, 0.0))[:3], [1.0, 0.0, -1.0], atol=1e-15)
    assert np.isnan(fl.order_parameter(xy, v, (0.0, 0.0))[3:]).all()  # v = 0; at the centre


def hexagonal(d, n=9, angle_deg=10.0):
    """A hexagonal lattice of spacing d (um), rotated so no neighbour lies on a sector boundary."""
    i, j = np.meshgrid(np.arange(-n, n + 1), np.arange(-n, n + 1))
    xy = np.column_stack([(i + 0.5 * j).ravel() * d, (j * np.sqrt(3) / 2).ravel() * d])
    a = np.radians(angle_deg)
    return xy @ np.array([[np.cos(a), np.sin(a)], [-np.sin(a), np.cos(a)]])


@pytest.mark.parametrize("d", [12.0, 15.0, 20.0])
def test_relative_density_of_a_hexagonal_lattice(d):
    rho0 = 0.004
    xy = hexagonal(d)
    rel = fl.relative_density(xy, rho0, r_cut=45.0)
    inner = np.hypot(xy[:, 0], xy[:, 1]) < 4 * d
    np.testing.assert_allclose(rel[inner], 2 / (np.sqrt(3) * d**2) / rho0, rtol=1e-9)
    assert fl.relative_density(np.array([[0.0, 0.0], [100.0, 0.0]]), rho0, 45.0) == pytest.approx(
        [np.nan, np.nan], nan_ok=True)
    with pytest.raises(ValueError, match="rho0"):
        fl.relative_density(xy, 0.0, 45.0)


def test_relative_density_has_no_frame_and_no_one_way_neighbours():
    """Natural neighbours: the density of a sheet turned by any angle is the same cell by cell (the
    lab's sectors would single out six directions), and long edges are no neighbours."""
    rng = np.random.default_rng(1)
    xy = rng.uniform(-150, 150, size=(400, 2))
    rel = fl.relative_density(xy, 0.004, 45.0)
    for deg in (17.0, 45.0, 90.0):
        a = np.radians(deg)
        turned = xy @ np.array([[np.cos(a), np.sin(a)], [-np.sin(a), np.cos(a)]])
        np.testing.assert_allclose(fl.relative_density(turned, 0.004, 45.0), rel, rtol=1e-9)
    # a square lattice of spacing G: 4 neighbours at G and 0-4 of the (degenerate) diagonals
    sq = np.column_stack([c.ravel() for c in np.meshgrid(np.arange(10.0) * G, np.arange(10.0) * G)])
    d = fl.natural_neighbour_distance(sq, 45.0)
    inner = (sq.min(axis=1) > 0) & (sq.max(axis=1) < 9 * G)
    assert np.all((d[inner] >= G - 1e-9) & (d[inner] <= G * (4 + 4 * np.sqrt(2)) / 8 + 1e-9))
    # edges longer than r_cut are no neighbours: two triangles 100 um apart do not see each other
    tri = np.array([[0.0, 0.0], [10.0, 0.0], [5.0, 8.0]])
    pair = np.vstack([tri, tri + [100.0, 0.0]])
    side = np.hypot(5.0, 8.0)
    np.testing.assert_allclose(fl.natural_neighbour_distance(pair, 45.0),
                               np.tile([(10 + side) / 2, (10 + side) / 2, side], 2), rtol=1e-12)


def test_bin_mean_known_answer():
    xy = np.array([[1.0, 1.0], [2.0, 3.0], [17.0, 1.0], [40.0, 40.0], [5.0, 5.0]])
    out = fl.bin_mean(xy, [1.0, 3.0, 7.0, 9.0, np.nan], G, (0.0, 0.0), (2, 2))
    assert out[0, 0] == 2.0 and out[0, 1] == 7.0 and np.isnan(out[1]).all()  # (40, 40) off the grid


def expansion_dataset(k=0.1, n=14, times=(0.0, 1 / 12, 1 / 6)):
    """A run Dataset of cells at bin centres (at the middle frame) moving as x(t) = x_c (1 + k t'),
    t' = t - middle frame time: velocity k x_c exactly, the midpoint of the outer frames x_c."""
    xc = bin_centres(n)
    tm = times[len(times) // 2]
    x = np.stack([xc[:, 0] * (1 + k * (t - tm)) for t in times])
    y = np.stack([xc[:, 1] * (1 + k * (t - tm)) for t in times])
    T, N = x.shape
    ring = np.flatnonzero(np.max(np.abs(xc), axis=1) > (n / 2 - 1) * G)
    rank = -np.ones(N, dtype=np.int16)
    rank[ring[np.argsort(np.arctan2(xc[ring, 1], xc[ring, 0]))]] = np.arange(ring.size)
    zeros = np.zeros((T, N), dtype=np.int8)
    return xr.Dataset(
        {"x": (("time", "cell"), x), "y": (("time", "cell"), y),
         "vx": (("time", "cell"), k * x), "vy": (("time", "cell"), k * y),
         "border": (("time", "cell"), np.tile((rank >= 0).astype(np.int8), (T, 1))),
         "border_rank": (("time", "cell"), np.tile(rank, (T, 1))),
         "leader": (("time", "cell"), zeros), "detached": (("time", "cell"), zeros),
         "parent": ("cell", -np.ones(N, dtype=np.int64)), "birth_time": ("cell", np.zeros(N))},
        coords={"time": list(times), "cell": np.arange(N)},
        attrs={"params": json.dumps({"rho0": 1 / G**2, "r_cut": 45.0})})


def test_field_frame_of_a_uniform_expansion():
    k = 0.1
    f = fl.field_frame(expansion_dataset(k), 1 / 12, 1 / 6, G)
    assert f.attrs["time"] == pytest.approx(1 / 12)
    assert (f.attrs["piv_t0"], f.attrs["piv_t1"]) == pytest.approx((0.0, 1 / 6))
    assert (f.attrs["centre_x"], f.attrs["centre_y"]) == pytest.approx((0.0, 0.0), abs=1e-9)
    assert f["vx"].dims == ("y", "x") and f["divergence"].attrs["units"] == "1/h"
    X, Y = np.meshgrid(f["x"].values, f["y"].values)
    np.testing.assert_allclose(f["vx"].values, k * X, rtol=1e-6)
    np.testing.assert_allclose(f["speed"].values, k * np.hypot(X, Y), rtol=1e-6)
    np.testing.assert_allclose(f["divergence"].values, 2 * k, rtol=1e-6)
    np.testing.assert_allclose(f["vorticity"].values, 0.0, atol=1e-6)
    np.testing.assert_allclose(f["order"].values, 1.0, rtol=1e-6)
    # the density field is the per-cell relative density of the frame, averaged per bin
    ds = expansion_dataset(k)
    xy = np.column_stack([ds["x"].values[1], ds["y"].values[1]])
    want = fl.bin_mean(xy, fl.relative_density(xy, 1 / G**2, 45.0), G,
                       (f["x"].values[0] - G / 2, f["y"].values[0] - G / 2), f["density_rel"].shape)
    np.testing.assert_allclose(f["density_rel"].values, want, rtol=1e-12, equal_nan=True)
    # the border ring runs through the outermost bin centres
    assert np.nanmin(f["border_distance"].values) == pytest.approx(0.0, abs=1e-6)


def test_field_frame_at_the_first_frame_shifts_the_window_inside_the_record():
    f = fl.field_frame(expansion_dataset(), 0.0, 1 / 6, G)
    assert (f.attrs["piv_t0"], f.attrs["piv_t1"]) == pytest.approx((0.0, 1 / 6))
    with pytest.raises(ValueError, match="no two frames"):
        fl.field_frame(expansion_dataset(), 0.0, 1.0, G)
