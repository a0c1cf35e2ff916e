"""leadercells.planning.finger_sets: the sets, seeds and overrides of the finger targets; extra sets
from the config (overlays and parameter sets) without code; bad input refused naming the key."""

from __future__ import annotations

import copy

import pytest
import yaml

from leadercells import ConfigError
from leadercells.planning import finger_sets as F
from leadercells.planning import ledger


def with_fingers(config, **block):
    cfg = copy.deepcopy(config)
    cfg["fingers"] = {**(cfg.get("fingers") or {}), **block}
    return cfg


def test_the_shipped_block_gives_four_sets_on_seeds_0_5_and_1000_1023(config):
    assert F.finger_sets(config) == ["table2", "calibrated", "parent", "extension"]
    assert F.look_seeds(config, "morphology") == list(range(6))
    assert F.look_seeds(config, "fingers_heldout") == list(range(1000, 1024))
    assert F.finger_settings({**config, "fingers": None}) == {**F.DEFAULTS, "sets": {}}
    assert F.look_seeds({**config, "fingers": None}, "fingers_heldout") == list(range(1000, 1024))
    runs = F.run_paths(config, "fingers_heldout")
    assert len(runs) == 4 * 3 * 24 and runs[0] == "results/fingers_heldout/runs/table2_9.4kPa_seed1000.nc"
    assert F.overlay_files(config, "calibrated") == ["config/calibrated.yaml"]
    assert F.overlay_files(config, "parent") == F.overlay_files(config, "table2") == []


def test_the_builtin_sets_overrides(config):
    shipped = yaml.safe_load(open("config/calibrated.yaml"))["substrates"]
    for sub in config["substrates"]:
        assert F.set_overrides(config, "table2", sub) == {}
        assert F.set_overrides(config, "calibrated", sub) == shipped[sub]
        assert F.set_overrides(config, "parent", sub) == config["parameter_sets"]["parent"]
        assert F.set_overrides(config, "extension", sub) == {
            **shipped[sub], "corr_noise_sigma": 400.0, "corr_noise_length": 50.0}
    # the extension's fingers look and its robustness look carry one parameter-set hash
    from leadercells.studies.robustness.study import load_overlay
    assert ledger.parameter_set(config, F.set_overlay(config, "extension")) == \
        ledger.parameter_set(config, load_overlay(config, "finger_extension"))


def test_extra_sets_from_the_config_an_overlay_and_a_parameter_set(config, tmp_path):
    overlay = tmp_path / "searched.yaml"
    overlay.write_text(yaml.safe_dump({"model": {"beta": 90.0, "Fmax": 2000.0},
                                       "substrates": {"21kPa": {"Fmax": 2500.0}},
                                       "experiments": {"fmax_sweep": {"set": {"Fcable": 1.0}}}}))
    sets = {"searched": {"overlay": str(overlay)}, "par2": {"parameter_set": "parent"}}
    cfg = with_fingers(config, sets=sets)
    assert F.finger_sets(cfg) == ["table2", "calibrated", "parent", "searched", "par2"]
    assert F.set_overrides(cfg, "searched", "21kPa") == {"beta": 90.0, "Fmax": 2500.0}  # own wins
    assert F.set_overrides(cfg, "searched", "33kPa") == {"beta": 90.0, "Fmax": 2000.0}
    assert F.set_overrides(cfg, "par2", "9.4kPa") == F.set_overrides(cfg, "parent", "9.4kPa")
    assert F.overlay_files(cfg, "searched") == [str(overlay)] and F.overlay_files(cfg, "par2") == []
    assert len(F.run_paths(cfg, "morphology")) == 5 * 3 * 6
    # the ledger's hash: Table 2 and the calibrated set keep their rows' hashes (the robustness
    # studies'), the overlay its own, par2 the parent's (the same set under another name)
    hashes = [ledger.parameter_set(cfg, F.set_overlay(cfg, s)) for s in F.finger_sets(cfg)]
    assert hashes[0] == ledger.parameter_set(cfg)
    from leadercells.studies.robustness.study import load_overlay
    assert hashes[1] == ledger.parameter_set(cfg, load_overlay(cfg, "calibrated"))
    assert len(set(hashes)) == 4 and hashes[4] == hashes[2]


@pytest.mark.parametrize("block, match", [
    ({"seeds": 0}, r"fingers\.seeds: expected a whole number of seeds >= 1, got 0"),
    ({"heldout_seeds": 2.5}, r"fingers\.heldout_seeds"),
    ({"hours": 16.0}, r"fingers\.times: .* in \(0, fingers\.hours = 16\], got \[16\.0, 24\.0\]"),
    ({"colour": 1}, r"fingers\.colour: not a key of fingers:"),
    ({"sets": {"parent": {"parameter_set": "parent"}}}, r"fingers\.sets\.parent: expected a name"),
    ({"sets": {"Big_set": {"parameter_set": "parent"}}}, r"fingers\.sets\.Big_set: expected a name"),
    ({"sets": {"x": {"file": "a.yaml"}}}, r"fingers\.sets\.x: expected \{overlay"),
    ({"sets": {"x": {"parameter_set": "nope"}}}, r"fingers\.sets\.x: parameter_set: 'nope'"),
    ({"sets": {"x": {"overlay": "missing.yaml"}}}, r"fingers\.sets\.x\.overlay: cannot read"),
])
def test_bad_blocks_are_refused_naming_the_key(config, block, match):
    with pytest.raises(ConfigError, match=match):
        F.finger_settings(with_fingers(config, **block))


def test_a_bad_overlay_is_refused_naming_the_set_and_the_value(config, tmp_path):
    def refused(data, match):
        path = tmp_path / "o.yaml"
        path.write_text(yaml.safe_dump(data))
        with pytest.raises(ConfigError, match=match):
            F.finger_settings(with_fingers(config, sets={"o": {"overlay": str(path)}}))
    refused({"analysis": {}}, r"fingers\.sets\.o\.overlay \(.*o\.yaml\)\.analysis: unknown key \(allowed: substrates, model")
    refused({"substrates": {"1kPa": {"Fmax": 1.0}}}, r"substrates\.1kPa: not a substrate")
    refused({"model": {"Fmx": 1.0}}, r"fingers\.sets\.o: Fmx: not a model parameter")
    refused({"model": {"Fmax": "a lot"}}, r"fingers\.sets\.o \(9\.4kPa\): .*Fmax")


def test_held_out_seeds_never_come_from_the_search_range(config):
    cfg = copy.deepcopy(config)
    cfg["seed_ranges"]["verdict"]["robustness"] = {"first": 1000, "last": 1010}
    cfg["fingers"]["heldout_seeds"] = 24
    with pytest.raises(ConfigError, match="fingers.heldout_seeds"):
        F.look_seeds(cfg, "fingers_heldout")      # 1000-1023 leave the verdict range
    with pytest.raises(ConfigError, match="not a look"):
        F.look_seeds(config, "robustness")
