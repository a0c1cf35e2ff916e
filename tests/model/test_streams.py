"""leadercells.model.streams, every stream's one home (issue 23, item 2): the grid points', the
named experiments', the run generators' and the analyses' streams give the values they gave before
the move (hard-checked numbers: a refactoring moves no number); the spawn tags are distinct; one
list of observables. The other homes of issue 23 are tested with their modules: the level format
(tests/config/test_levels.py), the record frames (tests/core/test_frames.py), the dt label
(tests/studies/numerics/test_plan.py), the pooled sd (tests/stats/test_sweeps.py), the
fingerprint (tests/planning/test_fingerprint.py)."""


import numpy as np

from leadercells.measure import columns
from leadercells.measure.events.controls import control_rng
from leadercells.model import streams
from leadercells.model.noise import rng_streams
from leadercells.planning.experiments import (
    experiment_runs,
    run_stream,
)
from leadercells.stats import bootstrap_rng
from leadercells.studies.numerics import plan as numerics_plan
from leadercells.studies.numerics.plan import stat_stream, study_plan
from leadercells.studies.numerics.timestep import (
    setting_stream,
)
from leadercells.studies.robustness.analysis import seed_sets


def test_grid_point_streams_are_todays():
    assert run_stream({"Fmax": 2100.0, "Fcable": 800}) == 3981045904
    assert run_stream({"Fcable": 800, "Fmax": 2100.0}) == 3981045904      # order-free
    assert run_stream({"x": True}) == 3552231849
    assert run_stream({"a": 0.5, "b": "z"}, common=True) == 0
    assert run_stream({}) == 0


def test_a_named_experiments_runs_keep_their_streams(loaded_config):
    """The sweeps of the shipped config: the stream of each level's runs (before the move)."""
    want = {"fmax_sweep": {"33kPa_Fmax-1600_seed0": 41971514, "33kPa_Fmax-2100_seed0": 360371793,
                           "33kPa_Fmax-2500_seed0": 309558925},
            "fcable_sweep": {"33kPa_Fcable-100_seed0": 3845898625,
                             "33kPa_Fcable-900_seed0": 3945304121}}
    for exp, streams_by_run in want.items():
        runs = {r.name: r for r in experiment_runs(loaded_config, exp)}
        for name, stream in streams_by_run.items():
            assert runs[name].stream == stream, name
    assert {r.stream for r in experiment_runs(loaded_config, "substrates")} == {0}


def test_the_run_generators_are_todays():
    g = rng_streams(3, "21kPa", 7)
    assert g["seeding"].random(3).tolist() == [0.9963031000959597, 0.5303630409043663,
                                               0.015397074969110691]
    assert g["noise"].random(1).tolist() == [0.7219530949750815]
    assert g["division"].random(1).tolist() == [0.7348127773086883]
    # the same key, the same numbers, from the one home
    again = streams.run_generators(3, "21kPa", 7)
    assert again["seeding"].random(3).tolist()[0] == 0.9963031000959597


def test_analysis_streams_and_named_streams_are_todays(loaded_config):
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
    plan = study_plan(loaded_config)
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


def test_one_list_of_observables():
    from leadercells.figures.boxplot import DEFAULT_MEASUREMENTS
    from leadercells.planning.schema import load_schema
    from leadercells.studies.search.evaluate import OBSERVABLES

    assert OBSERVABLES == columns.MEASUREMENTS + columns.MORPHOLOGY == columns.OBSERVABLES
    assert DEFAULT_MEASUREMENTS == numerics_plan.STAT_MEASUREMENTS == columns.IN_EVERY_RUN
    assert columns.COMPARED == columns.IN_EVERY_RUN + columns.TESTED
    assert set(columns.IN_EVERY_RUN + columns.TESTED) <= set(columns.OBSERVABLES)
    # the schema's list of what a search may read is the same list
    assert tuple(load_schema()["$defs"]["observable"]["enum"]) == columns.OBSERVABLES


def test_generator_words_continue_the_draws():
    from leadercells.model import streams

    g = np.random.default_rng(11)
    g.random(5)
    g.integers(0, 7, size=3, dtype=np.uint32)           # leaves a cached 32-bit half
    h = streams.generator_from_words(streams.generator_words(g))
    assert np.array_equal(g.integers(0, 2 ** 31, 9, dtype=np.uint32),
                          h.integers(0, 2 ** 31, 9, dtype=np.uint32))
    assert np.array_equal(g.standard_normal(7), h.standard_normal(7))
