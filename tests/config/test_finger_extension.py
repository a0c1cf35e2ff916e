"""config/finger_extension.yaml is the calibrated set plus the correlated-noise extension and
nothing else: config/calibrated.yaml's substrate and experiment values unchanged, and on every
substrate corr_noise_sigma > 0 and corr_noise_length (docs/model.md section 3). A recalibrated
config/calibrated.yaml left behind by the overlay, or an edited value, fails here."""

from __future__ import annotations

from pathlib import Path

import yaml

from leadercells.config.params import load_config, resolve_params

ROOT = Path(__file__).resolve().parents[2]
EXTENSION_KEYS = {"corr_noise_sigma", "corr_noise_length"}


def _read(name):
    return yaml.safe_load((ROOT / "config" / name).read_text())


def test_the_extension_overlay_is_the_calibrated_set_plus_the_two_extension_keys():
    ext, cal = _read("finger_extension.yaml"), _read("calibrated.yaml")
    assert set(ext) == {"substrates", "experiments"}
    assert ext["experiments"] == cal["experiments"]
    assert set(ext["substrates"]) == set(cal["substrates"])
    for sub, values in ext["substrates"].items():
        assert set(values) - set(cal["substrates"][sub]) == EXTENSION_KEYS, sub
        assert {k: v for k, v in values.items() if k not in EXTENSION_KEYS} == cal["substrates"][sub]
        assert values["corr_noise_sigma"] > 0


def test_the_extension_overlay_resolves_with_the_term_on():
    config = load_config(str(ROOT / "config" / "config.yaml"))
    for sub, values in _read("finger_extension.yaml")["substrates"].items():
        p = resolve_params(config, sub, values)
        assert p.corr_noise_sigma == values["corr_noise_sigma"] > 0
        assert p.corr_noise_length == values["corr_noise_length"]
