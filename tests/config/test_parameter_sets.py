"""Named parameter sets (leadercells.config.parameter_sets) and the parent model as a variant choice."""

import copy

import pytest
import yaml
from conftest import CONFIG

from leadercells import ConfigError
from leadercells.config.parameter_sets import parameter_set, validate_parameter_sets
from leadercells.config.params import resolve_params
from leadercells.planning.experiments import experiment_runs
from leadercells.studies.variants import validate_variants, variant_experiment

#: Table 2's ref 12 column as the issue lists it
PARENT = {"U0": 2650, "A0": 8, "U1": 30, "A1": 2, "U2": 2, "A2": 25, "U3": 1, "A3": 26,
          "alpha": 1.42, "tau": 1.39, "beta": 60, "T0": 35, "kappa": 2.5, "Fcable": 350,
          "Fmax": 1250, "Hmax": 0.05, "sigma0": 150, "sigma1": 300, "rho0": 0.0022, "sigma_G": 35}


@pytest.fixture
def config():
    return yaml.safe_load(CONFIG.read_text())


def test_the_parent_set_is_table2_ref12(config):
    validate_parameter_sets(config)
    assert parameter_set(config, "parent", "21kPa") == pytest.approx(PARENT)


def test_parent_choice_stands_where_table2_stands(config):
    validate_variants(config)
    runs = experiment_runs(config, variant_experiment("parent", "substrates"))
    for r in runs:
        p = resolve_params(config, r.substrate, r.overrides)
        assert (p.U0, p.alpha, p.Fmax, p.Fcable, p.rho0) == (2650.0, 1.42, 1250.0, 350.0, 0.0022)
        # the seeding stays the substrate's, the knobs the model's
        assert p.n_cells == config["substrates"][r.substrate]["n_cells"]
        assert p.sector_frame == "random"
    # the Fmax scene sweeps Fmax at its own Fcable 800: the scene wins over the set
    fmax = experiment_runs(config, variant_experiment("parent", "fmax"))
    got = {(r.grid["Fmax"], resolve_params(config, r.substrate, r.overrides).Fcable) for r in fmax}
    assert got == {(1600.0, 800.0), (2500.0, 800.0)}
    assert {resolve_params(config, r.substrate, r.overrides).U0 for r in fmax} == {2650.0}


def test_knobs_beside_a_set_win_over_the_scene(config):
    config["variants"]["choices"]["parent_lab"] = {"parameter_set": "parent", "sector_frame": "lab"}
    validate_variants(config)
    r = experiment_runs(config, variant_experiment("parent_lab", "substrates"))[0]
    p = resolve_params(config, r.substrate, r.overrides)
    assert (p.sector_frame, p.U0) == ("lab", 2650.0)


def test_bad_sets_are_refused_with_the_key_named(config):
    for sets, match in [
        ({"p": {"U0": "big"}}, r"parameter_sets\.p\.U0"),
        ({"p": {"Umax": 1}}, r"parameter_sets\.p\.Umax: neither a model parameter nor a substrate"),
        ({"p": {"21kPa": {"beta": -1}}}, r"parameter_sets\.p\.21kPa\.beta"),
        ({"p": {}}, r"parameter_sets\.p: expected a non-empty mapping"),
    ]:
        cfg = copy.deepcopy(config)
        cfg["parameter_sets"] = sets
        with pytest.raises(ConfigError, match=match):
            validate_parameter_sets(cfg)
    cfg = copy.deepcopy(config)
    cfg["variants"]["choices"]["x"] = {"parameter_set": "grandparent"}
    with pytest.raises(ConfigError, match=r"variants\.choices\.x\.parameter_set"):
        validate_variants(cfg)
    cfg = copy.deepcopy(config)
    cfg["parameter_sets"]["per"] = {"21kPa": {"beta": 40}}
    cfg["variants"]["choices"]["x"] = {"parameter_set": "per"}
    with pytest.raises(ConfigError, match="per-substrate values"):
        validate_variants(cfg)


def test_the_studys_set_applies_to_every_run(config):
    config["variants"]["set"] = {"dt": "1/120"}
    validate_variants(config)
    for choice in ("default", "parent", "lab_frame"):
        for scene in ("substrates", "fmax"):
            for r in experiment_runs(config, variant_experiment(choice, scene)):
                assert resolve_params(config, r.substrate, r.overrides).dt == pytest.approx(1 / 120)
    config["variants"]["set"] = {"Fmax": 2000.0}          # a grid key of the fmax scene
    with pytest.raises(ConfigError, match="both in set: and in grid:"):
        validate_variants(config)
