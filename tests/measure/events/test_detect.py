"""Tests of leadercells.measure.events on hand-built runs and lineages with known answers."""

import copy

import numpy as np
import pandas as pd
import pytest

import leadercells as lc
from leadercells.measure import events as ev

SPACING = 1 / 12  # h, 5-min frames
G = 16.0


def config(**over):
    analysis = {"piv_interval": 1 / 6, "piv_grid": G, "events": {
        "leader_min_duration": 0.25, "origin_lag": 2.0, "map_radius": 100.0, "map_grid": 10.0,
        "onset_lags_min": [-120, -60, -30, -15, 0], "division_lags_min": [-60, -30, -15, 5],
        "controls_per_event": 3, "onset_control_window": 2.0, "division_control_window": 1.0,
        "edge_width": 50.0, "site_radius": 20.0, "behind_width": 40.0, "behind_depth": 80.0,
        "flow_radius": 30.0, "deep_interior": 100.0, "region_interval": 0.5, "bootstrap": 200,
        "seed": 0, **over}}
    return ev.event_config(analysis)


def lattice_run(T=40, n=16, k=0.01, name="r0"):
    """Cells at the bin centres of an n x n block (at t = 0), moving as x(t) = x_c (1 + k t):
    velocity k x_c (a uniform radial expansion, divergence 2k), displacements small enough to stay
    in their bins. The outer ring is the border loop (ranked counter-clockwise). No leaders, no
    divisions; tests switch them on."""
    c = (np.arange(n) - n / 2 + 0.5) * G
    X, Y = np.meshgrid(c, c)
    xc = np.column_stack([X.ravel(), Y.ravel()])
    N = len(xc)
    times = np.arange(T) * SPACING
    x = xc[:, 0][None, :] * (1 + k * times[:, None])
    y = xc[:, 1][None, :] * (1 + k * times[:, None])
    ring = np.flatnonzero(np.max(np.abs(xc), axis=1) > (n / 2 - 1) * G)
    rank = -np.ones(N, dtype=np.int64)
    rank[ring[np.argsort(np.arctan2(xc[ring, 1], xc[ring, 0]))]] = np.arange(ring.size)
    return ev.RunArrays(
        name=name, substrate="sub", seed=0, times=times, spacing=SPACING, ids=np.arange(N),
        parent=-np.ones(N, dtype=np.int64), birth_time=np.zeros(N), x=x, y=y,
        border=np.tile(rank >= 0, (T, 1)), border_rank=np.tile(rank, (T, 1)),
        leader=np.zeros((T, N), dtype=bool), detached=np.zeros((T, N), dtype=bool),
        H=np.where(np.tile(rank >= 0, (T, 1)), 0.0, np.nan), density=np.full((T, N), 1 / G**2),
        rho0=1 / G**2, r_cut=45.0)


def cell_at(run, x, y):
    return int(np.argmin(np.hypot(run.x[0] - x, run.y[0] - y)))


# --- leader onsets ---------------------------------------------------------------------------------

def test_a_ten_minute_leader_is_no_onset_fifteen_minutes_is():
    leader = np.zeros((30, 3), dtype=bool)
    leader[5:7, 0] = True            # 2 frames = 10 min: a flicker
    leader[4:7, 1] = True            # 3 frames = 15 min: an onset at frame 4
    leader[2, 2] = True              # flicker, then a long stretch from frame 10 to the end
    leader[10:, 2] = True
    frames, cells, duration = ev.leader_onsets(leader, SPACING, 0.25)
    assert cells.tolist() == [1, 2] and frames.tolist() == [4, 10]
    np.testing.assert_allclose(duration, [0.25, 20 * SPACING])
    assert ev.leader_onsets(leader, SPACING, 0.5)[1].tolist() == [2]


def test_origin_is_read_two_hours_back_through_the_mother():
    T, N = 60, 3
    alive = np.zeros((T, N), dtype=bool)
    border = np.zeros((T, N), dtype=bool)
    parent = np.array([-1, 0, 0])
    alive[:30, 0] = True             # the mother divides after frame 29
    alive[30:, 1:] = True            # her daughters from frame 30
    border[20, 0] = True             # the mother is a border cell at frame 20 only
    lag = 24                         # 2 h of 5-min frames
    got, at = ev.origins(np.array([44, 44, 10]), np.array([1, 2, 0]), lag, alive, border, parent)
    assert got.tolist() == [True, True, False] and at.tolist() == [20, 20, 0]
    border[20, 0] = False
    border[20, 1] = True             # a flag on a column not yet alive is not read
    assert ev.origins(np.array([44]), np.array([1]), lag, alive, border, parent)[0].tolist() == [False]


def test_find_events_onset_row():
    run = lattice_run(T=60)
    c = cell_at(run, 7.5 * G, 0.5 * G)       # a border cell on the right
    run.leader[30:36, c] = True
    onsets, divs = ev.find_events(run, config())
    assert len(onsets) == 1 and len(divs) == 0
    row = onsets.iloc[0]
    assert row["cell"] == c and row["onset_time"] == pytest.approx(30 * SPACING)
    assert row["duration"] == pytest.approx(0.5) and row["origin"] == "border"
    assert row["origin_time"] == pytest.approx(6 * SPACING)
    assert (row["x"], row["y"]) == pytest.approx((run.x[30, c], run.y[30, c]))
    # radial straight line: tortuosity 1
    assert row["tortuosity"] == pytest.approx(1.0) and row["alive_end"] == pytest.approx(59 * SPACING)


# --- tortuosity ------------------------------------------------------------------------------------

def test_tortuosity_known_answers_and_nan_frames():
    xy = np.array([[np.nan, np.nan], [0, 0], [3, 0], [3, 4], [np.nan, np.nan]], float)
    path, net, tort = ev.tortuosity(xy)
    assert (path, net, tort) == pytest.approx((7.0, 5.0, 1.4))
    assert np.isnan(ev.tortuosity(np.array([[0, 0], [1, 0], [0, 0]], float))[2])  # back to start
    assert np.isnan(ev.tortuosity(np.array([[1.0, 2.0]]))[2])


# --- divisions -------------------------------------------------------------------------------------

def test_division_site_and_daughters_from_a_hand_built_lineage():
    run = lattice_run(T=30)
    N = run.ids.size
    m = cell_at(run, 7.5 * G, 2.5 * G)     # a border cell divides after frame 11
    add = 2
    run.ids = np.arange(N + add) + 100      # ids differ from columns
    run.parent = np.concatenate([run.parent, [m, m]])
    run.birth_time = np.concatenate([run.birth_time, [11.4 * SPACING] * 2])
    for name in ("x", "y"):
        a = getattr(run, name)
        new = np.full((a.shape[0], add), np.nan)
        new[12:] = a[12:, m][:, None] + np.array([-2.5, 2.5])
        a = np.concatenate([a, new], axis=1)
        a[12:, m] = np.nan
        setattr(run, name, a)
    for name in ("border", "leader", "detached"):
        a = getattr(run, name)
        setattr(run, name, np.concatenate([a, np.zeros((a.shape[0], add), bool)], axis=1))
    for name in ("H", "density"):
        a = getattr(run, name)
        setattr(run, name, np.concatenate([a, np.full((a.shape[0], add), np.nan)], axis=1))
    run.border[12:, m] = False
    run.border_rank = np.concatenate([run.border_rank, -np.ones((30, add), int)], axis=1)
    run.border_rank[12:, m] = -1
    _, divs = ev.find_events(run, config())
    assert len(divs) == 1
    d = divs.iloc[0]
    assert (d["mother"], d["daughter1"], d["daughter2"]) == (m + 100, N + 100, N + 101)
    assert d["time"] == pytest.approx(11.4 * SPACING) and d["mother_border"] == 1
    assert (d["x"], d["y"]) == pytest.approx((run.x[11, m], run.y[11, m]))
    # the lineage: the mother stands for herself before, the daughters after
    alive, kids = run.alive, ev.children(run.parent)
    assert ev.tracked(m, 5, alive, run.parent, kids) == [m]
    assert ev.tracked(m, 20, alive, run.parent, kids) == [N, N + 1]
    assert ev.tracked(N + 1, 5, alive, run.parent, kids) == [m]
    with pytest.raises(ValueError, match="expected 2"):
        ev.divisions(np.array([-1, 0]), np.zeros(2), alive[:, :2])


# --- the event frame -------------------------------------------------------------------------------

def test_event_frame_puts_a_cell_moving_outward_at_the_centre_pointing_up():
    k = 0.01
    run = lattice_run(k=k)
    c = cell_at(run, 3.5 * G, 0.5 * G)     # an interior cell right of the centre: r_hat ~ +x
    samples = pd.DataFrame({"event": ["division"], "col": [c], "frame": [20]})
    cfg = config()
    maps = ev.sample_maps(run, samples, cfg)
    axis = ev.map_axis(cfg)
    mid = np.flatnonzero(axis == 0)[0]
    r = np.hypot(run.x[20, c], run.y[20, c])
    # at the centre the velocity k x_c (x_c the bin centre) points along v (up) only
    assert maps["vy"][0, mid, mid] == pytest.approx(k * np.hypot(3.5, 0.5) * G, rel=1e-4)
    assert abs(maps["vx"][0, mid, mid]) < 1e-3 * k * r + 1e-6
    # the velocity component along v grows with v: k (r + v) up the map (bins of 16 um)
    assert maps["vy"][0, mid + 5, mid] > maps["vy"][0, mid, mid] > maps["vy"][0, mid - 5, mid]
    # divergence of the expansion, 2k, everywhere inside the sheet; NaN outside the disc
    inside = np.isfinite(maps["divergence"][0])
    np.testing.assert_allclose(maps["divergence"][0][inside], 2 * k, rtol=1e-3)
    assert np.isnan(maps["divergence"][0, 0, 0])   # corner of the map: beyond 100 um
    pts, e_u, e_v = ev.event_frame((1.0, 2.0), (0.0, 3.0), np.array([-10.0, 0.0, 10.0]))
    np.testing.assert_allclose(e_v, [0, 1])
    np.testing.assert_allclose(e_u, [1, 0])
    np.testing.assert_allclose(pts[2, 1], [1.0, 12.0])   # v = +10: up
    np.testing.assert_allclose(pts[1, 2], [11.0, 2.0])   # u = +10: right


def test_sample_bins_picks_the_containing_bin():
    field = np.arange(6.0).reshape(2, 3)
    pts = np.array([[0.5, 0.5], [2.9, 1.1], [-0.1, 0.0], [1.0, 2.0]]) * G
    np.testing.assert_array_equal(ev.sample_bins(field, (0.0, 0.0), G, pts)[:2], [0.0, 5.0])
    assert np.isnan(ev.sample_bins(field, (0.0, 0.0), G, pts)[2:]).all()


# --- controls, averages, bootstrap -----------------------------------------------------------------

def run_with_onset(name="r0", seed_leaders=True):
    run = lattice_run(T=60, name=name)
    c = cell_at(run, 7.5 * G, 0.5 * G)
    run.leader[30:36, c] = True
    if seed_leaders:
        run.leader[50:52, cell_at(run, -7.5 * G, 0.5 * G)] = True    # a flicker within 2 h: no control
    return run, c


def test_onset_controls_are_border_cells_not_leading_within_two_hours():
    run, c = run_with_onset()
    flicker = cell_at(run, -7.5 * G, 0.5 * G)
    cfg = config(controls_per_event=1000)
    res = ev.analyse_run(run, cfg)
    s = res["samples"]
    ctrl = set(s[(s["group"] == "control") & (s["event"] == "onset")]["col"])
    border = set(np.flatnonzero(run.border[30]))
    assert ctrl == border - {c, flicker}
    assert set(s[s["group"] == "event"]["lag"]) == {-120.0, -60.0, -30.0, -15.0, 0.0}
    # seeded: the same run gives the same controls; another seed others
    few = config(controls_per_event=3)
    a, b = ev.analyse_run(run, few), ev.analyse_run(run, few)
    pd.testing.assert_frame_equal(a["samples"], b["samples"])
    other = ev.analyse_run(run, config(controls_per_event=3, seed=7))
    assert set(a["samples"]["col"]) != set(other["samples"]["col"])


def test_the_average_of_identical_events_equals_one_of_them():
    run, c = run_with_onset()
    cfg = config()
    one = ev.analyse_run(run, cfg)
    twin = copy.deepcopy(one)
    twin["name"] = "r1"
    for table in ("onsets", "divisions"):
        twin[table]["run"] = "r1"
    out = ev.combine([one, twin], cfg, lambda name: run)
    s = one["samples"]
    mine = s[(s["group"] == "event") & (s["event"] == "onset")]
    maps = ev.sample_maps(run, mine, cfg)
    m = out["maps"]
    for j, lag in enumerate(mine["lag"]):
        got = m["order"].sel(event="onset", substrate="sub", lag=lag, group="event").values
        np.testing.assert_allclose(got, maps["order"][j], rtol=1e-6, equal_nan=True)
        np.testing.assert_allclose(m["example_order"].sel(event="onset", substrate="sub", lag=lag).values,
                                   maps["order"][j], rtol=1e-6, equal_nan=True)
        assert int(m["n_events"].sel(event="onset", substrate="sub", lag=lag, group="event")) == 2
        assert int(m["n_runs"].sel(event="onset", substrate="sub", lag=lag, group="event")) == 2
    assert str(m["example_run"].sel(event="onset", substrate="sub").values) == "r0"
    assert int(m["example_cell"].sel(event="onset", substrate="sub")) == c
    # lags that do not apply to an event type are NaN; no division: NaN, n = 0
    assert np.isnan(m["order"].sel(event="onset", lag=5.0).values).all()
    assert (m["n_events"].sel(event="division") == 0).all()
    assert m["order"].dims == ("event", "substrate", "lag", "group", "v", "u")
    # two identical runs: every bootstrap resample has the same difference
    e = out["events"]
    row = e[(e["quantity"] == "order_100um") & (e["lag_min"] == 0)].iloc[0]
    assert row["ci_low"] == pytest.approx(row["difference"]) == pytest.approx(row["ci_high"])
    assert row["n_events"] == 2 and row["n_runs"] == 2
    assert list(out["leader_onsets"]["run"]) == ["r0", "r1"]


def test_bootstrap_resamples_runs_not_cells():
    # run A: 100 event samples of 1; run B: 1 event sample of 0; controls 0 in both
    weights = ev.run_weights(2, 4000, np.random.default_rng(0))
    got = ev.bootstrap_difference([100.0, 0.0], [100, 1], [0.0, 0.0], [5, 5], weights)
    assert got["event_mean"] == pytest.approx(100 / 101) and got["difference"] == pytest.approx(100 / 101)
    # a quarter of the resamples hold run B twice (difference 0), a quarter run A twice (1)
    assert got["ci_low"] == 0.0 and got["ci_high"] == 1.0
    none = ev.bootstrap_difference([0.0], [0], [1.0], [1], ev.run_weights(1, 10, np.random.default_rng(0)))
    assert np.isnan(none["event_mean"]) and np.isnan(none["ci_low"])


def test_event_config_names_the_bad_key():
    """The schema's words (leadercells.planning.schema), as a ConfigError naming the key: what was
    expected, what was given; the one cross-key check (deep_interior >= edge_width) in Python."""
    with pytest.raises(lc.ConfigError,
                       match=r"^analysis.events.map_radius: expected a number > 0, got -1 \(int\)$"):
        config(map_radius=-1)
    with pytest.raises(lc.ConfigError, match=r"^analysis.events.controls_per_event: expected an "
                       r"integer >= 1, got 2.5 \(float\)$"):
        config(controls_per_event=2.5)
    with pytest.raises(lc.ConfigError, match=r"^analysis.events.onset_lags_min: expected a "
                       r"non-empty list, each distinct, got '0' \(str\)$"):
        config(onset_lags_min="0")
    with pytest.raises(lc.ConfigError, match=r"^analysis.events.seed: missing \(required: "):
        ev.event_config({"piv_interval": 1, "piv_grid": 1,
                         "events": {k: 1 for k in ev.EVENT_KEYS if k != "seed"}})
    with pytest.raises(lc.ConfigError, match=r"^analysis.events.deep_interior: expected a distance "
                       r">= edge_width"):
        config(deep_interior=1.0, edge_width=2.0)


def test_uneven_frames_are_refused():
    with pytest.raises(ValueError, match="evenly spaced"):
        ev.even_spacing(np.array([0.0, 1.8333, 2.0]))


def test_representative_is_the_event_closest_to_the_mean_with_every_lag():
    lags = [-30.0, 0.0]

    def result(values, n_lags):
        rows = [("onset", e, "event", lag) for e, n in enumerate(n_lags) for lag in lags[:n]]
        maps = np.concatenate([np.zeros((0, 3, 3), np.float32)]
                              + [np.full((n, 3, 3), v, dtype=np.float32) for v, n in zip(values, n_lags)])
        return {"samples": pd.DataFrame(rows, columns=["event", "index", "group", "lag"]),
                "select": {"onset": maps}}

    mean = np.full((2, 3, 3), 0.5)
    # run 0: maps 0.0 and 1.0; run 1: 0.45 but one lag only, then 0.6 (the pick), then 0.4 (closer
    # but with one lag only)
    results = [result([0.0, 1.0], [2, 2]), result([0.45, 0.6, 0.4], [1, 2, 1])]
    assert ev.representative(results, {}, "onset", mean, lags) == (1, 1)
    results[1]["select"]["onset"][1:3] = np.nan   # its maps empty: the tie 0.0 / 1.0 goes to run 0
    assert ev.representative(results, {}, "onset", mean, lags) == (0, 0)
    assert ev.representative([result([], [])], {}, "onset", mean, lags) is None


def test_shipped_event_config_and_schema_agree():
    import yaml
    from conftest import CONFIG, ROOT

    schema = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())
    events = schema["properties"]["analysis"]["properties"]["events"]
    assert set(events["required"]) == set(events["properties"]) == set(ev.EVENT_KEYS)
    cfg = ev.event_config(yaml.safe_load(CONFIG.read_text())["analysis"])
    assert cfg["onset_lags_min"] == [-120, -60, -30, -15, 0] and cfg["division_lags_min"] == [-60, -30, -15, 5]
    assert list(ev.lag_axis(cfg)) == [-120, -60, -30, -15, 0, 5]
    assert ev.map_axis(cfg).size == 21 and ev.map_axis(cfg)[0] == -100.0


# --- known answers of the per-sample numbers ---------------------------------------------------
# Each test below fails under one of the mutants the review ran: edge and interior swapped, site
# and ring swapped, the density behind negated or read ahead, border normals pointing inward.

def disc_maps(cfg, **fields):
    """Maps (1, n, n) of the given fields as functions of (U, V), NaN elsewhere."""
    axis = ev.map_axis(cfg)
    U, V = np.meshgrid(axis, axis)
    base = {name: np.full((1,) + U.shape, np.nan) for name in ev.SAMPLED}
    for name, fn in fields.items():
        base[name] = np.asarray(fn(U, V), float)[None] * np.ones((1,) + U.shape)
    return base, U, V


def test_map_quantities_edge_interior_site_ring_behind_known_answers():
    cfg = config()
    # order 0.9 within 50 um of the border (the border runs along v = +30: distance |v - 30|),
    # 0.2 deeper; divergence 0.5 /h within the 20 um site, -0.1 /h in the ring; density 1 + v/100
    maps, U, V = disc_maps(
        cfg, border_distance=lambda U, V: np.abs(V - 30.0),
        order=lambda U, V: np.where(np.abs(V - 30.0) <= 50.0, 0.9, 0.2),
        divergence=lambda U, V: np.where(np.hypot(U, V) <= 20.0, 0.5, -0.1),
        density_rel=lambda U, V: 1.0 + V / 100.0)
    q = ev.map_quantities(maps, ev.map_axis(cfg), cfg)
    assert q["order_edge"][0] == pytest.approx(0.9)
    assert q["order_interior"][0] == pytest.approx(0.2)
    assert q["divergence_site"][0] == pytest.approx(0.5)
    assert q["divergence_ring"][0] == pytest.approx(-0.1)
    # the half-disc behind (v < 0) of density 1 + v/100: its mean is 1 + mean(v)/100 < 1
    disc = np.hypot(U, V) <= 100.0
    behind = disc & (V < 0)
    assert q["density_behind"][0] == pytest.approx(1.0 + V[behind].mean() / 100.0)
    assert q["density_behind"][0] < 0.7


def test_followers_density_in_the_strip_directly_behind():
    # a column of followers behind the cell (along -e_v), their density 1 - v/100: 1.1 .. 2.0
    v = -np.arange(10.0, 101.0, 10.0)
    xy = np.column_stack([np.zeros_like(v), v])
    rho = 1.0 - v / 100.0
    follower = np.ones(v.size, bool)
    # decoys: followers ahead (v > 0) and beside the strip (|u| > 20), a border cell inside it
    xy = np.vstack([xy, [[0.0, 30.0], [0.0, 60.0], [25.0, -30.0], [-40.0, -50.0], [5.0, -40.0]]])
    rho = np.concatenate([rho, [9.0, 9.0, 9.0, 9.0, 9.0]])
    follower = np.concatenate([follower, [True, True, True, True, False]])
    got = ev.follower_density_behind(xy, rho, follower, (0.0, 0.0), (0.0, 1.0), 40.0, 80.0)
    assert got == pytest.approx(np.mean(1.0 - v[v >= -80] / 100.0))       # 1.45: v = -10 .. -80
    # the same sheet turned by 90 degrees, with the outward direction turned with it
    R = np.array([[0.0, -1.0], [1.0, 0.0]])
    assert ev.follower_density_behind(xy @ R.T, rho, follower, (0.0, 0.0), R @ [0.0, 1.0],
                                      40.0, 80.0) == pytest.approx(got)
    # turned round, the strip holds the two followers that were ahead
    assert ev.follower_density_behind(xy, rho, follower, (0.0, 0.0), (0.0, -1.0), 40.0, 80.0) == 9.0
    # nobody behind: NaN
    assert np.isnan(ev.follower_density_behind(xy, rho, follower, (0.0, 500.0), (0.0, -1.0), 40.0, 80.0))


def test_local_divergence_of_a_source_is_twice_its_rate():
    rng = np.random.default_rng(3)
    site = np.array([50.0, -20.0])
    xy = site + rng.uniform(-60, 60, size=(300, 2))
    k = 0.3
    vel = k * (xy - site) + np.array([2.0, -1.0])       # a source at the site, on a drift
    assert ev.local_divergence(xy, vel, site, 30.0) == pytest.approx(2 * k, rel=1e-9)
    rot = np.column_stack([-(xy - site)[:, 1], (xy - site)[:, 0]])  # a rotation: no divergence
    assert ev.local_divergence(xy, rot, site, 30.0) == pytest.approx(0.0, abs=1e-9)
    # only the cells within the radius count: a sink outside it changes nothing
    far = np.hypot(*(xy - site).T) > 30.0
    vel2 = np.where(far[:, None], -5.0 * (xy - site), vel)
    assert ev.local_divergence(xy, vel2, site, 30.0) == pytest.approx(2 * k, rel=1e-9)
    assert np.isnan(ev.local_divergence(xy[:2], vel[:2], site, 1e3))      # fewer than 3 cells


def radial_edge_run(T=30, n=20):
    """The lattice of ``lattice_run`` (n x n bins of 16 um) moving outward (radially) in its outer
    three rings of bins and rotating rigidly inside: order +1 at the edge, 0 in the interior."""
    run = lattice_run(T=T, n=n)
    xc = np.column_stack([run.x[0], run.y[0]])
    ring = np.max(np.abs(xc), axis=1) > (n / 2 - 3) * G        # within 48 um of the outer row
    t = run.times[:, None]
    w = 0.02                                                   # rad/h
    ang = np.arctan2(xc[:, 1], xc[:, 0])[None, :] + np.where(ring, 0.0, w * t)
    r = np.hypot(xc[:, 0], xc[:, 1])[None, :] * np.where(ring, 1 + 0.02 * t, 1.0)
    run.x, run.y = r * np.cos(ang), r * np.sin(ang)
    return run


def test_order_by_region_of_a_radial_edge_around_a_rotating_interior():
    run = radial_edge_run()
    cfg = config(deep_interior=60.0, edge_width=40.0)
    res = ev.analyse_run(run, cfg)
    reg = res["regions"]
    assert reg["order_edge"] == pytest.approx(1.0, abs=0.02)
    assert reg["order_deep"] == pytest.approx(0.0, abs=0.05)   # binned chords of a rotation
    assert 0.2 < reg["order_sheet"] < 0.8


def test_outward_directions_point_out_of_the_sheet():
    run = lattice_run()
    f = run.frame(5)
    out = ev.outward_directions(f, (0.0, 0.0))
    # border cells: the loop's outward normal; an interior cell: r_hat from the centre
    for x, y, want in ((7.5, 0.5, (1, 0)), (-7.5, 0.5, (-1, 0)), (0.5, 7.5, (0, 1)),
                       (3.5, 0.5, np.array([3.5, 0.5]) / np.hypot(3.5, 0.5))):
        c = cell_at(run, x * G, y * G)
        i = int(np.flatnonzero(f["cols"] == c)[0])
        np.testing.assert_allclose(out[i], want, atol=1e-9)


def with_division(run, m, frame):
    """``run`` with cell column ``m`` dividing after ``frame`` into two daughters 5 um apart."""
    T, N = run.x.shape
    run.ids = np.arange(N + 2)
    run.parent = np.concatenate([run.parent, [m, m]])
    run.birth_time = np.concatenate([run.birth_time, [(frame + 0.5) * SPACING] * 2])
    for name in ("x", "y"):
        a = getattr(run, name)
        new = np.full((T, 2), np.nan)
        new[frame + 1:] = a[frame + 1:, m][:, None] + (np.array([-2.5, 2.5]) if name == "x" else 0.0)
        a = np.concatenate([a, new], axis=1)
        a[frame + 1:, m] = np.nan
        setattr(run, name, a)
    for name in ("border", "leader", "detached"):
        setattr(run, name, np.concatenate([getattr(run, name), np.zeros((T, 2), bool)], axis=1))
    for name in ("H", "density"):
        setattr(run, name, np.concatenate([getattr(run, name), np.full((T, 2), 1 / G**2)], axis=1))
    run.border_rank = np.concatenate([run.border_rank, -np.ones((T, 2), int)], axis=1)
    return run


def test_a_border_sample_reads_the_followers_behind_it_toward_the_inside():
    """In analyse_run, a border cell's follower density is that of the strip along its inward
    normal: on a lattice squeezed toward the centre, denser than the followers at its side."""
    run = lattice_run(T=60)
    c = cell_at(run, 7.5 * G, 0.5 * G)           # a border cell on the right: outward +x
    run.x = run.x * (1 + np.abs(run.x) / 400.0)  # denser toward the centre
    run.leader[30:36, c] = True
    cfg = config()
    s = ev.analyse_run(run, cfg)["samples"]
    on = s[(s["event"] == "onset") & (s["group"] == "event") & (s["lag"] == 0)].iloc[0]
    fd = ev.frame_data(run, 30, cfg)
    f = fd["frame"]
    centre = f["xy"][f["cols"] == c][0]
    inward = ev.follower_density_behind(f["xy"], fd["density_rel"], fd["follower"], centre,
                                        (1.0, 0.0), cfg["behind_width"], cfg["behind_depth"])
    assert on["follower_density_behind"] == pytest.approx(inward)
    near = fd["follower"] & (np.abs(f["xy"][:, 0] - centre[0]) < 40)
    assert inward > np.nanmean(fd["density_rel"][near])


def test_the_grid_free_divergence_around_a_division_in_a_uniform_expansion():
    k = 0.01
    run = lattice_run(T=60, k=k)
    run = with_division(run, cell_at(run, -2.5 * G, 1.5 * G), 20)
    s = ev.analyse_run(run, config())["samples"]
    div = s[(s["event"] == "division")]
    assert set(div["group"]) == {"event", "control", "matched"}
    # x = x_c (1 + k t): v = k x / (1 + k t), a linear field of divergence 2k / (1 + k t)
    ok = div["divergence_cells"].notna()
    t = run.times[div["frame"][ok].to_numpy(int)]
    np.testing.assert_allclose(div["divergence_cells"][ok], 2 * k / (1 + k * t), rtol=1e-9)
    assert div["divergence_cells"].notna().sum() >= 0.8 * len(div)


# --- controls ---------------------------------------------------------------------------------

def test_nearest_matches_on_standardised_distance_and_skips_missing_values():
    rng = np.random.default_rng(0)
    pool = np.array([[0.0, 0.0], [1.0, 100.0], [0.1, 10.0], [np.nan, 1.0], [5.0, 1.0]])
    # scales: sd of each column; the target (0.1, 12) is nearest to row 2, then row 0
    assert ev.nearest([0.1, 12.0], pool, 2, rng).tolist() == [2, 0]
    assert ev.nearest([0.1, 12.0], pool, 10, rng).tolist() == [2, 0, 1, 4]   # NaN row never
    assert ev.nearest([np.nan, 1.0], pool, 2, rng).size == 0


def test_matched_controls_share_the_events_curvature_radius_and_density():
    run, c = run_with_onset(seed_leaders=False)
    T, N = run.x.shape
    # curvature varies along the loop; the future leader sits where H is most negative
    ang = np.arctan2(run.y[0], run.x[0])
    run.H = np.where(run.border, -0.02 * np.cos(ang)[None, :] ** 8, np.nan)
    run.density = np.tile(1 / G**2 * (1 + 0.1 * np.cos(3 * ang)), (T, 1))
    cfg = config(controls_per_event=2)
    base = ev.controls(run, *ev.find_events(run, cfg), cfg)
    on = base[base["event"] == "onset"]
    event = on[on["group"] == "event"].iloc[0]
    matched = on[on["group"] == "matched"]
    random_ = on[on["group"] == "control"]
    assert event["match_frame"] == event["frame"] - 24              # -120 min, 5-min frames
    k = int(event["match_frame"])
    pool = np.flatnonzero(run.border[k])
    pool = pool[pool != c]
    d = np.hypot((run.H[k, pool] - run.H[k, c]) / run.H[k, pool].std(),
                 (np.hypot(run.x[k, pool], run.y[k, pool]) - np.hypot(run.x[k, c], run.y[k, c]))
                 / np.hypot(run.x[k, pool], run.y[k, pool]).std())
    assert sorted(matched["col"]) == sorted(pool[np.argsort(d)[:2]])
    assert (np.abs(matched["match_H"] - event["match_H"]).max()
            < np.abs(random_["match_H"] - event["match_H"]).max() + 1e-12)


def test_each_run_and_the_bootstrap_draw_from_their_own_streams():
    from leadercells.stats import bootstrap_rng

    first = {("boot", s): tuple(bootstrap_rng(0, s).integers(0, 2**32, 4)) for s in ("9.4kPa", "r0")}
    for name in ("r0", "r1", "9.4kPa"):
        for g in ev.CONTROL_GROUPS:
            first[(name, g)] = tuple(ev.control_rng(0, name, g).integers(0, 2**32, 4))
    assert len(set(first.values())) == len(first)
    # a run's controls depend on the run alone, not on which other runs are analysed
    run, _ = run_with_onset()
    other, _ = run_with_onset(name="r1")
    cfg = config()
    alone = ev.analyse_run(run, cfg)["samples"]
    pd.testing.assert_frame_equal(alone, ev.analyse_run(run, cfg)["samples"])
    both = ev.combine([ev.analyse_run(other, cfg), ev.analyse_run(run, cfg)], cfg,
                      lambda n: run if n == "r0" else other)["samples"]
    mine = both[both["run"] == "r0"].drop(columns=["run", "substrate", "seed"]).reset_index(drop=True)
    want = ev.samples_table([{"samples": alone, "name": "r0", "substrate": "sub", "seed": 0}])
    pd.testing.assert_frame_equal(mine, want.drop(columns=["run", "substrate", "seed"]))


def test_event_table_from_per_run_sums_equals_the_pooled_samples():
    run, _ = run_with_onset()
    cfg = config()
    out = ev.combine([ev.analyse_run(run, cfg)], cfg, lambda n: run)
    s, e = out["samples"], out["events"]
    q = "order_100um"
    for ctrl in ("control", "matched"):
        row = e[(e["quantity"] == q) & (e["lag_min"] == 0) & (e["controls"] == ctrl)].iloc[0]
        at = s[(s["event"] == "onset") & (s["lag_min"] == 0)]
        assert row["event_mean"] == pytest.approx(at.loc[at["group"] == "event", q].mean())
        assert row["control_mean"] == pytest.approx(at.loc[at["group"] == ctrl, q].mean())
    # subsets of runs: the table of one run's rows equals the table of that run alone
    pr = out["per_run"]
    assert list(pr.columns) == ev.PER_RUN_COLUMNS
    pd.testing.assert_frame_equal(ev.event_table(pr, 50, 0, runs=["r0"]), ev.event_table(pr, 50, 0))
