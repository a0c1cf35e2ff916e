"""The time loop: known answers, reproducibility, the instability guard, the output contract."""

import numpy as np
import pytest

import leadercells as lc
from leadercells.model import forces
from leadercells.model.division import divide, dividing_cells, division_time

from conftest import CONFIG, quiet_overrides, state_at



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


def test_division_rate_matches_eq7():
    p = lc.resolve_params(CONFIG, "33kPa")
    rng = np.random.default_rng(0)
    for ratio in (0.5, 1.0, 1.5):
        rho = np.full(200000, ratio * p.rho0)
        k = len(dividing_cells(rho, p.dt, p, rng))
        expected = len(rho) * p.dt / division_time(rho[:1], p)[0]
        assert abs(k - expected) < 4 * np.sqrt(expected)
    assert division_time(np.array([p.rho0]), p)[0] == pytest.approx(2 * p.T0)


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
    ds = lc.simulate("33kPa", 0, hours=3.0, config=CONFIG, overrides=dict(over))
    assert np.isfinite(ds.x.values[-1][np.isfinite(ds.x.values[-1])]).all()
    assert float(ds.max_step_displacement.max()) < 0.5 * 15.9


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
