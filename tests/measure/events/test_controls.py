"""leadercells.measure.events.controls: the random and the matched controls, their own streams."""

import numpy as np
import pandas as pd
from testkit.events import G, cell_at, config, run_with_onset

from leadercells.measure import events as ev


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
