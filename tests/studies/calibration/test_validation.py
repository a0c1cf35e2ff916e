"""The calibration block's checks (leadercells.studies.calibration.validation): bad blocks are
refused with the key named."""
import copy

import pytest

from leadercells import ConfigError
from leadercells.studies.calibration import validation as cal_validation


def test_bad_blocks_are_refused_with_the_key_named(config):
    stage_sum = sum(st["trials"] for st in config["calibration"]["stages"])
    cases = [
        (("loss", "claims", 2), "claim9_top",
         r"calibration\.loss\.claims\[2\]: 'claim9_top' is not a claim part \(known: claim1_top, claim1_similar, .*claim6_flat\)"),
        (("loss", "claims", 0), {"name": "claim1_top"},     # the item's type: the schema's words
         r"calibration\.loss\.claims\.0: expected a string, got \{'name': 'claim1_top'\} \(dict\)"),
        (("loss", "claims", 3), "claim1_top", r"calibration\.loss\.claims: expected a non-empty list, each distinct"),
        (("loss", "claims"), [], r"calibration\.loss\.claims: expected a non-empty list, each distinct, got \[\]"),
        (("loss", "claims"), {"claim1_top": {"kind": "highest"}}, r"calibration\.loss\.claims: expected a non-empty list"),
        (("loss", "claims"), ["claim1_top", "claim6_flat"],
         r"calibration\.loss\.claims\[1\]: claim6_flat reads .*calibration\.scenes has no scene fcable \(scenes: substrates\)"),
        (("scenes", "substrates", "substrate"), ["9.4kPa", "33kPa"],
         r"calibration\.loss\.claims\[0\]: claim1_top compares 21kPa; calibration\.scenes\.substrates does not run 21kPa"),
        (("loss", "cap"), -1, r"calibration\.loss\.cap"),
        (("parameters", "F0"), {"range": [0, 800]}, r"^calibration\.parameters\.F0\.factor: missing \(required: factor\)$"),
        (("parameters", "U3", "per_substrate"), "yes", r"calibration\.parameters\.U3\.per_substrate"),
        (("constraints", "max_psi6"), "low", r"calibration\.constraints\.max_psi6"),
        (("seeds",), 1, r"calibration\.seeds: expected an integer >= 2"),
        (("sampler",), "bogus", r"calibration\.sampler"),
        (("objective",), "front", r"calibration\.objective: the cmaes sampler takes one objective"),
        (("trials",), stage_sum - 1, rf"calibration\.trials: expected the sum of the stages' trials \({stage_sum}\)"),
        (("stages",), [{"name": "a", "parameters": ["F0"], "trials": 80}], r"calibration\.stages\[0\]\.parameters"),
        (("race",), {"keep": [3, 10], "seeds": [12, 24]}, r"calibration\.race: keep must not grow"),
        (("race",), {"keep": [3], "seeds": [20000]}, r"calibration\.race\.seeds: the race's last seed"),
        (("loss", "alpha"), 0.7, r"calibration\.loss\.alpha"),
        (("scenes", "fmax"), {"substrate": "33kPa", "grid": {"Fmax": [1600.0]}}, r"calibration\.scenes\.fmax\.grid\.Fmax"),
        (("set",), {"integrator": "rk4"}, r"calibration \(scene substrates, 9\.4kPa, .*\): integrator"),
    ]
    for path, value, match in cases:
        cfg = copy.deepcopy(config)
        block = cfg["calibration"]
        for k in path[:-1]:
            block = block[k]
        block[path[-1]] = value
        with pytest.raises(ConfigError, match=match):
            cal_validation.validate_calibration(cfg)
    cfg = copy.deepcopy(config)                       # a part whose scene does not sweep its key
    cfg["calibration"]["scenes"]["fcable"] = {"substrate": "33kPa", "grid": {"Fmax": [100.0, 900.0]}}
    cfg["calibration"]["loss"]["claims"].append("claim6_flat")
    n = len(cfg["calibration"]["loss"]["claims"]) - 1
    with pytest.raises(ConfigError, match=rf"calibration\.loss\.claims\[{n}\]: claim6_flat sweeps Fcable, "
                                          r"which is not a grid key of calibration\.scenes\.fcable \(Fmax\)"):
        cal_validation.validate_calibration(cfg)
    cfg = copy.deepcopy(config)
    del cfg["calibration"]["constraints"]["max_facet"]
    with pytest.raises(ConfigError, match=r"calibration\.constraints\.max_facet: missing"):
        cal_validation.validate_calibration(cfg)
    cal_validation.validate_calibration(config)
