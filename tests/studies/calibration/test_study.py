"""The calibration study (leadercells.studies.calibration.study) on cheap objectives: the optimiser finds
a known constrained optimum, a study killed midway and resumed ends as one run straight through,
a stored study of another config is refused, the shipped calibrated overlay is a valid config
(the trial, the block's checks and the best overlay: test_trial.py, test_validation.py,
test_tables.py)."""

import copy
import math

import numpy as np
import pandas as pd
import pytest
import yaml
from conftest import CONFIG

from leadercells import ConfigError
from leadercells.config.params import resolve_params
from leadercells.studies.calibration import study as cal
from leadercells.studies.calibration import tables as cal_tables
from leadercells.studies.calibration import trial as cal_trial
from leadercells.studies.calibration import validation as cal_validation


def cheap(config, tmp_path, trials, **extra):
    """The shipped config with a 2-dimension calibration stored under tmp_path."""
    cfg = copy.deepcopy(config)
    for key in ("stages", "race", "start"):
        cfg["calibration"].pop(key, None)
    cfg["calibration"].update(**{"trials": trials, "storage": str(tmp_path / "study.journal"),
                                 "objective": "weighted", "sampler": "tpe", "startup_trials": 8,
                                 **extra})
    cfg["calibration"]["parameters"] = {"Fmax": {"factor": [0.5, 2.0]},
                                        "U3": {"factor": [0.5, 2.0]}}
    return cfg


def flat(config, x):
    """Every point scores the same: the sampler alone decides where trials go."""
    return {"objective": [1.0], "constraints": {"c": -1.0}, "margins": {}, "terms": {},
            "loss": 1.0, "claims_loss": 1.0, "distance": 0.0, "feasible": True}


def bowl(config, x):
    """(a - 0.5)^2 + (b - 0.5)^2 subject to a + b <= 0.4: optimum a = b = 0.2, value 0.18."""
    a, b = x["Fmax"], x["U3"]
    value = (a - 0.5) ** 2 + (b - 0.5) ** 2
    cons = {"sum": a + b - 0.4}
    return {"objective": [value], "constraints": cons, "margins": {"m": -value},
            "terms": {"m": value}, "loss": value, "claims_loss": value, "distance": math.hypot(a, b),
            "feasible": cons["sum"] <= 0}


def complete(cfg) -> pd.DataFrame:
    t = cal_tables.trials_table(cal.open_study(cfg))
    return t[t["state"] == "COMPLETE"].reset_index(drop=True)


def test_tpe_finds_the_optimum_of_a_constrained_bowl(config, tmp_path):
    cfg = cheap(config, tmp_path, trials=60)
    assert cal.run_worker(cfg, evaluate=bowl) == 60
    t = complete(cfg)
    assert len(t) == 60
    assert t.loc[0, "x_Fmax"] == 0.0 and t.loc[0, "x_U3"] == 0.0        # trial 0 is Table 2
    best = cal_tables.best_trial(t)
    assert best["feasible"]
    assert best["x_Fmax"] + best["x_U3"] <= 0.4
    assert best["loss"] == pytest.approx(0.18, abs=0.02)
    assert best["x_Fmax"] == pytest.approx(0.2, abs=0.1) and best["x_U3"] == pytest.approx(0.2, abs=0.1)
    # the unconstrained optimum (0.5, 0.5) is better but infeasible: the constraint was honoured
    assert not (t["feasible"].astype(bool) & (t["loss"] < 0.18 - 1e-9)).any()


class Killed(Exception):
    pass


@pytest.mark.parametrize("sampler", ["tpe", "nsga2"])
def test_killed_and_resumed_ends_as_straight_through(config, tmp_path, sampler):
    straight = cheap(config, tmp_path / "a", trials=12, sampler=sampler, population=4)
    cal.run_worker(straight, evaluate=bowl)

    resumed = cheap(config, tmp_path / "b", trials=12, sampler=sampler, population=4)
    calls = []

    def dies_at_the_seventh(cfg, x):
        calls.append(x)
        if len(calls) == 7:
            raise Killed()                      # the trial is left RUNNING, as by a kill
        return bowl(cfg, x)

    with pytest.raises(Killed):
        cal.run_worker(resumed, evaluate=dies_at_the_seventh)
    states = cal_tables.trials_table(cal.open_study(resumed))["state"].tolist()
    assert states == ["COMPLETE"] * 6 + ["RUNNING"]
    assert cal.run_worker(resumed, evaluate=bowl) == 6       # the killed trial, then five more
    a, b = complete(straight), complete(resumed)
    cols = ["x_Fmax", "x_U3", "loss", "feasible"]
    pd.testing.assert_frame_equal(a[cols], b[cols], check_dtype=False)
    assert cal_tables.trials_table(cal.open_study(resumed))["state"].tolist() == ["COMPLETE"] * 12  # re-run, not failed
    assert cal_tables.best_trial(a)["loss"] == cal_tables.best_trial(b)["loss"]


def test_a_trial_running_on_another_worker_is_left_alone(config, tmp_path):
    cfg = cheap(config, tmp_path, trials=3)
    study = cal.open_study(cfg)
    other = study.ask(cal._distributions(cfg))
    other.set_user_attr("worker", 1)
    assert cal.run_worker(cfg, worker=0, evaluate=bowl) == 2      # 2 + the one worker 1 runs
    states = cal_tables.trials_table(cal.open_study(cfg)).set_index("trial")["state"]
    assert states[other.number] == "RUNNING"


def test_a_stored_study_of_another_config_is_refused(config, tmp_path):
    cfg = cheap(config, tmp_path, trials=2)
    cal.run_worker(cfg, evaluate=bowl)
    more = copy.deepcopy(cfg)
    more["calibration"]["trials"] = 4                  # run keys keep the study
    assert cal.run_worker(more, evaluate=bowl) == 2
    other = copy.deepcopy(cfg)
    other["calibration"]["loss"]["cap"] = 2.0
    with pytest.raises(ConfigError, match=r"calibration\.storage: .* calibration differ \(calibration\.loss\)"):
        cal.run_worker(other, evaluate=bowl)


def test_the_shipped_calibrated_overlay_is_a_valid_config_of_calibrated_values():
    """config/calibrated.yaml merged into the config (as --configfile does) passes every check the
    workflow makes at start, moves only what the study calibrates, within the study's ranges,
    and leaves the verdict seeds alone."""
    import jsonschema
    from testkit.workflow import merge_config as _merge

    from leadercells.planning.seeds import validate_seed_ranges
    from leadercells.planning.validation import validate_experiments as validate_all

    base = yaml.safe_load(CONFIG.read_text())
    overlay = yaml.safe_load((CONFIG.parent / "calibrated.yaml").read_text())
    merged = _merge(base, overlay)
    schema = yaml.safe_load((CONFIG.parents[1] / "workflow" / "schemas" / "config.schema.yaml").read_text())
    jsonschema.Draft202012Validator(schema).validate(merged)
    validate_seed_ranges(merged)
    validate_all(merged)
    ranges = base["calibration"]["parameters"]
    for sub, values in overlay["substrates"].items():
        assert set(values) == set(ranges), sub
        for key, v in values.items():
            lo, hi = ranges[key]["factor"]
            ratio = v / base["substrates"][sub][key]
            assert lo - 1e-9 <= ratio <= hi + 1e-9, (sub, key, ratio)
    assert merged["experiments"]["fmax_sweep"]["set"]["Fcable"] == overlay["substrates"]["33kPa"]["Fcable"]
    assert merged["experiments"]["fcable_sweep"]["set"]["Fmax"] == overlay["substrates"]["33kPa"]["Fmax"]
    for name in ("substrates", "fmax_sweep", "fcable_sweep"):
        assert merged["experiments"][name]["seeds"] == base["experiments"][name]["seeds"]


def test_cma_es_steps_from_table2_in_ln_units(config, tmp_path):
    """CMA-ES's first generation spreads each ln factor by about cma_sigma (optuna scales every
    dimension to [0, 1]: the sampler divides by the widest ln range), around x0 = Table 2."""
    cfg = copy.deepcopy(config)
    cfg["calibration"].pop("race")
    cfg["calibration"].pop("start", None)                  # from Table 2, not the shipped start
    cfg["calibration"].update(storage=str(tmp_path / "study.journal"), trials=9, sampler="cmaes",
                              stages=[{"name": "border", "parameters": ["Fmax", "Fcable"], "trials": 9}])

    cal.run_worker(cfg, evaluate=flat)
    t = cal_tables.trials_table(cal.stage_studies(cfg))
    assert t.loc[0, "table2"] and (t.filter(like="x_").iloc[0] == 0).all()
    gen = t.iloc[1:9]                                          # the first generation (popsize 9)
    fcable = gen[[c for c in gen if c.startswith("x_Fcable@")]].to_numpy()
    rms = float(np.sqrt(np.mean(fcable ** 2)))
    assert 0.12 < rms < 0.45, rms                              # about ln 1.3 = 0.26, not 0.26 x 3.5
    assert (gen[[c for c in gen if c.startswith("x_U1@")]] == 0).all().all()   # held at Table 2


def test_staged_cma_es_killed_midway_resumes_with_the_same_trials(config, tmp_path):
    """Two stages (U3, then both): killed in the second stage's first generation, resumed, the
    same trials as straight through; stage 2 starts at stage 1's best."""
    def staged(where):
        cfg = cheap(config, where, trials=14, sampler="cmaes")
        cfg["calibration"]["stages"] = [{"name": "one", "parameters": ["U3"], "trials": 6},
                                        {"name": "all", "parameters": "all", "trials": 8}]
        return cfg

    straight = staged(tmp_path / "a")
    cal.run_worker(straight, evaluate=bowl)
    resumed = staged(tmp_path / "b")
    calls = []

    def dies_at_the_ninth(cfg, x):
        calls.append(x)
        if len(calls) == 9:
            raise Killed()
        return bowl(cfg, x)

    with pytest.raises(Killed):
        cal.run_worker(resumed, evaluate=dies_at_the_ninth)
    assert cal.run_worker(resumed, evaluate=bowl) == 6
    a = cal_tables.trials_table(cal.stage_studies(straight))
    b = cal_tables.trials_table(cal.stage_studies(resumed))
    a, b = (t[t["state"] == "COMPLETE"].reset_index(drop=True) for t in (a, b))
    cols = ["stage", "x_Fmax", "x_U3", "loss"]
    pd.testing.assert_frame_equal(a[cols], b[cols], check_dtype=False)
    one = a[a["stage"] == "calibration.one"]
    assert (one["x_Fmax"] == 0).all()                           # stage one holds Fmax at Table 2
    best_one = one.sort_values(["loss", "trial"]).iloc[0]
    first_all = a[a["stage"] == "calibration.all"]
    # CMA-ES of stage 'all' is centred on stage one's best: its samples spread around it
    assert abs(first_all["x_U3"].mean() - best_one["x_U3"]) < 0.5


def test_a_start_overlay_starts_the_first_stage_after_table2(config, tmp_path):
    """calibration.start: Table 2 runs first (the race's reference), the overlay's values second
    (x = ln(value / Table 2)), and CMA-ES's first generation spreads around the start, not Table 2;
    a value outside its range, or a file that does not read, is refused naming calibration.start."""
    cfg = copy.deepcopy(config)
    cfg["calibration"].pop("race")
    fmax21 = resolve_params(cfg, "21kPa").Fmax
    start = tmp_path / "start.yaml"
    start.write_text(yaml.safe_dump({"substrates": {"21kPa": {"Fmax": 2.0 * fmax21}}}))
    cfg["calibration"].update(storage=str(tmp_path / "study.journal"), trials=9, sampler="cmaes",
                              start=str(start),
                              stages=[{"name": "border", "parameters": ["Fmax", "Fcable"], "trials": 9}])
    x0 = cal_trial.start_point(cfg)
    assert x0["Fmax@21kPa"] == pytest.approx(math.log(2.0))
    assert all(v == 0 for k, v in x0.items() if k != "Fmax@21kPa")

    cal.run_worker(cfg, evaluate=flat)
    t = cal_tables.trials_table(cal.stage_studies(cfg))
    assert t.loc[0, "table2"] and (t.filter(like="x_").iloc[0] == 0).all()
    assert t.loc[1, "start"] and t.loc[1, "x_Fmax@21kPa"] == pytest.approx(math.log(2.0))
    gen = t.iloc[2:9]["x_Fmax@21kPa"]
    assert abs(gen.mean() - math.log(2.0)) < 0.3 and (gen != 0).all()

    # a first stage of another substrate: its Table 2 trial is Table 2 on every substrate, its
    # other trials hold 21 kPa at the start
    cfg["calibration"].update(storage=str(tmp_path / "other.journal"), stages=[
        {"name": "s33", "parameters": ["Fmax"], "substrates": ["33kPa"], "trials": 9}])
    cal.run_worker(cfg, evaluate=flat)
    t = cal_tables.trials_table(cal.stage_studies(cfg))
    assert t.loc[0, "table2"] and (t.filter(like="x_").iloc[0] == 0).all()
    assert np.allclose(t.loc[1:, "x_Fmax@21kPa"], math.log(2.0))
    assert (t.loc[2:, "x_Fmax@33kPa"] != 0).all()

    start.write_text(yaml.safe_dump({"substrates": {"21kPa": {"Fmax": 10.0 * fmax21}}}))
    with pytest.raises(ConfigError, match=r"calibration.start .*21kPa.Fmax .* outside "
                                          r"calibration.parameters.Fmax.factor"):
        cal_validation.validate_calibration(cfg)
    cfg["calibration"]["start"] = str(tmp_path / "missing.yaml")
    with pytest.raises(ConfigError, match=r"calibration.start: cannot read .*missing\.yaml: No such file"):
        cal_validation.validate_calibration(cfg)


def test_a_stage_of_one_substrate_searches_its_dimensions_only(config):
    cfg = copy.deepcopy(config)
    cfg["calibration"]["stages"] = [{"name": "s21", "parameters": "all", "substrates": ["21kPa"],
                                     "trials": cfg["calibration"]["trials"]}]
    cal_validation.validate_calibration(cfg)
    (stage,) = cal.stage_plan(cfg)
    assert stage["dims"] and all(d.endswith("@21kPa") for d in stage["dims"])
    assert len(stage["dims"]) == len(cfg["calibration"]["parameters"])
    cfg["calibration"]["stages"][0]["substrates"] = ["50kPa"]
    with pytest.raises(ConfigError, match=r"calibration\.stages\[0\]\.substrates"):
        cal_validation.validate_calibration(cfg)
