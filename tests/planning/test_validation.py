"""The experiments' checks (leadercells.planning.validation): the default config is valid, each bad
block is refused by the schema or the package naming its key."""
from __future__ import annotations

import copy

import pytest
from testkit.planning import BETA, SCHEMA, bad, with_block

from leadercells import ConfigError, load_config, resolve_params
from leadercells.planning.validation import validate_experiments


def test_default_config_is_valid(config):
    validate_experiments(config)


def test_a_removed_model_key_is_refused_with_the_reason(config):
    cfg = copy.deepcopy(config)
    cfg["model"]["division_clock"] = "poisson"
    with pytest.raises(ConfigError, match=r"model\.division_clock: removed: .*Delete the key"):
        load_config(cfg)
    with pytest.raises(ConfigError, match=r"^division_clock: removed"):
        resolve_params(config, "33kPa", {"division_clock": "poisson"})


def test_unknown_experiment_key(config):
    bad(config, r"experiments\.beta_21kPa\.sedes: unknown key \(allowed: .*seeds", sedes=6)


def test_grid_key_that_is_not_a_parameter(config):
    bad(config, r"experiments\.beta_21kPa\.grid\.betta: 'betta' is not a model parameter",
        grid={"betta": [20, 30]})


def test_set_key_that_is_not_a_parameter(config):
    bad(config, r"experiments\.beta_21kPa\.set\.Fmaxx: 'Fmaxx' is not a model parameter",
        set={"Fmaxx": 1})


def test_non_numeric_level_for_a_numeric_parameter(config):
    bad(config, r"experiments\.beta_21kPa\.grid\.beta .*beta='high'.*beta: expected a number",
        grid={"beta": [20, "high"]})


def test_bad_value_in_set_names_the_key(config):
    bad(config, r"experiments\.beta_21kPa\.set\.Fcable .*Fcable: expected a number",
        set={"Fcable": "strong"})


def test_substrate_not_under_substrates(config):
    bad(config, r"experiments\.beta_21kPa\.substrate: '50kPa' is not under substrates:",
        substrate=["21kPa", "50kPa"])


def test_hours_shorter_than_the_measurements(config):
    bad(config, r"experiments\.beta_21kPa\.hours: 12 h is shorter than analysis\.measure_time",
        hours=12)


@pytest.mark.parametrize("changes, match", [
    ({"seeds": 0}, r"\.seeds: expected an integer >= 1, got 0 \(int\)$"),
    ({"seeds": 2.5}, r"\.seeds: expected an integer >= 1, got 2\.5 \(float\)$"),
    ({"hours": -1}, r"\.hours: expected a number > 0, got -1 \(int\)$"),
    ({"record": "some"}, r"\.record: expected one of full, snapshots, got 'some' \(str\)$"),
    ({"grid": {"beta": []}}, r"\.grid\.beta: expected a non-empty list, got \[\] \(list\)$"),
    ({"grid": {"beta": 30}}, r"\.grid\.beta: expected a non-empty list, got 30 \(int\)$"),
    ({"grid": {"beta": [[1, 2]]}}, r"\.grid\.beta\.0: expected a number or a string or true or false, got \[1, 2\] \(list\)$"),
    ({"grid": {"beta": [30, 30.0]}}, r"\.grid\.beta: levels repeat"),
    ({"set": {"beta": 30}}, r"\.grid\.beta: 'beta' is both in set: and in grid:"),
    ({"substrate": None}, r"\.substrate: missing"),
    ({"substrate": []}, r"\.substrate: expected a non-empty list, each distinct, got \[\] \(list\)$"),
])
def test_malformed_blocks(config, changes, match):
    bad(config, match, **changes)


def test_reserved_experiment_name(config):
    with pytest.raises(ConfigError, match=r"experiments\.figures: .*reserved"):
        validate_experiments(with_block(config, "figures", BETA))


def test_no_experiments(config):
    cfg = copy.deepcopy(config)
    cfg["experiments"] = {}
    with pytest.raises(ConfigError, match="experiments: expected a non-empty mapping"):
        validate_experiments(cfg)


def test_bad_morphology_analysis_key_is_named(config):
    cfg = copy.deepcopy(config)
    cfg["analysis"]["finger_window"] = -5
    with pytest.raises(ConfigError, match=r"^analysis\.finger_window: expected a number > 0, got -5 \(int\)$"):
        validate_experiments(cfg, schema=SCHEMA)
