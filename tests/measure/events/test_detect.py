"""leadercells.measure.events.detect: leader onsets (the 15-min rule), origins read through the
mother, tortuosity, divisions and the lineage, on hand-built runs with known answers."""

import numpy as np
import pytest
from testkit.events import SPACING, G, cell_at, config, lattice_run

from leadercells.measure import events as ev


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


def test_tortuosity_known_answers_and_nan_frames():
    xy = np.array([[np.nan, np.nan], [0, 0], [3, 0], [3, 4], [np.nan, np.nan]], float)
    path, net, tort = ev.tortuosity(xy)
    assert (path, net, tort) == pytest.approx((7.0, 5.0, 1.4))
    assert np.isnan(ev.tortuosity(np.array([[0, 0], [1, 0], [0, 0]], float))[2])  # back to start
    assert np.isnan(ev.tortuosity(np.array([[1.0, 2.0]]))[2])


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
