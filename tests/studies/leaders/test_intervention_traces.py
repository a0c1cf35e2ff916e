"""The follower-order and own-density arms (issue 30, part 3), their time courses and the
spill-over onto untreated cells: each arm changes what it says and nothing else, the sham
still gives exactly 0 (spill-over included), and the changes show in the replicas."""

import numpy as np
import pytest

import leadercells as lc
from leadercells.errors import ConfigError
from leadercells.measure.events.frame import outward_directions
from leadercells.measure.events.runfile import run_arrays
from leadercells.model.density import local_density
from leadercells.studies.leaders import intervention_traces as tr
from leadercells.studies.leaders import interventions as iv
from leadercells.studies.leaders import replays
from leadercells.studies.leaders.study import leader_settings

WIDTH, DEPTH = 40.0, 80.0


@pytest.fixture(scope="module")
def setup():
    ds = lc.simulate("33kPa", seed=2, hours=3.0, overrides={"T0": 4.0})
    frame = replays.load_frame(ds, 2.0, [30], 0.25, 1.0, "r")
    f = run_arrays(ds).frame(frame.index)
    normals = outward_directions(f, f["xy"][~f["detached"]].mean(axis=0))
    normal = {int(i): normals[k] for k, i in enumerate(f["ids"])}
    cell = int(iv.sampled_cells(frame, 3)[1])
    return frame, normal, cell


def _row(st, cell):
    return int(np.flatnonzero(st.ids == cell)[0])


def test_order_followers_turns_the_eta_of_the_attached_cells_within_100_um(setup):
    frame, normal, cell = setup
    ck = frame.checkpoint
    st = ck.state
    row = _row(st, cell)
    new = iv.arm_checkpoint(frame, cell, "order_followers", 3.0, normal[cell], WIDTH, DEPTH).state
    d = np.hypot(*(st.x - st.x[row]).T)
    turned = (d < iv.ORDER_RADIUS) & ~ck.detached
    turned[row] = False
    assert turned.sum() >= 5
    want = 3.0 / np.sqrt(2 * frame.params.tau) * normal[cell]
    assert np.allclose(new.eta[turned], want)
    assert np.array_equal(new.eta[~turned], st.eta[~turned])
    assert np.array_equal(new.x, st.x) and np.array_equal(new.v, st.v)


def test_own_density_scales_the_targets_density_and_leaves_the_far_sheet(setup):
    frame, normal, cell = setup
    st = frame.checkpoint.state
    row = _row(st, cell)
    rho = local_density(st.x, frame.params)[row]
    far = np.hypot(*(st.x - st.x[row]).T) >= 2 * iv.DENSITY_RADIUS
    for dose in (0.7, 1.3):
        new = iv.arm_checkpoint(frame, cell, "own_density", dose, normal[cell], WIDTH, DEPTH).state
        assert np.array_equal(new.x[far], st.x[far]) and np.array_equal(new.x[row], st.x[row])
        ratio = local_density(new.x, frame.params)[row] / rho
        assert (ratio - 1) * (dose - 1) > 0 and abs(ratio - 1) > 0.5 * abs(dose - 1)
    with pytest.raises(ValueError, match="0.45"):
        iv.arm_checkpoint(frame, cell, "own_density", 0.4, normal[cell], WIDTH, DEPTH)
    cfg = {"leaders": {"interventions": {"arms": {"own_density": [0.4]}}}}
    with pytest.raises(ConfigError, match="own_density"):
        leader_settings(cfg)


def test_the_traces_show_the_followers_pushed_out_and_the_density_changed(setup):
    frame, normal, cell = setup
    arms = [("control", 0.0), ("order_followers", 4.0), ("own_density", 0.7)]
    t = tr.intervention_traces(frame, cell, normal[cell], arms, 1, 0.5, WIDTH, DEPTH)
    assert list(t.columns) == tr.TRACE_COLUMNS
    at = t.set_index(["arm", "time"])
    t0, t10 = frame.time, sorted(set(t["time"]))[2]        # the frame and 10 min on
    assert (at.loc[("order_followers", t10), "v_out_followers"]
            > at.loc[("control", t10), "v_out_followers"] + 10.0)
    assert at.loc[("own_density", t0), "rho_ratio"] < 0.9 * at.loc[("control", t0), "rho_ratio"]
    st = frame.checkpoint.state
    assert at.loc[("control", t0), "rho_ratio"] == pytest.approx(
        local_density(st.x, frame.params)[_row(st, cell)] / frame.params.rho0)


def test_the_sham_spills_nothing_and_a_treatment_spills_near_it(setup):
    frame, normal, cell = setup
    sham = tr.spillover(frame, cell, normal[cell], "sham", 0.0, 2, [30], 0.25, WIDTH, DEPTH)
    assert (sham["delta_p"].fillna(0) == 0).all() and (sham["changed"].fillna(0) == 0).all()
    assert sham["n"].sum() == 2 * (frame.cells.size - 1)
    kick = tr.spillover(frame, cell, normal[cell], "order_followers", 6.0, 4, [30], 0.25, WIDTH,
                        DEPTH)
    assert kick["changed"].max() > 0
