"""Tests of leadercells.measure.events on hand-built runs and lineages with known answers."""

import copy

import numpy as np
import pandas as pd
import pytest

from leadercells.measure import events as ev

SPACING = 1 / 12  # h, 5-min frames
G = 16.0


def config(**over):
    analysis = {"piv_interval": 1 / 6, "piv_grid": G, "events": {
        "leader_min_duration": 0.25, "origin_lag": 2.0, "map_radius": 100.0, "map_grid": 10.0,
        "onset_lags_min": [-120, -60, -30, -15, 0], "division_lags_min": [-60, -30, -15, 5],
        "controls_per_event": 3, "onset_control_window": 2.0, "division_control_window": 1.0,
        "edge_width": 50.0, "site_radius": 20.0, "bootstrap": 200, "seed": 0, **over}}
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
    alive, kids = run.alive, ev._children(run.parent)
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
    with pytest.raises(ValueError, match=r"analysis.events.map_radius: expected a number > 0, got -1"):
        config(map_radius=-1)
    with pytest.raises(ValueError, match=r"controls_per_event: expected an integer >= 1"):
        config(controls_per_event=2.5)
    with pytest.raises(ValueError, match=r"onset_lags_min: expected a non-empty list"):
        config(onset_lags_min="0")
    with pytest.raises(ValueError, match=r"missing key\(s\) \['seed'\]"):
        ev.event_config({"piv_interval": 1, "piv_grid": 1,
                         "events": {k: 1 for k in ev.EVENT_KEYS if k != "seed"}})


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
    assert ev._example(results, {}, "onset", mean, lags) == (1, 1)
    results[1]["select"]["onset"][1:3] = np.nan   # its maps empty: the tie 0.0 / 1.0 goes to run 0
    assert ev._example(results, {}, "onset", mean, lags) == (0, 0)
    assert ev._example([result([], [])], {}, "onset", mean, lags) is None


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
