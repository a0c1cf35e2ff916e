"""The calibration study (leadercells.studies.calibration.study) on cheap objectives: the optimiser finds
a known constrained optimum, a study killed midway and resumed ends as one run straight through,
a stored study of another config is refused, a bad block is refused with the key named, and the
best trial becomes a config overlay the default pipeline accepts."""

import copy
import math

import numpy as np
import pandas as pd
import pytest
import yaml
from conftest import CONFIG

from leadercells import ConfigError
from leadercells.config.params import resolve_params
from leadercells.planning.experiments import experiment_runs
from leadercells.planning.validation import validate_experiments
from leadercells.studies.calibration import study as cal
from leadercells.studies.calibration import tables as cal_tables
from leadercells.studies.calibration import trial as cal_trial
from leadercells.studies.calibration import validation as cal_validation


@pytest.fixture
def config():
    cfg = yaml.safe_load(CONFIG.read_text())
    cfg["calibration"].pop("first_seed")       # the tests' seeds start the search range,
    cfg["calibration"]["race"].pop("first_seed")   # the race's right after them
    return cfg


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


def test_trial_result_on_hand_built_tables(config):
    cfg = copy.deepcopy(config)
    cfg["calibration"]["loss"].update(distance_weight=0.5, cap=1.0)
    cfg["calibration"]["objective"] = "front"
    cfg["calibration"]["loss"]["claims"] = ["claim1_top", "claim6_flat"]
    rows = []
    for sub, lead in (("9.4kPa", [1, 2, 3]), ("21kPa", [2.5, 3.5, 4.5]), ("33kPa", [0, 1, 2])):
        for i, v in enumerate(lead):
            rows.append({"substrate": sub, "seed": i, "leader_pct_border": v, "n_fingers": 2,
                         "off_sheet_pct": 0.5, "psi6": 0.03, "facet": 0.02,
                         "normalised_area": 2.0, "status": "ok"})
    subs = pd.DataFrame(rows)
    fcable = pd.DataFrame([{"substrate": "33kPa", "Fcable": lv, "leader_pct_border": v,
                            "status": "ok" if v != 9 else "unstable"}
                           for lv, vs in ((100, [1, 2, 3]), (900, [3, 4, 5])) for v in vs])
    values = {"21kPa": {"Fmax": 3800.0}, "33kPa": {"Fmax": 1900.0}}
    res = cal_trial.trial_result(cfg, {"substrates": subs, "fcable": fcable}, values)
    assert res["margins"]["claim1_top"] == pytest.approx(1.5)      # 21 vs 9.4: 1.5 sd
    assert res["margins"]["claim6_flat"] == pytest.approx(1.0 - 2.0)   # level means 2 and 4, sd 1
    assert res["terms"] == pytest.approx({"claim1_top": 0.0, "claim6_flat": 2.0})
    assert res["distance"] == pytest.approx(math.log(2))
    assert res["loss"] == pytest.approx(2.0 + 0.5 * math.log(2))
    assert res["objective"] == pytest.approx([2.0, math.log(2)])   # objective front
    assert res["feasible"] and res["constraints"]["stable"] == 0
    # objective held: lower bounds at alpha 0.05 (t(0.95, 4) = 2.132, se sqrt(2/3)); 'top' holds
    # by 1.5 - 1.741 < 0? no: it fails; the flat sweep's equivalence fails too
    cfg["calibration"]["objective"] = "held"
    held = cal_trial.trial_result(cfg, {"substrates": subs, "fcable": fcable}, values)
    t = 2.131847 * math.sqrt(2 / 3)
    assert held["margins"]["claim1_top"] == pytest.approx(1.5 - t, abs=1e-5)
    assert held["estimates"]["claim1_top"] == pytest.approx(1.5)
    assert held["margins"]["claim6_flat"] == pytest.approx(1.0 - 2.0 - t, abs=1e-5)
    assert held["held"] == 0
    tie = (1.5 - t) + (-1.0 - t)
    assert held["tie"] == pytest.approx(tie, abs=1e-5)
    assert held["objective"] == pytest.approx([2 + 0.999 * (2 - tie) / (2 * 11)], abs=1e-5)
    subs.loc[0, "status"] = "unstable"
    assert not cal_trial.trial_result(cfg, {"substrates": subs, "fcable": fcable}, values)["feasible"]


def test_trial_tasks_keep_common_random_numbers_and_scene_precedence(config):
    cfg = copy.deepcopy(config)
    cfg["calibration"]["set"] = {"dt": "1/30"}
    cfg["calibration"]["seeds"] = 3
    cfg["calibration"]["scenes"] = {
        "substrates": {"substrate": ["9.4kPa", "21kPa", "33kPa"]},
        "fmax": {"substrate": "33kPa", "grid": {"Fmax": [1600.0, 2500.0]}},
        "fcable": {"substrate": "33kPa", "grid": {"Fcable": [100.0, 900.0]}}}
    values = cal_trial.trial_values(cfg, {d: 0.0 for d in cal_trial.dimension_names(cfg)})
    assert values["21kPa"]["Fmax"] == 1900.0 and values["9.4kPa"]["beta"] == 30.0
    values["33kPa"] = {**values["33kPa"], "Fmax": 1234.0, "Fcable": 555.0}
    tasks = cal_trial.trial_tasks(cfg, values)
    assert len(tasks) == (3 + 2 + 2) * 3
    fmax = [t for t in tasks if t.labels["scene"] == "fmax"]
    assert {t.overrides["Fmax"] for t in fmax} == {1600.0, 2500.0}          # the grid wins
    assert {t.overrides["Fcable"] for t in fmax} == {555.0}                 # calibrated Fcable
    assert all(t.overrides["dt"] == "1/30" for t in tasks)                  # the block's set on top
    assert {t.seed for t in tasks} == {10000, 10001, 10002}
    # a level's stream is a function of the grid point: the same in every trial
    again = cal_trial.trial_tasks(cfg, cal_trial.trial_values(cfg, {d: 0.3 for d in cal_trial.dimension_names(cfg)}))
    assert [t.stream for t in again] == [t.stream for t in tasks]
    assert len({t.stream for t in fmax}) == 2


def test_bad_blocks_are_refused_with_the_key_named(config):
    stage_sum = sum(st["trials"] for st in config["calibration"]["stages"])
    cases = [
        (("loss", "claims", 2), "claim9_top",
         r"calibration\.loss\.claims\[2\]: 'claim9_top' is not a claim part \(known: claim1_top, claim1_similar, .*claim6_flat\)"),
        (("loss", "claims", 0), {"name": "claim1_top"},     # the item's type: the schema's words
         r"calibration\.loss\.claims\.0: expected a string, got \{'name': 'claim1_top'\} \(dict\)"),
        (("loss", "claims", 3), "claim1_top", r"calibration\.loss\.claims: expected a non-empty list, each distinct"),
        (("loss", "claims"), [], r"calibration\.loss\.claims: expected a non-empty list, each distinct, got \[\]"),
        (("loss", "claims"), {"claim1_top": {"kind": "highest"}}, r"calibration\.loss\.claims: expected a non-empty list"),
        (("loss", "claims"), ["claim1_top", "claim6_flat"],
         r"calibration\.loss\.claims\[1\]: claim6_flat reads .*calibration\.scenes has no scene fcable \(scenes: substrates\)"),
        (("scenes", "substrates", "substrate"), ["9.4kPa", "33kPa"],
         r"calibration\.loss\.claims\[0\]: claim1_top compares 21kPa; calibration\.scenes\.substrates does not run 21kPa"),
        (("loss", "cap"), -1, r"calibration\.loss\.cap"),
        (("parameters", "F0"), {"range": [0, 800]}, r"^calibration\.parameters\.F0\.factor: missing \(required: factor\)$"),
        (("parameters", "U3", "per_substrate"), "yes", r"calibration\.parameters\.U3\.per_substrate"),
        (("constraints", "max_psi6"), "low", r"calibration\.constraints\.max_psi6"),
        (("seeds",), 1, r"calibration\.seeds: expected an integer >= 2"),
        (("sampler",), "bogus", r"calibration\.sampler"),
        (("objective",), "front", r"calibration\.objective: the cmaes sampler takes one objective"),
        (("trials",), stage_sum - 1, rf"calibration\.trials: expected the sum of the stages' trials \({stage_sum}\)"),
        (("stages",), [{"name": "a", "parameters": ["F0"], "trials": 80}], r"calibration\.stages\[0\]\.parameters"),
        (("race",), {"keep": [3, 10], "seeds": [12, 24]}, r"calibration\.race: keep must not grow"),
        (("race",), {"keep": [3], "seeds": [20000]}, r"calibration\.race\.seeds: the race's last seed"),
        (("loss", "alpha"), 0.7, r"calibration\.loss\.alpha"),
        (("scenes", "fmax"), {"substrate": "33kPa", "grid": {"Fmax": [1600.0]}}, r"calibration\.scenes\.fmax\.grid\.Fmax"),
        (("set",), {"integrator": "rk4"}, r"calibration \(scene substrates, 9\.4kPa, .*\): integrator"),
    ]
    for path, value, match in cases:
        cfg = copy.deepcopy(config)
        block = cfg["calibration"]
        for k in path[:-1]:
            block = block[k]
        block[path[-1]] = value
        with pytest.raises(ConfigError, match=match):
            cal_validation.validate_calibration(cfg)
    cfg = copy.deepcopy(config)                       # a part whose scene does not sweep its key
    cfg["calibration"]["scenes"]["fcable"] = {"substrate": "33kPa", "grid": {"Fmax": [100.0, 900.0]}}
    cfg["calibration"]["loss"]["claims"].append("claim6_flat")
    n = len(cfg["calibration"]["loss"]["claims"]) - 1
    with pytest.raises(ConfigError, match=rf"calibration\.loss\.claims\[{n}\]: claim6_flat sweeps Fcable, "
                                          r"which is not a grid key of calibration\.scenes\.fcable \(Fmax\)"):
        cal_validation.validate_calibration(cfg)
    cfg = copy.deepcopy(config)
    del cfg["calibration"]["constraints"]["max_facet"]
    with pytest.raises(ConfigError, match=r"calibration\.constraints\.max_facet: missing"):
        cal_validation.validate_calibration(cfg)
    cal_validation.validate_calibration(config)


def test_best_overlay_merges_into_the_default_pipeline(config):
    best = pd.Series({"trial": 7, "loss": 1.0, "claims_loss": 0.5, "distance": 1.0,
                      "best_reason": "x", "x_Fmax@33kPa": 0.1, "Fmax@33kPa": 2100.0,
                      "Fcable@33kPa": 650.0, "Fcable@21kPa": 700.0, "beta@9.4kPa": 33.0,
                      "margin_claim1_top": 0.2})
    overlay = cal_tables.best_overlay(config, best)
    assert overlay["substrates"] == {"33kPa": {"Fmax": 2100.0, "Fcable": 650.0},
                                     "21kPa": {"Fcable": 700.0}, "9.4kPa": {"beta": 33.0}}
    # the sweeps run at the calibrated 33 kPa value of what they hold fixed, as the scenes did
    assert overlay["experiments"] == {"fmax_sweep": {"set": {"Fcable": 650.0}},
                                      "fcable_sweep": {"set": {"Fmax": 2100.0}}}
    text = cal_tables.overlay_text(config, best, overlay)
    assert text.startswith("# The calibrated parameter set")
    merged = copy.deepcopy(config)
    for sub, vals in yaml.safe_load(text)["substrates"].items():
        merged["substrates"][sub].update(vals)
    for exp, blk in overlay["experiments"].items():
        merged["experiments"][exp]["set"].update(blk["set"])
    validate_experiments(merged)
    run = [r for r in experiment_runs(merged, "fmax_sweep") if r.grid["Fmax"] == 2500.0][0]
    p = resolve_params(merged, run.substrate, run.overrides)
    assert (p.Fmax, p.Fcable) == (2500.0, 650.0)
    assert [r.seed for r in experiment_runs(merged, "substrates")][:6] == list(range(6))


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


def test_conflicts_count_the_trials_that_hold_both_claims():
    from leadercells.studies.calibration.conflicts import conflicts

    t = pd.DataFrame({"trial": [0, 1, 2], "state": "COMPLETE", "loss": [3.0, 1.0, 2.0],
                      "margin_claim1_top": [0.5, 0.5, -1], "margin_claim1_similar": [0.1, -0.1, 1],
                      "margin_claim6_flat": [0.2, 0.3, 0.4],
                      "estimate_claim1_top": [1, 1, 1], "estimate_claim1_similar": [1, 1, 1],
                      "estimate_claim6_flat": [1, -1, 1]})
    c = conflicts(t, claims=(1, 6)).set_index("reading")
    assert c.loc["interval", "n_both"] == 1 and c.loc["interval", "best_trial"] == 0  # both parts of 1
    assert c.loc["estimate", "n_both"] == 2 and c.loc["estimate", "best_trial"] == 2  # smaller loss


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
    with pytest.raises(ConfigError, match="calibration.start .*cannot read it"):
        cal_validation.validate_calibration(cfg)


def test_the_run_cache_reruns_only_the_moved_substrate(config, monkeypatch):
    """A trial that moves one substrate's values re-uses the other substrates' rows (a run is a
    function of its task), and scores exactly as without the cache."""
    cfg = copy.deepcopy(config)
    cfg["calibration"].update(seeds=2, scenes={"substrates": {"substrate": ["9.4kPa", "21kPa", "33kPa"]}})
    ran = []

    def fake_run_tasks(config, tasks, processes=1, pool=None):
        ran.extend(tasks)
        rows = []
        for t in tasks:
            rng = np.random.default_rng([t.seed, int(t.overrides["Fmax"]), int(t.overrides["T0"] * 10)])
            rows.append({**t.labels, "substrate": t.substrate, "seed": t.seed, "status": "ok",
                         "wall_s": 1.0, "n_fingers": 2.0, "off_sheet_pct": 0.5, "psi6": 0.02,
                         "facet": 0.02, "normalised_area": 2.0 + rng.normal(0, 0.1),
                         **{c: rng.normal() for c in ("leader_pct_border", "radial_velocity",
                                                       "piv_velocity", "n_cells")}})
        return rows

    monkeypatch.setattr(cal_trial, "run_tasks", fake_run_tasks)
    x0 = {d: 0.0 for d in cal_trial.dimension_names(cfg)}
    x1 = {**x0, "Fmax@21kPa": 0.3}
    cache: dict = {}
    first = cal_trial.evaluate_trial(cfg, x0, cache=cache)
    assert first["n_simulated"] == first["n_runs"] == 6 and len(ran) == 6
    moved = cal_trial.evaluate_trial(cfg, x1, cache=cache)
    assert moved["n_runs"] == 6 and moved["n_simulated"] == 2 and len(ran) == 8
    assert {t.substrate for t in ran[6:]} == {"21kPa"}
    plain = cal_trial.evaluate_trial(cfg, x1)
    for key in ("loss", "held", "tie", "feasible", "margins", "estimates", "constraints"):
        assert moved[key] == plain[key], key
    assert moved["wall_s"] == 2.0 and plain["wall_s"] == 6.0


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
