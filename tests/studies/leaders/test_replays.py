"""Replay ensembles (issue 30, part 2): replicas from a recorded frame are reproducible alone
(``--replica R``), independent of each other, coupled per cell id (the arms of an intervention
keep their noise after their divisions differ), and scored by the leader study's own onset rule."""

import dataclasses

import numpy as np
import pytest
import xarray as xr

import leadercells as lc
from leadercells.cli import main
from leadercells.core import io
from leadercells.core.command import run_file
from leadercells.core.restart import continue_run
from leadercells.core.step import Caches, StepNoise, step
from leadercells.model.division import divide
from leadercells.studies.leaders import replays

HORIZONS = [15, 30]
MIN_DURATION = 0.25
AT = 2.0
OVER = dict(T0=4.0, checkpoint_interval=0.5)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    path = tmp_path_factory.mktemp("replays") / "run.nc"
    io.write_dataset(run_file(lc.simulate("33kPa", seed=2, hours=3.0, overrides=OVER)), path)
    return path


@pytest.fixture(scope="module")
def frame(run):
    return replays.load_frame(io.read_dataset(run), AT, HORIZONS, MIN_DURATION, 1.0, "r")


@pytest.fixture(scope="module")
def ensemble(frame):
    return replays.replay_frame(frame, 6, HORIZONS, MIN_DURATION, keep=(0, 1, 4))


def test_a_replica_run_alone_gives_the_bytes_of_the_ensembles(run, ensemble, tmp_path):
    hours = replays.replay_hours(HORIZONS, MIN_DURATION, 1 / 12)
    out = tmp_path / "replica4.nc"
    assert main(["simulate", "--from", str(run), "--at", str(AT), "--hours", repr(hours),
                 "--replica", "4", "--out", str(out), "--quiet"]) == 0
    alone, inside = xr.open_dataset(out), ensemble[1]["datasets"][4]
    assert alone.attrs["replica"] == 4 and "--replica 4" in alone.attrs["command"]
    assert sorted(alone.data_vars) == sorted(inside.data_vars)
    for v in inside.variables:
        assert alone[v].values.tobytes() == inside[v].values.tobytes(), v


def test_replicas_are_independent_and_not_the_run_itself(frame, ensemble):
    reps = ensemble[1]["datasets"]
    own = continue_run(frame.checkpoint, frame.params, frame.substrate, frame.seed, frame.stream,
                       0.75, frame.parent, frame.birth, checkpoints=False)
    last = {r: d["x"].isel(time=-1).values for r, d in reps.items()}
    for a, b in [(0, 1), (0, 4), (1, 4)]:
        n = min(last[a].size, last[b].size)
        assert not np.allclose(last[a][:n], last[b][:n], equal_nan=True)
    n = min(last[0].size, own.sizes["cell"])
    assert not np.allclose(last[0][:n], own["x"].isel(time=-1).values[:n], equal_nan=True)
    # the first step's noise of two replicas, cell by cell: uncorrelated
    ids = frame.checkpoint.state.ids
    z = [replays.replica_streams(frame, r).normals(frame.checkpoint.step, ids).ravel()
         for r in (0, 1)]
    assert abs(np.corrcoef(z)[0, 1]) < 4 / np.sqrt(z[0].size)
    # and the replicas' outcomes differ
    table = ensemble[0]
    s = table[f"onsets_{HORIZONS[-1]}min"].to_numpy()
    assert ((s > 0) & (s < 6)).any()


def _without_row(st, row):
    keep = np.arange(st.n) != row
    return dataclasses.replace(st, x=st.x[keep], v=st.v[keep], eta=st.eta[keep],
                               ids=st.ids[keep], parent=st.parent[keep], birth=st.birth[keep],
                               sector_angle=st.sector_angle[keep])


def test_the_noise_is_drawn_per_cell_id_so_arms_stay_coupled(frame):
    """Two arms from the same state, one with a cell removed (every later row shifts) and one
    more division: over several steps every cell of the state at k that both still hold gets the
    same OU increments (eta, local to a cell, stays equal), whatever its row and however many
    cells the arm has."""
    ck, p = frame.checkpoint, frame.params
    twin = divide(_without_row(ck.state, 3), np.array([7]), p, np.random.default_rng(0))
    rs = replays.replica_streams(frame, 2)
    arms = [(ck.state, ck.caches()), (twin, Caches(ck.step, None, None, None, None))]
    for k in range(ck.step, ck.step + 4):
        arms = [step(st, c, p, StepNoise(rs.normals(k, st.ids), rs.division(k, st.ids)))[:2]
                for st, c in arms]
    (a, _), (b, _) = arms
    # the cells of the state at k (ids born later are the arms' own: the same id is another cell)
    old_a, old_b = np.flatnonzero(a.ids < ck.state.next_id), np.flatnonzero(b.ids < ck.state.next_id)
    shared, ia, ib = np.intersect1d(a.ids[old_a], b.ids[old_b], return_indices=True)
    ia, ib = old_a[ia], old_b[ib]
    assert shared.size >= ck.state.n - 20 and not np.array_equal(ia, ib)
    assert np.array_equal(a.eta[ia], b.eta[ib])
    assert not np.array_equal(a.x[ia], b.x[ib])          # the arms differ, their noise does not
    # one generator drawing a block per step (the run's own design) loses the coupling at the
    # step after the cell counts differ
    g, h = np.random.default_rng(5), np.random.default_rng(5)
    g.standard_normal((ck.state.n, 2)), h.standard_normal((ck.state.n + 1, 2))
    assert not np.array_equal(g.standard_normal((ck.state.n, 2)),
                              h.standard_normal((ck.state.n, 2)))


def test_replicas_score_onsets_with_the_studys_rule(frame):
    """The same scoring applied to the run's own continuation gives the study's labels of the
    original run at that frame (the onset rule is reused, not rewritten)."""
    own = continue_run(frame.checkpoint, frame.params, frame.substrate, frame.seed, frame.stream,
                       replays.replay_hours(HORIZONS, MIN_DURATION, 1 / 12), frame.parent,
                       frame.birth, checkpoints=False)
    got = replays.replica_onsets(own, frame.cells, HORIZONS, MIN_DURATION)
    for h in HORIZONS:
        assert np.array_equal(got[h].astype(float), frame.observed[h]), h
    assert any(frame.observed[h].any() for h in HORIZONS)          # something to agree on


def test_p_hat_and_the_table(frame, ensemble):
    table, info = ensemble
    assert replays.p_hat(0, 6) == 0.5 / 7 and replays.p_hat(6, 6) == 6.5 / 7
    assert len(table) == frame.cells.size and info["replicas_per_s"] > 0
    for h in HORIZONS:
        s = table[f"onsets_{h}min"]
        assert ((s >= 0) & (s <= 6)).all()
        assert np.allclose(table[f"p_hat_{h}min"], (s + 0.5) / 7)
    assert (table["onsets_30min"] >= table["onsets_15min"]).all()   # nested horizons
    assert set(table["kind"]) <= {"first", "re-entry"}


def test_re_entries_are_cells_that_led_in_the_hour_before(run, frame):
    """Cells alive the whole hour before: a re-entry iff a leader at one of its 12 frames."""
    ds = io.read_dataset(run)
    lead = ds["leader"].values
    k = frame.index
    born = ds["birth_time"].values[frame.cells]
    whole = born <= frame.time - 1.0
    brute = lead[k - 12:k][:, frame.cells].any(axis=0)
    assert whole.sum() > 10
    assert np.array_equal(frame.recent_leader[whole], brute[whole])
    assert frame.recent_leader.any() and not frame.recent_leader.all()


def _daughter_of_a_target(ds, frame, since):
    """A target cell of ``frame`` born after ``since`` h, and its mother (ids)."""
    birth, parent = ds["birth_time"].values, ds["parent"].values
    young = [c for c in frame.cells if birth[c] > since and parent[c] >= 0]
    assert young, "no target cell born in the window"
    return young[0], int(parent[young[0]])


def test_onsets_follow_the_rule_on_planted_leader_frames(ensemble, frame):
    """On a replica's Dataset with planted leader frames: a one-frame flicker is no onset, a
    stretch of 15 min is one from its first frame on, and a daughter's onset counts for the
    cell it came from (frame 0 is k; frames are 5 min apart)."""
    rep = ensemble[1]["datasets"][0].copy(deep=True)
    lead = np.zeros(rep["leader"].shape, dtype=np.int8)
    a, b, c = (int(i) for i in frame.cells[:3])
    lead[2, a] = 1                                   # a: one frame at 10 min, no onset
    lead[[4, 5, 6], b] = 1                           # b: a 15 min stretch from 20 min
    born = np.flatnonzero(rep["parent"].values == c)
    if born.size:                                    # c: through a daughter, else itself
        alive = np.isfinite(rep["x"].values[:, born[0]])
        first = int(np.flatnonzero(alive)[0])
        lead[first + 1:first + 4, born[0]] = 1
        when = first + 1
    else:
        lead[[1, 2, 3], c] = 1
        when = 1
    rep["leader"] = (rep["leader"].dims, lead)
    got = replays.replica_onsets(rep, np.array([a, b, c]), [15, 20, 30, 60], MIN_DURATION)
    assert got[60][0] == 0                           # the flicker never counts
    assert [got[h][1] for h in (15, 20, 30)] == [0, 1, 1]
    assert all(got[h][2] == (when * 5 <= h) for h in (15, 20, 30, 60))


def test_re_entries_see_frame_k_minus_1_and_the_mother(run):
    """Planted leaders in the parent's record: a target cell led at k - 1 only (a re-entry), a
    target born within the hour whose mother led before the birth (a re-entry), a cell that led
    61 min before k (not one)."""
    ds = io.read_dataset(run)
    base = replays.load_frame(ds, AT, HORIZONS, MIN_DURATION, 1.0, "r")
    k = base.index
    lead = np.zeros(ds["leader"].shape, dtype=np.int8)
    lead[k] = ds["leader"].values[k]                 # the targets stay the same
    born = ds["birth_time"].values
    old = [int(c) for c in base.cells if born[c] <= AT - 1.0 - 1 / 12]
    x, y = old[0], old[1]
    lead[k - 1, x] = 1
    lead[k - 13, y] = 1                              # 65 min before k: outside the hour
    d, mother = _daughter_of_a_target(ds, base, AT - 1.0 + 1 / 12)
    before = int(round(born[d] / (1 / 12))) - 1      # the frame before the daughter's birth
    lead[before, mother] = 1
    ds["leader"] = (ds["leader"].dims, lead)
    f = replays.load_frame(ds, AT, HORIZONS, MIN_DURATION, 1.0, "r")
    recent = dict(zip(f.cells.tolist(), f.recent_leader.tolist()))
    assert recent[x] and recent[d] and not recent[y]
    assert sum(recent.values()) == 2 + (mother in recent and recent[mother])
