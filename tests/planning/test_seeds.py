"""Held-out seeds (leadercells.planning.seeds): the verdict and search ranges, refused overlaps, and the
seeds each study draws."""

import copy

import pytest
import yaml
from conftest import CONFIG

from leadercells import ConfigError
from leadercells.planning.experiments import experiment_runs
from leadercells.planning.seeds import (
    block_seeds,
    check_held_out,
    search_range,
    study_seeds,
    validate_seed_ranges,
    verdict_ranges,
)
from leadercells.studies.variants import validate_variants, variant_experiment


@pytest.fixture
def config():
    return yaml.safe_load(CONFIG.read_text())


def test_shipped_ranges_pass_and_are_disjoint(config):
    validate_seed_ranges(config)
    assert search_range(config) == (10000, 19999)
    assert verdict_ranges(config)["experiments"] == (0, 999)


def test_search_overlapping_a_verdict_range_is_refused(config):
    config["seed_ranges"]["search"] = {"first": 5, "last": 20}
    with pytest.raises(ConfigError, match=r"seed_ranges\.search: .*verdict\.experiments"):
        validate_seed_ranges(config)
    config["seed_ranges"]["search"] = {"first": 9000, "last": 12000}
    with pytest.raises(ConfigError, match=r"seed_ranges\.search: .*verdict\.robustness"):
        validate_seed_ranges(config)


def test_a_study_leaving_the_search_range_is_refused(config):
    cfg = copy.deepcopy(config)
    config["variants"]["first_seed"] = 3           # inside the claims table's seeds
    with pytest.raises(ConfigError, match=r"variants\.first_seed: seeds 3-5 leave the search range"):
        validate_seed_ranges(config)
    cfg["calibration"]["seeds"] = 20000            # runs past the end of the search range
    with pytest.raises(ConfigError, match=r"calibration\.first_seed: seeds 10028-30027 leave"):
        validate_seed_ranges(cfg)


def test_an_experiment_leaving_its_verdict_range_is_refused(config):
    config["seed_ranges"]["verdict"]["experiments"] = {"first": 0, "last": 3}
    with pytest.raises(ConfigError, match=r"experiments\.substrates\.seeds: seeds 0-5 leave"):
        validate_seed_ranges(config)


def test_malformed_ranges_are_refused(config):
    config["seed_ranges"]["search"] = {"first": 30, "last": 20}
    with pytest.raises(ConfigError, match=r"seed_ranges\.search: last \(20\) is below first"):
        validate_seed_ranges(config)
    config["seed_ranges"]["search"] = {"first": 0}
    with pytest.raises(ConfigError, match=r"^seed_ranges\.search\.last: missing \(required: first, last\)$"):
        validate_seed_ranges(config)
    config["seed_ranges"]["search"] = {"first": -1, "last": 5}
    with pytest.raises(ConfigError, match=r"^seed_ranges\.search\.first: expected an integer >= 0, "
                       r"got -1 \(int\)$"):
        validate_seed_ranges(config)


def test_experiments_keep_seeds_0_to_n_and_searches_draw_from_the_search_range(config):
    assert [r.seed for r in experiment_runs(config, "substrates") if r.substrate == "21kPa"] == \
        list(range(6))
    assert list(study_seeds(config, "variants")) == [10000, 10001, 10002]
    n, first = config["calibration"]["seeds"], config["calibration"]["first_seed"]   # the shipped block's
    assert list(study_seeds(config, "calibration")) == list(range(first, first + n))
    assert first >= 10000
    runs = experiment_runs(config, variant_experiment("default", "substrates"))
    assert sorted({r.seed for r in runs}) == [10000, 10001, 10002]
    assert runs[0].name == "9.4kPa_seed10000"
    config["variants"]["first_seed"] = 12000
    validate_variants(config)
    runs = experiment_runs(config, variant_experiment("default", "fmax"))
    assert sorted({r.seed for r in runs}) == [12000, 12001, 12002]
    assert list(block_seeds({"seeds": 2, "first_seed": 7})) == [7, 8]


def test_a_verdict_on_search_seeds_is_refused(config):
    check_held_out(config, [0, 1, 5], "claims")
    with pytest.raises(ConfigError, match=r"claims: seeds \[10001\] lie in the search range"):
        check_held_out(config, [0, 10001], "claims")
    with pytest.raises(ConfigError, match="lie in no verdict range"):
        check_held_out(config, [20000], "claims")
