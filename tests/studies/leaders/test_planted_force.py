"""A planted force (in this test only): an extra outward force on the target and its contacts,
run through the intervention study as one more arm; the study must detect it (interval above 0)
at least at the smallest effect it states (`interventions.effect_table`'s ``mde``), and the
planted arm at force 0 must give exactly the control."""

import numpy as np
import pandas as pd
import pytest

import leadercells as lc
import leadercells.core.step as step_mod
import leadercells.model.forces as forces_mod
from leadercells.measure.events.frame import outward_directions
from leadercells.measure.events.runfile import run_arrays
from leadercells.studies.leaders import interventions as iv
from leadercells.studies.leaders import replays

HORIZONS = [60]
CONTACT = 25.0        # um: the force acts on every cell within this of the target (its contacts)
FORCE = 5000.0        # um/h^2 along the target's outward normal at the frame (Fmax is 1900)


@pytest.fixture(scope="module")
def planted():
    ds = lc.simulate("33kPa", seed=2, hours=3.5, overrides={"T0": 4.0})
    frame = replays.load_frame(ds, 2.0, HORIZONS, 0.25, 1.0, "r")
    f = run_arrays(ds).frame(frame.index)
    normals = outward_directions(f, f["xy"][~f["detached"]].mean(axis=0))
    return frame, {int(i): normals[k] for k, i in enumerate(f["ids"])}


def _study(frame, normal, force, cells, replicas, monkeypatch):
    hold = {"on": False, "cell": -1, "rows": np.array([], int), "n": np.zeros(2)}
    step0, total0, arm0 = step_mod.step, forces_mod.total_force, iv.arm_checkpoint

    def step(state, caches, params, noise, *a, **k):
        r = np.flatnonzero(state.ids == hold["cell"])
        hold["rows"] = (np.flatnonzero(np.hypot(*(state.x - state.x[r[0]]).T) < CONTACT)
                        if r.size else np.array([], int))
        return step0(state, caches, params, noise, *a, **k)

    def total_force(x, *a):
        c, R = total0(x, *a)
        if hold["on"] and hold["rows"].size:
            R = R.copy()
            R[hold["rows"]] += force * hold["n"]
        return c, R

    def arm_checkpoint(frame, cell, arm, dose, n, width, depth):
        hold.update(on=arm == "planted", cell=cell, n=np.asarray(n, float))
        return arm0(frame, cell, "control" if arm == "planted" else arm, dose, n, width, depth)

    monkeypatch.setattr(step_mod, "step", step)
    monkeypatch.setattr(forces_mod, "total_force", total_force)
    monkeypatch.setattr(iv, "arm_checkpoint", arm_checkpoint)
    parts = [iv.intervention_outcomes(frame, int(c), normal[int(c)],
                                      [("control", 0.0), ("planted", force)], replicas, HORIZONS,
                                      0.25, 40.0, 80.0).assign(substrate="33kPa")
             for c in iv.sampled_cells(frame, cells)]
    t = pd.concat(parts, ignore_index=True)
    t["run"] = t["run"] + ":" + t["cell"].astype(str)    # one run here: resample the cells
    return iv.effect_table(t, HORIZONS, 400, 0.95, 0).iloc[0]


def test_the_study_detects_a_planted_outward_force_at_its_stated_minimal_effect(planted,
                                                                               monkeypatch):
    frame, normal = planted
    e = _study(frame, normal, FORCE, 24, 6, monkeypatch)
    assert e["n_cells"] == 24 and e["replicas"] == 6
    assert 0 < e["mde"] < 0.3
    assert e["low"] > 0 and e["delta_p"] >= e["mde"]


def test_a_planted_force_of_zero_is_exactly_the_control(planted, monkeypatch):
    frame, normal = planted
    e = _study(frame, normal, 0.0, 4, 3, monkeypatch)
    assert (e["delta_p"], e["low"], e["high"], e["mde"]) == (0, 0, 0, 0)
