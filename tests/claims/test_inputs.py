"""One ClaimInputs builder and one alpha (leadercells.claims.inputs)."""
import jsonschema
import pytest
import yaml
from conftest import CONFIG
from testkit.claims import tables

from leadercells.claims.inputs import (
    ALPHA,
    claim_inputs,
    claims_alpha,
    claims_bootstrap,
)


def test_one_claim_inputs_builder_and_one_alpha():
    cfg = yaml.safe_load(CONFIG.read_text())
    assert claims_alpha(cfg) == ALPHA == 0.05
    assert claims_alpha({"analysis": {**cfg["analysis"], "alpha": 0.01}}) == 0.01
    boot = claims_bootstrap(cfg)
    assert boot == {"bootstrap": cfg["analysis"]["events"]["bootstrap"], "seed": cfg["analysis"]["events"]["seed"]}
    t = tables(0)
    inp = claim_inputs(t, 0.01, {"substrates": "seed"}, {"fcable": "why"}, {"bootstrap": None, "seed": 7})
    assert (inp.alpha, inp.n_boot, inp.boot_seed) == (0.01, 1000, 7)
    assert inp.blocks == {"substrates": "seed"} and inp.missing == {"fcable": "why"}
    assert inp.substrates is t["substrates"] and inp.onsets is None
    with pytest.raises(ValueError, match="unknown tables summary"):
        claim_inputs({"summary": t["substrates"]}, 0.05)
    schema = yaml.safe_load((CONFIG.parents[1] / "workflow" / "schemas" / "config.schema.yaml").read_text())
    ok = {**cfg, "analysis": {**cfg["analysis"], "alpha": 0.01}}
    jsonschema.Draft202012Validator(schema).validate(ok)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.Draft202012Validator(schema).validate({**cfg, "analysis": {**cfg["analysis"], "alpha": 0.7}})
