"""One home per concern (issue 23, item 2): the random streams, the record frames, the level
format, the dt label, the pooled sd, the observables and the fingerprint each live in one place,
and give the values they gave before they were moved there (hard-checked numbers, computed from
the code before the move: a refactoring moves no number)."""

import math

import numpy as np
import pytest
from conftest import CONFIG

import leadercells as lc
from leadercells.config.levels import format_level
from leadercells.core.frames import record_frames
from leadercells.measure import columns
from leadercells.measure.events.controls import control_rng
from leadercells.model import streams
from leadercells.model.noise import rng_streams
from leadercells.planning.experiments import (
    experiment_runs,
    run_fingerprint,
    run_stream,
    snapshot_times,
)
from leadercells.planning.experiments import record_frames as run_record_frames
from leadercells.planning.fingerprint import fingerprint, section
from leadercells.stats import bootstrap_rng, pooled_sd
from leadercells.studies.numerics import plan as numerics_plan
from leadercells.studies.numerics.plan import dt_label, stat_frames, stat_stream, study_plan
from leadercells.studies.numerics.timestep import (
    setting_stream,
    timestep_fingerprint,
    timestep_plan,
)
from leadercells.studies.robustness.analysis import seed_sets


@pytest.fixture(scope="module")
def config():
    return lc.load_config(CONFIG)


# --- streams -----------------------------------------------------------------------------------


def test_grid_point_streams_are_todays():
    assert run_stream({"Fmax": 2100.0, "Fcable": 800}) == 3981045904
    assert run_stream({"Fcable": 800, "Fmax": 2100.0}) == 3981045904      # order-free
    assert run_stream({"x": True}) == 3552231849
    assert run_stream({"a": 0.5, "b": "z"}, common=True) == 0
    assert run_stream({}) == 0


def test_a_named_experiments_runs_keep_their_streams(config):
    """The sweeps of the shipped config: the stream of each level's runs (before the move)."""
    want = {"fmax_sweep": {"33kPa_Fmax-1600_seed0": 41971514, "33kPa_Fmax-2100_seed0": 360371793,
                           "33kPa_Fmax-2500_seed0": 309558925},
            "fcable_sweep": {"33kPa_Fcable-100_seed0": 3845898625,
                             "33kPa_Fcable-900_seed0": 3945304121}}
    for exp, streams_by_run in want.items():
        runs = {r.name: r for r in experiment_runs(config, exp)}
        for name, stream in streams_by_run.items():
            assert runs[name].stream == stream, name
    assert {r.stream for r in experiment_runs(config, "substrates")} == {0}


def test_the_run_generators_are_todays():
    g = rng_streams(3, "21kPa", 7)
    assert g["seeding"].random(3).tolist() == [0.9963031000959597, 0.5303630409043663,
                                               0.015397074969110691]
    assert g["noise"].random(1).tolist() == [0.7219530949750815]
    assert g["division"].random(1).tolist() == [0.7348127773086883]
    # the same key, the same numbers, from the one home
    again = streams.run_generators(3, "21kPa", 7)
    assert again["seeding"].random(3).tolist()[0] == 0.9963031000959597


def test_analysis_streams_and_named_streams_are_todays(config):
    assert bootstrap_rng(4, "lbl").random(3).tolist() == [0.9885845127985452, 0.9469811949139307,
                                                          0.7218191742304616]
    assert control_rng(4, "21kPa_seed3", "control").random(2).tolist() == [0.3674621770704499,
                                                                          0.9092088533422132]
    assert control_rng(4, "21kPa_seed3", "matched").random(2).tolist() == [0.6100750256983508,
                                                                          0.5040247915858291]
    sets = seed_sets(list(range(30)), 6, 5, 0)
    assert sets[0] == ("disjoint", 0, (0, 1, 2, 3, 4, 5))
    assert sets[-1] == ("resampled", 4, (3, 6, 11, 12, 15, 20))
    assert setting_stream("reference") == 600960334
    assert setting_stream("dt2.5min") == 579515256
    plan = study_plan(config)
    by_name = {s.name: stat_stream(s, plan) for s in plan.statistical}
    assert by_name["exponential_dt1-240"] == 0            # the reference
    assert by_name["exponential_dt1-60"] == 144673258
    assert by_name["heun_dt1-60"] == 342246406


def test_every_spawn_tag_is_distinct_and_named_in_streams():
    tags = [streams.CONTROLS, streams.BOOTSTRAP, streams.SEED_SETS, streams.LEADERS,
            streams.NUMERICS_NOISE]
    assert len(set(tags)) == len(tags)
    assert numerics_plan.NOISE_STREAM == streams.NUMERICS_NOISE
    assert streams.named_stream("x") >= 1        # never the plain runs' stream 0


# --- frames, levels, dt labels ----------------------------------------------------------------


@pytest.mark.parametrize("hours, t, piv, dt, want", [
    (20.0, 16.0, 1 / 6, None, [0.0, 15.833333333333334, 16.0, 20.0]),
    (16.0, 16.0, 1 / 6, None, [0.0, 15.833333333333334, 16.0]),
    (12.0, 8.0, 0.5, None, [0.0, 7.5, 8.0, 12.0]),
    (16.0, 16.0, 1 / 6, 1 / 24, [0.0, 15.833333333333332, 16.0]),
    (16.0, 16.0, 1 / 6, 1 / 60, [0.0, 15.833333333333334, 16.0]),
    (18.0, 16.0, 0.2, 1 / 12, [0.0, 15.833333333333332, 16.0, 18.0]),   # PIV frame on the dt grid
])
def test_record_frames_are_todays(hours, t, piv, dt, want):
    assert record_frames(hours, t, piv, dt) == want


def test_every_caller_takes_the_one_frames_function(config):
    a = config["analysis"]
    assert snapshot_times(config, 24.5) == record_frames(24.5, a["measure_time"], a["piv_interval"])
    run = next(r for r in experiment_runs(config, "fmax_sweep"))
    assert run_record_frames(run, config) == record_frames(run.hours, a["measure_time"],
                                                           a["piv_interval"])
    plan = study_plan(config)
    for s in plan.statistical:
        assert stat_frames(plan, s.dt) == record_frames(plan.stat_hours, plan.measure_time,
                                                        plan.piv_interval, s.dt)


@pytest.mark.parametrize("value, text", [(2100.0, "2100"), (0.5, "0.5"), (True, "true"),
                                         (False, "false"), (3, "3"), ("9.4kPa", "9.4kPa"),
                                         (1e20, "1e+20"), (-2.0, "-2"),
                                         (1 / 3, "0.3333333333333333")])
def test_the_level_format_is_todays(value, text):
    from leadercells.planning import experiments

    assert format_level(value) == text
    assert experiments.format_level is format_level


def test_the_dt_label_is_todays():
    assert [dt_label(d) for d in (1 / 60, 1 / 24, 0.002, 1 / 7.5, 0.05)] == \
        ["1/60", "1/24", "1/500", "0.133333", "1/20"]
    assert dt_label(1 / 60, "-") == "1-60"


# --- pooled sd, observables ---------------------------------------------------------------------


def test_the_pooled_sd_is_the_t_tests():
    a, b = np.array([1.0, 2.0, 3.0]), np.array([2.0, 4.0])       # s^2 = 1 and 2
    assert pooled_sd(a, b) == pytest.approx(math.sqrt((2 * 1 + 1 * 2) / 3))
    rng = np.random.default_rng(5)
    a, b = rng.normal(size=7), rng.normal(size=9)
    assert pooled_sd(a, b) == 1.068167191506004                 # the time-step check's, before
    assert math.isnan(pooled_sd(np.array([1.0]), b))


def test_one_list_of_observables():
    from leadercells.figures.boxplot import DEFAULT_MEASUREMENTS
    from leadercells.planning.schema import load_schema
    from leadercells.studies.search.evaluate import OBSERVABLES

    assert OBSERVABLES == columns.MEASUREMENTS + columns.MORPHOLOGY == columns.OBSERVABLES
    assert DEFAULT_MEASUREMENTS == numerics_plan.MEASUREMENTS == columns.IN_EVERY_RUN
    assert columns.COMPARED == columns.IN_EVERY_RUN + columns.TESTED
    assert set(columns.IN_EVERY_RUN + columns.TESTED) <= set(columns.OBSERVABLES)
    # the schema's list of what a search may read is the same list
    assert tuple(load_schema()["$defs"]["observable"]["enum"]) == columns.OBSERVABLES


# --- fingerprint --------------------------------------------------------------------------------


def test_the_fingerprints_are_todays(config):
    run = next(r for r in experiment_runs(config, "substrates") if r.name == "9.4kPa_seed0")
    fp = run_fingerprint(run, config)
    assert list(fp) == ["model", "substrate", "overrides", "seed", "stream", "hours", "record"]
    assert fp["substrate"] == {"9.4kPa": dict(config["substrates"]["9.4kPa"])}
    assert fp["model"] == dict(config["model"])
    assert (fp["overrides"], fp["seed"], fp["stream"], fp["record"]) == ({}, 0, 0, run.record)
    assert timestep_fingerprint(config, "21kPa") == {
        "model": config["model"], "substrate": config["substrates"]["21kPa"],
        "analysis": config["analysis"], "check": config["numerics"]["timestep"]}
    assert timestep_plan(config) is not None


def test_fingerprint_normalises_as_json():
    assert fingerprint(a=(1, 2), b={"c": 1.5}) == {"a": [1, 2], "b": {"c": 1.5}}
    assert list(fingerprint(z=1, a=2)) == ["z", "a"]                 # the order given
    assert section({"x": {"y": 3}}, "x", "y") == 3
    assert section({"x": None}, "x") == {} and section({}, "x", "y") == {}
