"""leadercells.measure.observables: the border polygon, the 50-100 um band, the leader
percentage, the normalised area, the radial and PIV velocities, the frame lookup and measure_run
on hand-built runs with known answers."""

import math

import numpy as np
import pytest
import xarray as xr
from testkit import SQUARE, circle

from leadercells.measure import observables as obs


def rings_disc(spacing=10.0, n_rings=15, r_border=150.0):
    """Cells on concentric rings at radii spacing*(k + 1/2) plus a border ring at r_border."""
    radii, pts = [], []
    for k in range(n_rings):
        rk = spacing * (k + 0.5)
        n = max(1, round(2 * np.pi * rk / spacing))
        pts.append(circle(rk, n, phase=0.1 * k))
        radii += [rk] * n
    nb = round(2 * np.pi * r_border / spacing)
    pts.append(circle(r_border, nb))
    radii += [r_border] * nb
    return np.vstack(pts), np.array(radii), nb


C_RATE = 0.05  # 1/h: positions x(t) = (1 + C_RATE t) x0, so v = C_RATE x0


def expanding_disc_dataset(times=(0.0, 16 - 1 / 6, 16.0)):
    """A run file per docs/netcdf.md: a rings disc expanding radially, one detached cell, one
    division between the last two frames, five leaders at the last frame."""
    xy0, radii, nb = rings_disc()
    n_seed = len(xy0)
    mother = int(np.flatnonzero(radii == 25)[0])       # divides between the last two frames
    n = n_seed + 3                                     # + detached cell + two daughters
    T = len(times)
    x = np.full((T, n), np.nan, np.float32)
    y, vx, vy = x.copy(), x.copy(), x.copy()
    border = np.zeros((T, n), np.int8)
    rank = np.full((T, n), -1, np.int16)
    leader, detached = border.copy(), border.copy()
    for k, t in enumerate(times):
        s = 1 + C_RATE * t
        p = np.vstack([xy0 * s, [[600.0 + 10 * t, 0.0]]])
        v = np.vstack([xy0 * C_RATE, [[10.0, 0.0]]])
        x[k, :n_seed + 1], y[k, :n_seed + 1] = p[:, 0], p[:, 1]
        vx[k, :n_seed + 1], vy[k, :n_seed + 1] = v[:, 0], v[:, 1]
        detached[k, n_seed] = 1
        border[k, n_seed - nb:n_seed] = 1
        rank[k, n_seed - nb:n_seed] = np.arange(nb)
        if k == T - 1:
            m = xy0[mother] * s
            for d, sign in ((n_seed + 1, 1), (n_seed + 2, -1)):
                x[k, d], y[k, d] = m[0] + sign * 2.5, m[1]
                vx[k, d], vy[k, d] = xy0[mother] * C_RATE
            x[k, mother] = y[k, mother] = vx[k, mother] = vy[k, mother] = np.nan
            leader[k, n_seed - nb:n_seed - nb + 5] = 1
    dims = ("time", "cell")
    H = np.where(border == 1, -1 / 150, np.nan).astype(np.float32)
    ds = xr.Dataset(
        {"x": (dims, x), "y": (dims, y), "vx": (dims, vx), "vy": (dims, vy), "border": (dims, border),
         "border_rank": (dims, rank), "leader": (dims, leader), "detached": (dims, detached),
         "H": (dims, H), "density": (dims, np.full((T, n), 0.004, np.float32)),
         "parent": ("cell", np.r_[np.full(n_seed + 1, -1), mother, mother].astype(np.int64)),
         "birth_time": ("cell", np.r_[np.zeros(n_seed + 1), times[-1], times[-1]])},
        coords={"time": np.array(times, float), "cell": np.arange(n)},
    )
    return ds, xy0, radii, nb


def test_border_polygon_sorts_by_rank_and_skips_interior():
    xy = np.array([[0, 0], [5, 5], [10, 0], [10, 10], [0, 10]], float)
    rank = np.array([0, -1, 1, 2, 3])
    np.testing.assert_array_equal(obs.border_polygon(xy[[3, 1, 0, 4, 2]], rank[[3, 1, 0, 4, 2]]), SQUARE)


def test_band_mask_picks_exactly_the_rings_50_to_100_um_from_the_edge():
    xy, radii, nb = rings_disc()
    loop = xy[-nb:]
    outside = circle(210.0, 12)                       # 60 um outside the edge: never in the band
    mask = obs.band_mask(np.vstack([xy, outside]), loop, 50, 100)
    assert not mask[-12:].any()
    picked = np.unique(radii[mask[:-12]])
    np.testing.assert_array_equal(picked, [55, 65, 75, 85, 95])
    assert mask[:-12].sum() == (np.isin(radii, [55, 65, 75, 85, 95])).sum()
    assert not obs.band_mask(xy, loop[:2]).any()      # degenerate loop: empty band


def test_leader_percentage_hand_built():
    border = np.array([1, 1, 1, 1, 0, 0, 0, 0, 0, 0], bool)
    leader = np.array([0, 1, 0, 0, 0, 0, 0, 0, 0, 0], bool)
    assert obs.leader_percentage(leader, border) == pytest.approx((25.0, 10.0))
    pb, pa = obs.leader_percentage(np.zeros(3, bool), np.zeros(3, bool))
    assert math.isnan(pb) and pa == 0.0


def test_normalised_area_scaled_loop():
    loop = circle(100, 300) + [3.0, -7.0]
    assert obs.normalised_area(1.5 * loop, loop) == pytest.approx(2.25)
    assert obs.normalised_area(loop[::-1], loop) == pytest.approx(1.0)   # orientation-free
    assert math.isnan(obs.normalised_area(loop, loop[:2]))


def test_radial_velocity_rigid_expansion():
    rng = np.random.default_rng(1)
    x0 = np.array([30.0, -20.0])
    xy = x0 + rng.uniform(-200, 200, (2000, 2))
    c = 0.07
    v = c * (xy - x0)
    r = np.hypot(*(xy - x0).T)
    band = (r >= 50) & (r <= 100)
    assert obs.radial_velocity(xy, v, x0, band) == pytest.approx(c * r[band].mean(), rel=1e-12)
    # the centre matters: from the origin the answer is different
    assert abs(obs.radial_velocity(xy, v, [0, 0], band) - c * r[band].mean()) > 0.01


def test_radial_velocity_uniform_radial_field_and_rotation():
    rng = np.random.default_rng(2)
    xy = rng.uniform(-150, 150, (1500, 2))
    rhat = xy / np.hypot(*xy.T)[:, None]
    u = 12.0
    assert obs.radial_velocity(xy, u * rhat, [0, 0]) == pytest.approx(u, rel=1e-12)
    rot = u * np.column_stack([-rhat[:, 1], rhat[:, 0]])
    assert obs.radial_velocity(xy, rot, [0, 0]) == pytest.approx(0.0, abs=1e-10)
    # a cell on the centre and a non-finite velocity are left out; an empty mask gives NaN
    xy2, v2 = np.vstack([xy, [[0, 0], [5, 5]]]), np.vstack([u * rhat, [[9, 9], [np.nan, 0]]])
    assert obs.radial_velocity(xy2, v2, [0, 0]) == pytest.approx(u, rel=1e-12)
    assert math.isnan(obs.radial_velocity(xy, u * rhat, [0, 0], np.zeros(len(xy), bool)))


def test_piv_speed_of_uniform_radial_field():
    rng = np.random.default_rng(3)
    r = 250 * np.sqrt(rng.uniform(0, 1, 6000))
    a = rng.uniform(0, 2 * np.pi, 6000)
    xy0 = np.column_stack([r * np.cos(a), r * np.sin(a)])
    u, dt = 10.0, 1 / 6
    xy1 = xy0 + u * dt * xy0 / r[:, None]
    ids = np.arange(6000)
    loop = circle(260, 400)
    speed = obs.piv_velocity(xy0, xy1, ids, ids, dt, 16.0, lambda c: obs.band_mask(c, loop, 50, 100))
    # a bin at radius >= 160 um spans < 0.15 rad of direction: |mean r_hat| > 0.998
    assert speed == pytest.approx(u, rel=3e-3)
    assert speed < u                                   # averaging directions can only shorten
    assert obs.piv_velocity(xy0, xy1, ids, ids, dt, 16.0, lambda c: np.zeros(len(c), bool)) != speed


def test_piv_field_matches_brute_force_and_matches_by_id():
    rng = np.random.default_rng(4)
    xy0 = rng.uniform(0, 100, (200, 2))
    ids0 = np.arange(200) + 1000
    disp = rng.normal(0, 2, (200, 2))
    xy1 = xy0 + disp
    # cell 1005 divided: gone in frame 1, replaced by two new ids far away with huge displacements
    keep = ids0 != 1005
    ids1 = np.concatenate([ids0[keep], [5000, 5001]])
    xy1 = np.vstack([xy1[keep], [[500.0, 500.0], [-400.0, 0.0]]])
    perm = rng.permutation(len(ids1))                  # frames need not be in the same order
    ids1, xy1 = ids1[perm], xy1[perm]
    dt, g = 0.25, 16.0
    centres, vel, counts = obs.piv_field(xy0, xy1, ids0, ids1, dt, g)

    bins = {}
    pos1 = {int(i): p for i, p in zip(ids1, xy1)}
    for i, p0 in zip(ids0, xy0):
        if int(i) not in pos1:
            continue
        p1 = pos1[int(i)]
        key = (math.floor((p0[0] + p1[0]) / 2 / g), math.floor((p0[1] + p1[1]) / 2 / g))
        bins.setdefault(key, []).append((p1 - p0) / dt)
    assert len(bins) == len(centres) and counts.sum() == 199
    for c, v, n in zip(centres, vel, counts):
        key = (int(round(c[0] / g - 0.5)), int(round(c[1] / g - 0.5)))
        np.testing.assert_allclose(v, np.mean(bins[key], axis=0), rtol=1e-12, atol=1e-12)
        assert n == len(bins[key])
    speed = obs.piv_velocity(xy0, xy1, ids0, ids1, dt, g)
    assert speed == pytest.approx(np.mean([np.hypot(*np.mean(b, axis=0)) for b in bins.values()]))
    with pytest.raises(ValueError, match="dt_h"):
        obs.piv_field(xy0, xy1, ids0, ids1, 0.0)


def test_frame_picks_nearest_alive_cells_and_errors_clearly():
    ds, xy0, radii, nb = expanding_disc_dataset()
    f = obs.frame(ds, 15.8333)
    assert f["time"] == pytest.approx(16 - 1 / 6)
    assert len(f["ids"]) == len(xy0) + 1 and f["xy"].shape == (len(xy0) + 1, 2)
    last = obs.frame(ds, 16.0)
    assert len(last["ids"]) == len(xy0) + 2            # mother gone, two daughters in
    assert last["border"].sum() == nb and last["leader"].sum() == 5 and last["detached"].sum() == 1
    assert last["border"].dtype == bool and np.isnan(last["H"][~last["border"]]).all()
    with pytest.raises(ValueError, match=r"t = 8.*available times.*15\.8333"):
        obs.frame(ds, 8.0)
    with pytest.raises(KeyError, match="border_rank"):
        obs.frame(ds.drop_vars("border_rank"), 16.0)


def test_measure_run_on_hand_built_dataset():
    ds, xy0, radii, nb = expanding_disc_dataset()
    m = obs.measure_run(ds, t=16.0)
    s = 1 + C_RATE * 16
    n_cells = len(xy0) + 2
    assert m["time_h"] == 16.0 and m["n_cells"] == n_cells
    assert m["n_detached"] == 1 and m["detached_pct"] == pytest.approx(100 / n_cells)
    assert m["n_border"] == nb and m["n_leaders"] == 5
    assert m["leader_pct_border"] == pytest.approx(500 / nb)
    assert m["leader_pct_all"] == pytest.approx(500 / n_cells)
    assert m["normalised_area"] == pytest.approx(s**2, rel=1e-6)
    assert m["area_um2"] == pytest.approx(0.5 * nb * (150 * s) ** 2 * np.sin(2 * np.pi / nb), rel=1e-6)
    # band at 16 h: 50-100 um inside the border ring (radius 270 um) -> rings at 95, 105, 115 um (t=0)
    in_band = np.isin(radii, [95, 105, 115])
    assert m["n_band"] == in_band.sum()
    # radial velocity of cell i is C_RATE * |x0_i| up to the small centroid shift from the division
    assert m["radial_velocity"] == pytest.approx(C_RATE * radii[in_band].mean(), rel=1e-3)
    # PIV: the displacement field is exactly C_RATE x0 (dividing mother and daughters unmatched).
    # Brute force: bin midpoints on the 16 um grid, keep bins whose centre is 50-100 um inside the
    # border circle (radius 270 um; the 94-gon differs from it by < 0.2 um), mean of |mean v|.
    t1, t0 = 16.0, 16 - 1 / 6
    bins, mother = {}, int(np.flatnonzero(radii == 25)[0])
    for i, p in enumerate(xy0):
        if i == mother:
            continue                                   # divided in between: unmatched
        mid = p * (2 + C_RATE * (t0 + t1)) / 2
        bins.setdefault((math.floor(mid[0] / 16), math.floor(mid[1] / 16)), []).append(C_RATE * p)
    speeds = []
    for (bx, by), vs in bins.items():
        depth = 150 * s - math.hypot((bx + 0.5) * 16, (by + 0.5) * 16)
        assert abs(depth - 50) > 0.2 and abs(depth - 100) > 0.2   # no bin on the band's edge
        if 50 <= depth <= 100:
            speeds.append(math.hypot(*np.mean(vs, axis=0)))
    assert m["n_piv_bins"] == len(speeds) > 20
    assert m["piv_velocity"] == pytest.approx(np.mean(speeds), rel=1e-5)   # float32 storage
    assert m["piv_dt_h"] == pytest.approx(1 / 6)


def test_measure_run_netcdf_round_trip(tmp_path):
    pytest.importorskip("netCDF4")
    ds, *_ = expanding_disc_dataset()
    path = tmp_path / "run.nc"
    ds.to_netcdf(path)
    with xr.open_dataset(path) as back:
        m_file = obs.measure_run(back.load())
    m_mem = obs.measure_run(ds)
    for k, v in m_mem.items():
        assert m_file[k] == pytest.approx(v, rel=1e-6), k


def test_measure_run_missing_frames_is_a_clear_error():
    ds, *_ = expanding_disc_dataset(times=(0.0, 16.0))
    with pytest.raises(ValueError, match="not earlier"):
        obs.measure_run(ds, t=16.0)
    ds, *_ = expanding_disc_dataset(times=(0.0, 9.8333, 10.0))
    with pytest.raises(ValueError, match="t = 16"):
        obs.measure_run(ds, t=16.0)
