"""leadercells.studies.robustness.study: the study's experiments derived from the default blocks,
its seeds held out and checked, its config block refused by key, the overlay study."""

import copy

import pytest
import yaml
from testkit import CONFIG

from leadercells import ConfigError
from leadercells.planning.experiments import experiment_runs, stats_block
from leadercells.planning.seeds import study_seeds, validate_seed_ranges
from leadercells.studies.robustness.study import (
    grid_subset,
    robustness_blocks,
    robustness_experiments,
    study_notes,
    validate_robustness,
)


@pytest.fixture
def config():
    return yaml.safe_load(CONFIG.read_text())


def test_blocks_are_the_default_experiments_with_the_studys_seeds_and_the_sweeps_ends_and_middle(config):
    config["experiments"]["fmax_sweep"]["set"]["T0"] = 30.0           # a setting added later
    config["experiments"]["substrates"]["set"] = {"integrator": "heun"}
    config["experiments"]["fcable_sweep"]["common_random_numbers"] = True
    blocks = robustness_blocks(config)
    assert list(blocks) == robustness_experiments(config) == [
        "robustness/substrates", "robustness/fmax_sweep", "robustness/fcable_sweep",
        "robustness_calibrated/substrates", "robustness_calibrated/fmax_sweep",
        "robustness_calibrated/fcable_sweep",                   # robustness.overlays.calibrated
        "robustness_finger_extension/substrates", "robustness_finger_extension/fmax_sweep",
        "robustness_finger_extension/fcable_sweep"]             # robustness.overlays.finger_extension
    fmax = blocks["robustness/fmax_sweep"]
    assert fmax["set"] == {**config["experiments"]["fmax_sweep"]["set"]}   # carried over
    assert fmax["set"]["T0"] == 30.0 and fmax["set"]["dt"] == "1/24"
    assert fmax["grid"] == {"Fmax": [1600.0, 2000.0, 2500.0]}
    assert blocks["robustness/fcable_sweep"]["grid"] == {"Fcable": [100.0, 500.0, 900.0]}
    assert blocks["robustness/substrates"]["set"] == {"integrator": "heun"}
    for name, b in blocks.items():
        if not name.startswith("robustness/"):
            continue                                # the overlay's copies: their own test below
        base = config["experiments"][name.split("/")[1]]
        assert {k: v for k, v in b.items() if k not in ("seeds", "first_seed", "grid")} == \
            {k: v for k, v in base.items() if k not in ("seeds", "grid")}, name
    runs = experiment_runs(config, "robustness/fmax_sweep")
    assert len(runs) == 3 * 24 and {r.seed for r in runs} == set(range(1000, 1024))
    assert all(r.overrides["T0"] == 30.0 and r.overrides["dt"] == "1/24" for r in runs)
    assert runs[0].path == "results/robustness/fmax_sweep/runs/33kPa_Fmax-1600_seed1000.nc"
    sub = experiment_runs(config, "robustness/substrates")
    assert {r.record for r in sub} == {"full"} and {r.hours for r in sub} == {20.0}
    assert stats_block(config, "robustness/fcable_sweep") == "seed"
    # the default experiments' seeds and the study's do not meet
    assert not {r.seed for r in experiment_runs(config, "fmax_sweep")} & {r.seed for r in runs}
    notes = study_notes(config)
    assert notes[5] == "Fmax at 1600, 2000, 2500 (3 of the 10 levels of experiments.fmax_sweep)"
    del config["robustness"]
    assert robustness_blocks(config) == {}


def test_grid_subset_keeps_the_ends_and_spaces_the_rest_by_index():
    assert grid_subset(list(range(10)), 3) == [0, 4, 9]
    assert grid_subset(list(range(9)), 3) == [0, 4, 8]
    assert grid_subset(list(range(9)), 2) == [0, 8]
    assert grid_subset(list(range(10)), 4) == [0, 3, 6, 9]
    assert grid_subset([1, 2], 3) == [1, 2]


def test_the_studys_seeds_come_from_its_verdict_range_and_are_checked(config):
    validate_seed_ranges(config)
    assert list(study_seeds(config, "robustness")) == list(range(1000, 1024))
    bad = copy.deepcopy(config)
    bad["robustness"]["first_seed"] = 500                       # the claims table's range
    with pytest.raises(ConfigError, match=r"robustness\.first_seed: seeds 500-523 leave its verdict "
                                          r"range seed_ranges\.verdict\.robustness \(1000-9999\)"):
        validate_seed_ranges(bad)
    bad = copy.deepcopy(config)
    bad["robustness"]["first_seed"] = 9990                      # runs past its end
    with pytest.raises(ConfigError, match=r"robustness\.first_seed: seeds 9990-10013 leave"):
        validate_seed_ranges(bad)
    bad = copy.deepcopy(config)
    del bad["seed_ranges"]["verdict"]["robustness"]
    with pytest.raises(ConfigError, match=r"seed_ranges\.verdict\.robustness: missing"):
        validate_seed_ranges(bad)
    bad = copy.deepcopy(config)                                 # a search may not draw here
    bad["seed_ranges"]["search"] = {"first": 1010, "last": 1020}
    with pytest.raises(ConfigError, match=r"overlap the verdict range seed_ranges\.verdict\.robustness"):
        validate_seed_ranges(bad)


def test_a_bad_robustness_block_is_refused_naming_the_key(config):
    validate_robustness(config)
    for edit, key in (({"sets": 3}, r"robustness\.sets: unknown key"),
                      ({"set_size": 30}, r"robustness\.set_size: 30 seeds per set"),
                      ({"resampled_sets": -1}, r"robustness\.resampled_sets: expected an integer >= 0"),
                      ({"seeds": True}, r"robustness\.seeds: expected an integer >= 2")):
        bad = copy.deepcopy(config)
        bad["robustness"].update(edit)
        with pytest.raises(ConfigError, match=key):
            validate_robustness(bad)


def test_a_config_without_the_claims_experiments_has_an_empty_study(config):
    config["experiments"] = {"tiny": {"substrate": "33kPa", "seeds": 1, "hours": 16.0,
                                      "record": "snapshots"}}
    validate_robustness(config)                     # no error: nothing to derive, nothing planned
    assert robustness_blocks(config) == {} and study_notes(config) == {}
    config["experiments"]["fmax_sweep"] = {"substrate": "33kPa", "seeds": 2, "hours": 16.0,
                                           "record": "snapshots", "grid": {"Fmax": [1600.0, 2500.0]}}
    assert list(robustness_blocks(config)) == ["robustness/fmax_sweep", "robustness_calibrated/fmax_sweep",
                                               "robustness_finger_extension/fmax_sweep"]
    assert robustness_blocks(config)["robustness/fmax_sweep"]["grid"] == {"Fmax": [1600.0, 2500.0]}


def test_an_overlay_study_runs_the_same_copies_with_the_overlays_values(tmp_path, monkeypatch):
    from leadercells.studies.robustness.study import robustness_studies

    _yaml = yaml
    cfg = _yaml.safe_load(CONFIG.read_text())
    monkeypatch.chdir(tmp_path)
    (tmp_path / "over.yaml").write_text(_yaml.safe_dump({
        "substrates": {"21kPa": {"Fcable": 240.0}, "33kPa": {"Fcable": 600.0, "Fmax": 1500.0}},
        "experiments": {"fcable_sweep": {"set": {"Fmax": 1500.0}}}}))
    cfg["robustness"]["overlays"] = {"trial": "over.yaml"}
    assert robustness_studies(cfg) == ["robustness", "robustness_trial"]
    blocks = robustness_blocks(cfg)
    plain = {r.name: r for r in experiment_runs(cfg, "robustness/substrates")}
    over = {r.name: r for r in experiment_runs(cfg, "robustness_trial/substrates")}
    assert plain.keys() == over.keys()                           # the same runs, seeds and streams
    for name, run in over.items():
        assert run.seed == plain[name].seed and run.stream == plain[name].stream
        want = {"21kPa": {"Fcable": 240.0}, "33kPa": {"Fcable": 600.0, "Fmax": 1500.0}}.get(run.substrate, {})
        assert run.overrides == {**plain[name].overrides, **want}
        assert run.path.startswith("results/robustness_trial/substrates/runs/")
    # a sweep: its grid wins over the overlay, the overlay's experiments set over the block's
    fc = experiment_runs(cfg, "robustness_trial/fcable_sweep")
    assert {r.overrides["Fmax"] for r in fc} == {1500.0}
    assert sorted({r.overrides["Fcable"] for r in fc}) == [100.0, 500.0, 900.0]
    fm = experiment_runs(cfg, "robustness_trial/fmax_sweep")
    assert {r.overrides["Fcable"] for r in fm} == {blocks["robustness/fmax_sweep"]["set"]["Fcable"]}
    # a bad overlay is refused naming the key and the file
    (tmp_path / "over.yaml").write_text(_yaml.safe_dump({"substrates": {"50kPa": {"Fcable": 1.0}}}))
    with pytest.raises(ConfigError, match=r"robustness\.overlays\.trial \(over\.yaml\): substrates\.50kPa"):
        validate_robustness(cfg)
