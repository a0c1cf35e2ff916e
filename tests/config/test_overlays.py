"""leadercells.config.overlays.read_overlay: an overlay file read into its sections, and every
kind of bad file refused naming the caller's key and the file, before anything is read from it."""

from __future__ import annotations

import pytest
import yaml

from leadercells import ConfigError
from leadercells.config.overlays import read_overlay


def write(tmp_path, text, name="o.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_an_overlay_is_read_into_its_sections(tmp_path):
    path = write(tmp_path, yaml.safe_dump({"substrates": {"21kPa": {"Fmax": 2000.0}, "33kPa": None},
                                           "experiments": {"fmax_sweep": {"set": {"Fcable": 1.0}}},
                                           "analysis": {"measure_time": 24.0}}))
    got = read_overlay(path, "x.base")
    assert got["substrates"] == {"21kPa": {"Fmax": 2000.0}, "33kPa": {}}
    assert got["experiments"] == {"fmax_sweep": {"set": {"Fcable": 1.0}}}
    assert got["model"] == {} and got["analysis"] == {"measure_time": 24.0}   # allowed None: any key
    with pytest.raises(ConfigError, match=r"x\.base \(.*o\.yaml\)\.analysis: unknown key \(allowed: substrates, experiments\)"):
        read_overlay(path, "x.base", allowed=("substrates", "experiments"))


def test_python_in_an_overlay_is_not_evaluated(tmp_path):
    path = write(tmp_path, "substrates: !!python/object/apply:os.system ['echo hi']\n")
    with pytest.raises(ConfigError, match=r"x\.base: cannot read .*o\.yaml: not YAML"):
        read_overlay(path, "x.base")


@pytest.mark.parametrize("text, match", [
    ("substrates: [1, 2\n", r"x\.base: cannot read .*o\.yaml: not YAML"),
    ("", r"x\.base: .*o\.yaml holds None \(NoneType\), expected a mapping of substrates, experiments, model"),
    ("- 1\n- 2\n", r"x\.base: .*o\.yaml holds \[1, 2\] \(list\)"),
    ("experiments: {}\n", r"x\.base \(.*o\.yaml\)\.substrates: missing"),
    ("substrates: [21kPa]\n", r"x\.base \(.*o\.yaml\): substrates: expected a mapping, got \['21kPa'\]"),
    ("substrates: {21kPa: 3}\n", r"x\.base \(.*o\.yaml\): substrates\.21kPa: expected a mapping, got 3"),
    ("substrates: {}\nmodel: 1\n", r"x\.base \(.*o\.yaml\): model: expected a mapping, got 1"),
])
def test_a_bad_overlay_is_refused_naming_the_key_and_the_file(tmp_path, text, match):
    with pytest.raises(ConfigError, match=match):
        read_overlay(write(tmp_path, text), "x.base")


def test_a_bad_path_is_refused(tmp_path):
    with pytest.raises(ConfigError, match=r"x\.base: expected the path of a config overlay file, got 3 \(int\)"):
        read_overlay(3, "x.base")
    with pytest.raises(ConfigError, match=r"x\.base: cannot read .*nothere\.yaml: No such file"):
        read_overlay(str(tmp_path / "nothere.yaml"), "x.base")
