"""The Morris screen (leadercells.studies.sensitivity): it ranks the parameters of cheap analytic
functions correctly, the design -> chunks -> indices wiring is exact, and a bad block is refused
with the key named."""

import copy
import math

import numpy as np
import pandas as pd
import pytest
import yaml
from conftest import CONFIG

from leadercells import ConfigError
from leadercells.studies import sensitivity
from leadercells.studies.search import evaluate
from leadercells.studies.search.space import dimensions


@pytest.fixture
def config():
    return yaml.safe_load(CONFIG.read_text())


def _design(names, bounds, r=20, seed=3):
    from SALib.sample import morris

    return morris.sample({"num_vars": len(names), "names": names, "bounds": bounds}, N=r,
                         num_levels=4, seed=seed)


def test_morris_ranks_a_linear_function_by_its_coefficients_times_range():
    names = ["a", "b", "c", "d"]
    bounds = [[0, 1], [0, 2], [0, 10], [0, 1]]
    X = _design(names, bounds)
    Y = 5 * X[:, 0] + 1 * X[:, 1] + 0.3 * X[:, 2] + 0 * X[:, 3]
    t = sensitivity.morris_indices(names, bounds, X, Y, bootstrap=100).set_index("parameter")
    # mu_star is the change across the whole range: 5, 2, 3, 0
    assert t["mu_star"].to_dict() == pytest.approx({"a": 5.0, "b": 2.0, "c": 3.0, "d": 0.0})
    assert list(t["mu_star"].sort_values(ascending=False).index) == ["a", "c", "b", "d"]
    assert t["sigma"].max() == pytest.approx(0.0, abs=1e-12)       # linear: no spread


def test_morris_sees_nonlinearity_and_interaction_in_sigma():
    # Sobol's g-like test: x0 strong and linear, x1 only through x1 * x2, x3 inert
    names = ["x0", "x1", "x2", "x3"]
    bounds = [[0, 1]] * 4
    X = _design(names, bounds, r=30)
    Y = 4 * X[:, 0] + 3 * X[:, 1] * X[:, 2]
    t = sensitivity.morris_indices(names, bounds, X, Y, bootstrap=200).set_index("parameter")
    assert t.loc["x0", "mu_star"] > t.loc["x1", "mu_star"] > t.loc["x3", "mu_star"]
    assert t.loc["x3", "mu_star"] == pytest.approx(0.0, abs=1e-12)
    assert t.loc["x1", "sigma"] > 0.3 and t.loc["x0", "sigma"] == pytest.approx(0.0, abs=1e-12)
    assert (t["mu_star_low"] <= t["mu_star"]).all() and (t["mu_star"] <= t["mu_star_high"]).all()


def test_a_trajectory_with_a_missing_value_is_left_out():
    names, bounds = ["a", "b"], [[0, 1], [0, 1]]
    X = _design(names, bounds, r=6)
    Y = 2 * X[:, 0] + X[:, 1]
    Y[4] = np.nan                                        # trajectory 1 (rows 3-5)
    t = sensitivity.morris_indices(names, bounds, X, Y, bootstrap=50).set_index("parameter")
    assert (t["n_trajectories"] == 5).all()
    assert t.loc["a", "mu_star"] == pytest.approx(2.0)


def tiny(config, r=4):
    config["sensitivity"].update(trajectories=r, substrates=["21kPa", "33kPa"], seeds=2,
                                 bootstrap=50)
    config["sensitivity"]["ranges"] = {"Fmax": {"factor": [0.5, 2.0]}, "F0": {"range": [0.0, 800.0]},
                                       "kappa": {"factor": [0.5, 2.0]}}
    return config


def test_design_tasks_chunks_and_indices_on_a_mocked_run(config, monkeypatch):
    """The screen's plumbing with the simulation replaced by an analytic function of the run's
    overrides: leaders = 10 ln(Fmax / Table 2) + 0.01 F0 (+ 1 on 33 kPa), kappa inert."""
    cfg = tiny(config)
    sensitivity.validate_sensitivity(cfg)
    table2 = {s: cfg["substrates"][s]["Fmax"] for s in ("21kPa", "33kPa")}

    def fake(config, task):
        o = task.overrides
        y = 10 * math.log(o["Fmax"] / table2[task.substrate]) + 0.01 * o["F0"] + (task.substrate == "33kPa")
        return {**task.labels, "substrate": task.substrate, "seed": task.seed, "status": "ok",
                "leader_pct_border": y + 1e-3 * (task.seed - 10000), "wall_s": 0.0}

    monkeypatch.setattr(evaluate, "run_task", fake)
    design = sensitivity.design_table(cfg)
    assert len(design) == 4 * 4 and set(design["trajectory"]) == {0, 1, 2, 3}
    tasks = sensitivity.tasks(cfg, design)
    assert len(tasks) == 16 * 2 * 2 and {t.seed for t in tasks} == {10000, 10001}
    parts = [sensitivity.run_chunk(cfg, design, i, 3) for i in range(3)]
    runs = pd.concat(parts, ignore_index=True)
    assert len(runs) == len(tasks) and not runs.duplicated(["point", "substrate", "seed"]).any()
    cfg["sensitivity"]["observables"] = ["leader_pct_border"]
    t = sensitivity.indices(cfg, design, runs).set_index(["substrate", "parameter"])
    for sub in ("21kPa", "33kPa"):
        assert t.loc[(sub, "Fmax"), "mu_star"] == pytest.approx(10 * math.log(4))   # ln 2 - ln 0.5
        assert t.loc[(sub, "F0"), "mu_star"] == pytest.approx(8.0)
        assert t.loc[(sub, "kappa"), "mu_star"] == pytest.approx(0.0, abs=1e-9)
    assert (t["n_runs"] == 4 * 4 * 2).all()


def test_bad_blocks_are_refused_with_the_key_named(config):
    for path, value, match in [
        (("ranges", "Fmax"), {"factor": [2.0, 0.5]}, r"sensitivity\.ranges\.Fmax\.factor: expected low < high"),
        (("ranges", "Fmax"), {"factor": [0.0, 2.0]}, r"^sensitivity\.ranges\.Fmax\.factor\.0: expected a number > 0, got 0\.0 \(float\)$"),
        (("ranges", "neighbours"), {"factor": [0.5, 2]}, r"sensitivity\.ranges\.neighbours: not a numeric"),
        (("ranges", "Fmax"), {"factor": [0.5, 2], "range": [0, 1]}, r"sensitivity\.ranges\.Fmax: expected exactly one"),
        (("ranges", "Fmax"), {"factor": [0.5, 2], "per_substrate": True}, r"sensitivity\.ranges\.Fmax\.per_substrate: unknown key"),
        (("observables",), ["leaders"], r"sensitivity\.observables"),
        (("levels",), 3, r"^sensitivity\.levels: expected an integer >= 2, a multiple of 2, got 3 \(int\)$"),
        (("hours",), 1.0, r"sensitivity\.hours"),
        (("set",), {"dt": "5/96", "record_interval": "5/96"}, r"sensitivity\.hours: 16.0 h is not a whole multiple of dt"),
        (("set",), {"beta": "fast"}, r"sensitivity\.set \(9\.4kPa\): beta"),
        (("trajectorys",), 3, r"sensitivity\.trajectorys: unknown key"),
    ]:
        cfg = copy.deepcopy(config)
        block = cfg["sensitivity"]
        for k in path[:-1]:
            block = block[k]
        block[path[-1]] = value
        with pytest.raises(ConfigError, match=match):
            sensitivity.validate_sensitivity(cfg)
    cfg = copy.deepcopy(config)
    cfg["sensitivity"]["ranges"]["alpha"] = {"factor": [0.5, 2.0]}
    cfg["sensitivity"]["ranges"]["A0"] = {"range": [-5.0, 1.0]}   # A0 must be > 0
    with pytest.raises(ConfigError, match=r"sensitivity\.ranges \(9\.4kPa, every range at its low end\): A0"):
        sensitivity.validate_sensitivity(cfg)


def test_shipped_screen_plan(config):
    sensitivity.validate_sensitivity(config)
    dims = dimensions(config["sensitivity"]["ranges"], config["sensitivity"]["substrates"], "s")
    assert [d.parameter for d in dims] == ["Fmax", "Fcable", "F0", "U1", "U3", "A3", "U0", "beta",
                                           "sigma0", "sigma1", "T0", "alpha", "kappa", "Hmax"]
    design = sensitivity.design_table(config)
    assert len(sensitivity.tasks(config, design)) == 16 * 15 * 3 * 1
