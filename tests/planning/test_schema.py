"""The schema as the one statement of every bound (leadercells.planning.schema): a bad value is refused by
the block's own check (no Python copy of the bound), with a message that names the key, says what
was expected and what was given; the checks that span blocks stay in Python."""

import copy

import pytest
from conftest import CONFIG

import leadercells as lc
from leadercells.figures.video_plan import video_plan
from leadercells.planning.schema import check_block, check_schema, expected, sub_schema
from leadercells.planning.seeds import validate_seed_ranges
from leadercells.studies.calibration.validation import validate_calibration
from leadercells.studies.numerics.timestep import timestep_plan
from leadercells.studies.robustness.study import DEFAULTS as ROBUSTNESS_DEFAULTS
from leadercells.studies.robustness.study import validate_robustness
from leadercells.studies.sensitivity import validate_sensitivity


@pytest.fixture
def config():
    return copy.deepcopy(lc.load_config(CONFIG))


def _set(cfg, path, value):
    block = cfg
    for k in path[:-1]:
        block = block[k]
    block[path[-1]] = value
    return cfg


@pytest.mark.parametrize("path, value, check, message", [
    (("robustness", "seeds"), 1, validate_robustness,
     "robustness.seeds: expected an integer >= 2, got 1 (int)"),
    (("robustness", "grid_levels"), 2.5, validate_robustness,
     "robustness.grid_levels: expected an integer >= 2, got 2.5 (float)"),
    (("robustness", "sets_seeds"), 3, validate_robustness,
     "robustness.sets_seeds: unknown key (allowed: final, first_seed, grid_levels, overlays, processes, "
     "resampled_sets, seeds, set_size, sets_seed)"),
    (("sensitivity", "confidence"), 1.5, validate_sensitivity,
     "sensitivity.confidence: expected a number in (0, 1), got 1.5 (float)"),
    (("sensitivity", "observables"), ["leaders"], validate_sensitivity,
     "sensitivity.observables.0: expected one of leader_pct_border, leader_pct_all, "
     "normalised_area, radial_velocity, piv_velocity, n_cells, n_detached, detached_pct, "
     "n_fingers, finger_mean_depth, leader_finger_pct, facet, psi6, off_sheet_pct, "
     "border_spacing, got 'leaders' (str)"),
    (("calibration", "workers"), 0, validate_calibration,
     "calibration.workers: expected an integer >= 1, got 0 (int)"),
    (("calibration", "sampler"), "grid", validate_calibration,
     "calibration.sampler: expected one of tpe, nsga2, cmaes, got 'grid' (str)"),
    (("calibration", "cma_sigma"), 0, validate_calibration,
     "calibration.cma_sigma: expected a number > 0, got 0 (int)"),
    (("calibration", "constraints", "area_range"), [1.0], validate_calibration,
     "calibration.constraints.area_range: expected a list of 2 items, got [1.0] (list)"),
    (("seed_ranges", "search", "first"), -3, validate_seed_ranges,
     "seed_ranges.search.first: expected an integer >= 0, got -3 (int)"),
    (("sensitivity", "first_seed"), True, validate_seed_ranges,
     "sensitivity.first_seed: expected an integer >= 0, got True (bool)"),
    (("numerics", "timestep", "seeds_per_job"), 0, timestep_plan,
     "numerics.timestep.seeds_per_job: expected an integer >= 1, got 0 (int)"),
    (("numerics", "timestep", "alpha"), 2, timestep_plan,
     "numerics.timestep.alpha: expected a number in (0, 1), got 2 (int)"),
])
def test_a_bound_is_refused_by_its_blocks_check_with_key_expected_given(config, path, value,
                                                                          check, message):
    cfg = _set(config, path, value)
    with pytest.raises(lc.ConfigError) as err:
        check(cfg)
    assert str(err.value) == message
    with pytest.raises(lc.ConfigError) as whole:       # the whole config, as the Snakefile checks
        check_schema(cfg)
    assert str(whole.value) == message


def test_videos_and_events_are_checked_by_the_schema(config):
    cfg = _set(copy.deepcopy(config), ("videos", next(iter(config["videos"])), "fps"), 0)
    with pytest.raises(lc.ConfigError, match=r"^videos\.\w+\.fps: expected an integer >= 1, got 0 "
                       r"\(int\)$"):
        video_plan(cfg)
    ev = dict(config["analysis"]["events"], bootstrap="many")
    with pytest.raises(lc.ConfigError, match=r"^analysis\.events\.bootstrap: expected an integer "
                       r">= 1, got 'many' \(str\)$"):
        check_block(ev, "analysis", "events")


def test_cross_block_checks_stay_in_python_and_name_the_key(config):
    cfg = _set(copy.deepcopy(config), ("robustness", "set_size"), config["robustness"]["seeds"] + 1)
    with pytest.raises(lc.ConfigError, match=r"^robustness\.set_size: .* but the study has only"):
        validate_robustness(cfg)
    cfg = _set(copy.deepcopy(config), ("sensitivity", "hours"), 1.0)
    with pytest.raises(lc.ConfigError, match=r"^sensitivity\.hours: expected a number >= "
                       r"analysis\.measure_time, got 1\.0 \(float\)$"):
        validate_sensitivity(cfg)
    cfg = _set(copy.deepcopy(config), ("sensitivity", "substrates"), ["50kPa"])
    with pytest.raises(lc.ConfigError, match=r"^sensitivity\.substrates: expected a list of "
                       r"substrates of substrates:"):
        validate_sensitivity(cfg)
    cfg = _set(copy.deepcopy(config), ("seed_ranges", "search"), {"first": 500, "last": 20000})
    with pytest.raises(lc.ConfigError, match=r"^seed_ranges\.search: seeds 500-20000 overlap"):
        validate_seed_ranges(cfg)


def test_the_cli_checks_the_schema_before_an_experiment_run(config, tmp_path, capsys):
    import yaml

    from leadercells.cli import main

    cfg = _set(config, ("experiments", "substrates", "record"), "some")
    path = tmp_path / "config.yaml"
    path.write_text(yaml.safe_dump(cfg))
    assert main(["simulate", "--config", str(path), "--experiment", "substrates", "--seed", "0",
                 "--substrate", "21kPa", "--out", str(tmp_path / "x.nc"), "--quiet"]) == 2
    assert ("experiments.substrates.record: expected one of full, snapshots, got 'some' (str)"
            in capsys.readouterr().err)
    assert not (tmp_path / "x.nc").exists()


def test_expected_words_the_schema():
    assert expected({"type": "integer", "minimum": 2}) == "an integer >= 2"
    assert expected({"type": "number", "exclusiveMinimum": 0, "maximum": 1}) == "a number in (0, 1]"
    assert expected({"enum": ["a", "b"]}) == "one of a, b"
    assert expected({"type": "boolean"}) == "true or false"
    assert expected({"type": "array", "minItems": 1}) == "a non-empty list"


def test_robustness_defaults_are_within_the_schemas_bounds():
    props = sub_schema("robustness")["properties"]
    for key, value in ROBUSTNESS_DEFAULTS.items():
        check_block({"seeds": 1000, key: value}, "robustness")
        assert key in props
