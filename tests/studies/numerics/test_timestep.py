"""The time-step check (leadercells.studies.numerics.timestep): its verdicts on hand-built ensembles whose
answer is known, and its config checks."""

import copy

import numpy as np
import pandas as pd
import pytest
from conftest import CONFIG

import leadercells as lc
from leadercells.measure.columns import COMPARED as OBSERVABLES
from leadercells.studies.numerics.timestep import (
    REFERENCE,
    cheapest_passing,
    timestep_plan,
    timestep_verdicts,
)


def config_with(block):
    cfg = copy.deepcopy(lc.load_config(CONFIG))
    cfg.setdefault("numerics", {})["timestep"] = block
    return cfg


BLOCK = {"substrates": ["33kPa"], "seeds": 40, "first_seed": 12000, "candidates": {
    "same": {"dt": "1/24", "border_interval": 2}, "shifted": {"dt": "1/12", "record_interval": "1/12"},
    "few": {"dt": "1/24", "border_interval": 3}}}


def ensemble(setting, n, rng, shift=0.0, wall=1.0):
    rows = {"setting": setting, "substrate": "33kPa", "seed": np.arange(n), "wall_time_s": wall}
    for k, obs in enumerate(OBSERVABLES):
        rows[obs] = rng.normal(10.0 + k, 1.0, n) + (shift if obs == "normalised_area" else 0.0)
    rows["detached_pct"] = 0.0                    # a constant observable, equal in every arm
    return pd.DataFrame(rows)


def test_equal_ensembles_pass_a_shift_of_two_sd_is_rejected_too_few_runs_are_underpowered():
    plan = timestep_plan(config_with(BLOCK))
    rng = np.random.default_rng(3)
    runs = pd.concat([ensemble(REFERENCE, 40, rng, wall=4.0), ensemble("same", 40, rng, wall=1.6),
                      ensemble("shifted", 40, rng, shift=2.0, wall=0.8),
                      ensemble("few", 3, rng, wall=1.2)])
    v = timestep_verdicts(runs, plan)
    verdict = v.groupby("setting")["verdict"].first().to_dict()
    assert verdict == {"same": "pass", "shifted": "rejected", "few": "underpowered"}
    shifted = v[(v["setting"] == "shifted") & (v["observable"] == "normalised_area")].iloc[0]
    assert shifted["rejects"] and shifted["diff_sd"] == pytest.approx(2.0, abs=0.5)
    assert v["alpha_corrected"].iloc[0] == pytest.approx(0.05 / len(OBSERVABLES))
    const = v[v["observable"] == "detached_pct"]
    assert (const["p"] == 1.0).all() and not const["rejects"].any()
    assert v.groupby("setting")["cost_ratio"].first()["same"] == pytest.approx(0.4)
    assert cheapest_passing(v) == "same"


def test_a_constant_observable_that_differs_between_arms_is_rejected():
    plan = timestep_plan(config_with(BLOCK))
    rng = np.random.default_rng(4)
    ref, cand = ensemble(REFERENCE, 40, rng), ensemble("same", 40, rng)
    cand["detached_pct"] = 2.0
    v = timestep_verdicts(pd.concat([ref, cand]), plan)
    assert v[v["setting"] == "same"]["verdict"].iloc[0] == "rejected"


@pytest.mark.parametrize("change,key", [
    ({"seeds": 1}, "numerics.timestep.seeds"),
    ({"substrates": ["1kPa"]}, "numerics.timestep.substrates"),
    ({"candidates": {"reference": {}}}, "numerics.timestep.candidates.reference"),
    ({"candidates": {"odd": {"dt": "1/7"}}}, "numerics.timestep.candidates.odd"),
    ({"candidates": {"bad": {"beta": "strong"}}}, "numerics.timestep.candidates.bad"),
    ({"colour": "red"}, "numerics.timestep.colour"),
])
def test_bad_blocks_are_refused_with_the_key_named(change, key):
    with pytest.raises(lc.ConfigError, match=key.replace(".", r"\.")):
        timestep_plan(config_with({**BLOCK, **change}))


def test_the_shipped_block_plans_independent_streams_per_setting():
    from leadercells.studies.numerics.timestep import setting_stream
    plan = timestep_plan(lc.load_config(CONFIG))
    assert plan is not None and REFERENCE in plan.settings
    assert len({setting_stream(s) for s in plan.settings}) == len(plan.settings)
    assert len(plan.jobs()) == len(plan.settings) * len(plan.substrates) * 3
    assert sum(len(plan.chunk_seeds(c)) for c in range(3)) == len(plan.seeds) == 35
