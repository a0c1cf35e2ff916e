"""The time loop: known answers, reproducibility, the instability guard, the output contract."""

import numpy as np
import pytest
from conftest import CONFIG, brute_sector_neighbours, hex_patch, quiet_overrides, state_at

import leadercells as lc
from leadercells import geometry
from leadercells.model import forces
from leadercells.model.division import divide, dividing_cells, division_time


@pytest.mark.parametrize("u1_sign", [-1, 1])
@pytest.mark.parametrize("r_start", [11.0, 27.0])
def test_two_cells_relax_to_the_zero_of_eq2(u1_sign, r_start):
    over = quiet_overrides(u1_sign=u1_sign, alpha=10.0, beta=0.0)  # the zero is independent of both
    p = lc.resolve_params(CONFIG, "33kPa", over)
    ds = lc.simulate("33kPa", 0, hours=8.0, params=p, record=[8.0],
                     initial=state_at([[0, 0], [r_start, 0]]))
    r = np.hypot(float(ds.x[-1, 1] - ds.x[-1, 0]), float(ds.y[-1, 1] - ds.y[-1, 0]))
    assert r == pytest.approx(forces.equilibrium_distance(p), abs=1e-3)


def test_free_cell_velocity_variance_matches_closed_form():
    # cells 300 um apart stay beyond r_cut over 12 h: dv = -alpha v dt + sigma eta dt, eta OU(tau)
    a = np.arange(30) * 300.0
    x = np.stack(np.meshgrid(a, a), -1).reshape(-1, 2)
    s = 300.0
    p = lc.resolve_params(CONFIG, "33kPa", quiet_overrides(sigma0=s, sigma1=s))
    rng = np.random.default_rng(3)
    st = state_at(x)
    st.eta = rng.standard_normal(x.shape) * np.sqrt(1 / (2 * p.tau))
    ds = lc.simulate("33kPa", 1, hours=12.0, params=p, initial=st)
    assert int(ds.n_detached[-1]) >= len(x) - 3          # at most a pair or two met
    v = np.concatenate([ds.vx.values[12:].ravel(), ds.vy.values[12:].ravel()])
    q = 1 / (2 * p.tau)
    expected = s * s * q / (p.alpha * (p.alpha + 1 / p.tau))
    assert v.var() == pytest.approx(expected, rel=0.06)


def test_division_rate_has_eq7s_density_exponent():
    # Eq 7 written out here: T(rho) = T0 (1 + (rho/rho0)^4); a cell divides with probability
    # dt / T per step. At rho = 0.5 rho0 and 1.5 rho0 the rates differ by (1 + 1.5^4)/(1 + 0.5^4)
    # = 5.71; exponent 2 would give 2.6, exponent 1 would give 1.67.
    p = lc.resolve_params(CONFIG, "33kPa", {"T0": 0.5})   # short T0: many events per draw
    rng = np.random.default_rng(0)
    n = 400_000
    counts = {}
    for ratio in (0.5, 1.5):
        rho = np.full(n, ratio * p.rho0)
        counts[ratio] = len(dividing_cells(rho, p.dt, p, rng))
        expected = n * p.dt / (0.5 * (1 + ratio ** 4))
        assert abs(counts[ratio] - expected) < 4 * np.sqrt(expected), ratio
    assert counts[0.5] / counts[1.5] == pytest.approx(6.0625 / 1.0625, rel=0.05)
    assert division_time(np.array([0.0, 1.0, 2.0]) * p.rho0, p) == pytest.approx(
        [0.5, 1.0, 8.5])


def test_divide_gives_new_ids_parents_and_birth_times():
    p = lc.resolve_params(CONFIG, "33kPa")
    st = state_at([[0, 0], [50, 0], [0, 50]], v=np.array([[1.0, 2], [3, 4], [5, 6]]))
    st.t = 2.5
    out = divide(st, np.array([1]), p, np.random.default_rng(0))
    assert out.n == 4 and out.next_id == 5
    np.testing.assert_array_equal(out.ids, [0, 3, 2, 4])
    np.testing.assert_array_equal(out.parent, [-1, 1, -1, 1])
    np.testing.assert_allclose(out.birth, [0, 2.5, 0, 2.5])
    assert np.hypot(*(out.x[1] - out.x[3])) == pytest.approx(p.division_distance)
    np.testing.assert_allclose((out.x[1] + out.x[3]) / 2, [50, 0])
    np.testing.assert_allclose(out.v[3], [3, 4])


def test_same_seed_same_arrays_different_seed_differs():
    kw = dict(hours=0.5, config=CONFIG)
    a = lc.simulate("21kPa", 4, **kw)
    b = lc.simulate("21kPa", 4, **kw)
    c = lc.simulate("21kPa", 5, **kw)
    for name in ("x", "y", "vx", "vy", "border", "H", "density", "parent", "birth_time"):
        np.testing.assert_array_equal(a[name].values, b[name].values)
    assert not np.array_equal(a.x.values[-1, :400], c.x.values[-1, :400])


def test_euler_maruyama_blows_up_at_dt_005_and_exponential_does_not():
    over = dict(dt=0.05, record_interval=0.1)
    with pytest.warns(RuntimeWarning, match="stability bound"):
        with pytest.raises(lc.NumericalInstability) as err:
            lc.simulate("33kPa", 0, hours=3.0, config=CONFIG,
                        overrides=dict(over, integrator="euler_maruyama"))
    msg = str(err.value)
    for part in ("euler_maruyama", "dt = 0.05 h", "t = ", "Try dt <=", "um"):
        assert part in msg
    # the exponential run completes; its frames (one per step here) hold every living cell, and
    # the guard's recorded largest step is the largest displacement between frames
    ds = lc.simulate("33kPa", 0, hours=3.0, config=CONFIG,
                     overrides=dict(over, record_interval=0.05))
    alive = np.isfinite(ds.x.values)
    np.testing.assert_array_equal(alive.sum(axis=1), ds.n_cells.values)
    np.testing.assert_array_equal(alive, np.isfinite(ds.vy.values))
    step = np.hypot(np.diff(ds.x.values, axis=0), np.diff(ds.y.values, axis=0))  # NaN: born/divided
    moved = np.nanmax(step, axis=1)
    recorded = ds.max_step_displacement.values[1:]
    assert (moved <= recorded + 1e-3).all()                 # mothers move too but leave the frame
    assert np.mean(np.abs(moved - recorded) < 1e-3) > 0.9 and moved.max() > 1.0


def test_output_contract_and_roundtrip(tmp_path):
    ds = lc.simulate("9.4kPa", 0, hours=1.0, config=CONFIG, record=[0.0, 0.5, 1.0])
    assert list(ds.time.values) == pytest.approx([0.0, 0.5, 1.0])
    assert len(ds.summary_time) == 13
    alive = np.isfinite(ds.x.values)
    assert alive[0].sum() == 325 and (ds.parent.values[:325] == -1).all()
    born = ds.parent.values >= 0
    assert (ds.birth_time.values[born] > 0).all()
    assert ds.attrs["seed"] == 0 and "Fmax" in ds.attrs["params"]
    for k in range(3):
        b = ds.border.values[k] == 1
        r = ds.border_rank.values[k]
        assert set(r[b]) == set(range(b.sum()))                      # a full ranking
        assert np.isnan(ds.H.values[k][~b]).all()
        assert (ds.leader.values[k] <= ds.border.values[k]).all()
    path = lc.io.write_dataset(ds, tmp_path / "run.nc")
    back = lc.io.read_dataset(path)
    np.testing.assert_array_equal(back.x.values, ds.x.values)
    assert back.x.dtype == np.float32 and back.attrs["substrate"] == "9.4kPa"
    assert [p.name for p in tmp_path.iterdir()] == ["run.nc"]


def test_truncated_run_file_is_one_error_naming_it(tmp_path):
    ds = lc.simulate("9.4kPa", 0, hours=0.1, config=CONFIG, record=[0.0, 0.1])
    path = lc.io.write_dataset(ds, tmp_path / "run.nc")
    whole = path.read_bytes()
    for name, data in (("cut.nc", whole[: len(whole) // 2]), ("junk.nc", b"not netcdf")):
        (tmp_path / name).write_bytes(data)
        with pytest.raises(lc.io.RunFileError) as err:
            lc.io.read_dataset(tmp_path / name)
        msg = str(err.value)
        assert "\n" not in msg and msg.startswith(str(tmp_path / name)) and "truncated" in msg
    with pytest.raises(lc.io.RunFileError, match="missing.nc"):
        lc.io.read_dataset(tmp_path / "missing.nc")


@pytest.mark.parametrize("substrate,dist_mean,dist_sd", [("9.4kPa", 19.56, 4.84),
                                                         ("21kPa", 17.69, 3.99),
                                                         ("33kPa", 18.50, 4.26)])
def test_seeding_matches_table1(substrate, dist_mean, dist_sd):
    from leadercells.measure.seeding_stats import neighbour_stats
    from leadercells.model.seeding import seed_monolayer
    p = lc.resolve_params(CONFIG, substrate)
    d, a = [], []
    for seed in range(2):
        st = seed_monolayer(p, np.random.default_rng(seed))
        s = neighbour_stats(st.x, r_cut=35.0)
        d.append(s["distances"])
        a.append(s["angles"])
    d, a = np.concatenate(d), np.concatenate(a)
    assert d.mean() == pytest.approx(dist_mean, rel=0.1)
    assert d.std() == pytest.approx(dist_sd, rel=0.1)
    assert a.mean() == pytest.approx(60.0, rel=0.1)
    assert a.std() == pytest.approx(19.2, rel=0.1)


def test_neighbour_list_reuse_with_a_skin_is_exact():
    # a Verlet list (kept across divisions) must give bit-identical trajectories
    kw = dict(hours=1.0, config=CONFIG)
    a = lc.simulate("21kPa", 2, overrides=dict(neighbour_skin=0.0), **kw)
    b = lc.simulate("21kPa", 2, overrides=dict(neighbour_skin=6.0), **kw)
    assert b.attrs["neighbour_rebuilds"] < a.attrs["neighbour_rebuilds"]
    assert int(b.n_cells[-1]) > 444                                   # divisions happened
    np.testing.assert_array_equal(a.x.values, b.x.values)
    np.testing.assert_array_equal(a.vy.values, b.vy.values)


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


def recorded_loops(ds):
    """Per frame: (loop positions (L, 2) in border order, recorded H (L,)) from border_rank."""
    for k in range(len(ds.time)):
        rank = ds.border_rank.values[k]
        on = np.flatnonzero(rank >= 0)
        order = on[np.argsort(rank[on])]
        xy = np.c_[ds.x.values[k, order], ds.y.values[k, order]].astype(float)
        yield xy, ds.H.values[k, order].astype(float)


@pytest.mark.parametrize("over,curvature", [
    ({"curvature_method": "tangent"}, lambda xy: geometry.tangent_curvature(xy)),
    ({"curvature_smoothing": 5},
     lambda xy: geometry.smooth_circular(geometry.circle_curvature(xy), 5)),
    ({"curvature_method": "tangent", "curvature_smoothing": 3},
     lambda xy: geometry.smooth_circular(geometry.tangent_curvature(xy), 3)),
])
def test_curvature_knobs_reach_the_recorded_H(over, curvature):
    # a short real run; every frame's H is the chosen curvature of the recorded loop, and not the
    # default circle curvature
    ds = lc.simulate("21kPa", 1, hours=0.5, config=CONFIG, overrides=over)
    differs = 0.0
    for xy, H in recorded_loops(ds):
        np.testing.assert_allclose(H, curvature(xy), atol=2e-5)
        differs = max(differs, np.abs(H - geometry.circle_curvature(xy)).max())
    assert differs > 1e-3


def eq2(r, p):
    """Eq 2 written out (positive = repulsive), um/h^2."""
    return (p.U0 * r * np.exp(-(r / p.A0) ** 2) + p.u1_sign * p.U1 * (r - p.A1) * (r > p.A1)
            + p.U2 * np.exp(-r / p.A2) - p.U3 * (r - p.A3) ** 2 * (r > p.A3))


def one_step_velocity(neighbour_sets, x, p):
    """Euler-Maruyama from rest, noise and border forces off: v(dt) = dt sum_j F(r_ij) e_ij."""
    v = np.zeros_like(x)
    for i, js in enumerate(neighbour_sets):
        for j in js:
            d = x[i] - x[j]
            r = np.hypot(*d)
            v[i] += p.dt * eq2(r, p) * d / r
    return v


@pytest.mark.parametrize("rule", ["delaunay", "sectors", "sectors symmetric"])
def test_neighbour_rules_in_a_one_step_run_against_brute_force(rule):
    from scipy.spatial import Delaunay
    rng = np.random.default_rng(4)
    x = hex_patch(16.0, 9) + rng.normal(0, 2.5, (81, 2))
    over = quiet_overrides(integrator="euler_maruyama", sector_frame="lab", neighbours=rule.split()[0],
                           symmetric=rule.endswith("symmetric"), r_cut=30.0)
    p = lc.resolve_params(CONFIG, "21kPa", over)          # dt below Euler's bound at beta = 30
    ds = lc.simulate("21kPa", 0, hours=p.dt, params=p, record=[0.0, p.dt], initial=state_at(x))
    sets = [set() for _ in x]
    if rule == "delaunay":
        for tri in Delaunay(x).simplices:
            for a, b in ((0, 1), (1, 2), (0, 2)):
                i, j = tri[a], tri[b]
                if np.hypot(*(x[i] - x[j])) < p.r_cut:
                    sets[i].add(j)
                    sets[j].add(i)
    else:
        for i, row in enumerate(brute_sector_neighbours(x, p.r_cut)):
            sets[i].update(int(j) for j in row if j >= 0)
        if rule.endswith("symmetric"):
            for i in range(len(x)):
                for j in list(sets[i]):
                    sets[j].add(i)
    v = np.c_[ds.vx.values[1], ds.vy.values[1]]
    np.testing.assert_allclose(v, one_step_velocity(sets, x, p), rtol=1e-5, atol=1e-5)
    directed = [set(int(j) for j in row if j >= 0) for row in brute_sector_neighbours(x, p.r_cut)]
    if rule != "sectors":                                 # the rule changes who pushes whom
        assert np.abs(v - one_step_velocity(directed, x, p)).max() > 0.1
