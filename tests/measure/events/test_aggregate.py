"""leadercells.measure.events.aggregate: the average maps, the representative event, the event
table from per-run sums."""

import copy

import numpy as np
import pandas as pd
import pytest
from testkit.events import config, run_with_onset

from leadercells.measure import events as ev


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
