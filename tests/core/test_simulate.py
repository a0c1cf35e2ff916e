"""leadercells.core.simulate, the time loop: known answers, reproducibility, the instability guard,
the output contract, neighbour-list reuse and the neighbour rules in a one-step run."""

import numpy as np
import pytest
from testkit import CONFIG, brute_sector_neighbours, hex_patch, quiet_overrides, state_at

import leadercells as lc
from leadercells import geometry
from leadercells.model import forces


def recorded_loops(ds):
    """Per frame: (loop positions (L, 2) in border order, recorded H (L,)) from border_rank."""
    for k in range(len(ds.time)):
        rank = ds.border_rank.values[k]
        on = np.flatnonzero(rank >= 0)
        order = on[np.argsort(rank[on])]
        xy = np.c_[ds.x.values[k, order], ds.y.values[k, order]].astype(float)
        yield xy, ds.H.values[k, order].astype(float)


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


def test_neighbour_list_reuse_with_a_skin_is_exact():
    # a Verlet list (kept across divisions) must give bit-identical trajectories
    kw = dict(hours=1.0, config=CONFIG)
    a = lc.simulate("21kPa", 2, overrides=dict(neighbour_skin=0.0), **kw)
    b = lc.simulate("21kPa", 2, overrides=dict(neighbour_skin=6.0), **kw)
    assert b.attrs["neighbour_rebuilds"] < a.attrs["neighbour_rebuilds"]
    assert int(b.n_cells[-1]) > 444                                   # divisions happened
    np.testing.assert_array_equal(a.x.values, b.x.values)
    np.testing.assert_array_equal(a.vy.values, b.vy.values)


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
