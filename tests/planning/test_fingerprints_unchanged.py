"""Moving the parameter contract into the packaged schema moved no fingerprint: the config blocks
as the Snakefile leaves them after its `validate` line, every run's rerun trigger, the
calibration study's fingerprint (the key of its stored journal) and the resolved Params of every
substrate hash to the values main (ecdd260) gives (the parameters added since, at the defaults
that switch them off, left out of the Params; a block that gained an entry has its new digest).
The digests were computed on main by this file's own script, outside pytest: `python tests/planning/test_fingerprints_unchanged.py ROOT`
with ROOT a checkout of main (it runs ROOT's package and ROOT's Snakefile line)."""

import copy
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

#: computed on main ecdd260 (python tests/planning/test_fingerprints_unchanged.py <main checkout>);
#: issue 32 part 6 moved three on purpose (branch i32limit): the sanity limit's new key
#: min_finger_length in variants.score and calibration.constraints (block:variants,
#: block:calibration and so the calibration study's fingerprint: a study stored under the old
#: fingers limit, which read n_fingers, is refused on resume) and added block:fingers (the finger
#: targets' seeds and sets); no run's fingerprint moved ("runs")
MAIN = {
    "block:analysis": "157cb563c01558e6",
    "block:calibration": "0a752411e09b0754",
    "block:fingers": "0a778aed0af5ef0d",       # + the set extension and heldout_seeds 24 (issue 32, part 5)
    "block:experiments": "96bd4b08c305d4d8",
    "block:leaders": "89994686259836bf",       # main's e323002d829c90f0 + force_out, leaders.change_horizons_min and leaders.heldout (issue 30)
    "block:model": "8cb603d363b9a307",
    "block:numerics": "2b0b735733245014",
    "block:parameter_sets": "70b85a460f0059d5",
    "block:robustness": "0721e04a7892e50d",    # 77a7db46f5ada0cd + the overlay finger_extension (issue 32, part 5)
    "block:seed_ranges": "0de644e409facd07",
    "block:sensitivity": "38702a7d9a487fd6",
    "block:substrates": "e784654c37949ec5",
    "block:variants": "cd2bf45857acee04",      # main's 21fe7092f2a92eb9 + the choice corr_noise + the finger_length limit
    "block:videos": "5126dc36aca674f8",
    "calibration": "14a6d74728eb81e9",
    "params:21kPa": "3b39e34eb61400aa",
    "params:33kPa": "789d688e15c7bebc",
    "params:9.4kPa": "f95d989f2e3d61c9",
    "params_default": "789d688e15c7bebc",
    "runs": "18d012adfec61577",
    "validate_added_nothing": True,
}

SCRIPT = r'''
import copy, hashlib, json, re, sys
from pathlib import Path
import yaml
from snakemake.utils import validate

root = Path(sys.argv[1])
config = yaml.safe_load((root / "config" / "config.yaml").read_text())
given = copy.deepcopy(config)
line = re.search(r"^validate\(config, .*\)$", (root / "Snakefile").read_text(), re.M).group(0)
names = {"validate": validate, "config": config}
try:
    from leadercells.planning.schema import PACKAGE_SCHEMA
    names["PACKAGE_SCHEMA"] = PACKAGE_SCHEMA
except ImportError:
    pass
eval(line, names)

from leadercells.config.params import Params, resolve_params
from leadercells.planning.experiments import expand_experiments, run_fingerprint
from leadercells.studies.calibration.study import fingerprint as calibration_fingerprint

def digest(value):
    return hashlib.sha256(json.dumps(value, sort_keys=True, default=str).encode()).hexdigest()[:16]

out = {f"block:{k}": digest(v) for k, v in config.items()}
out["validate_added_nothing"] = config == given
out["runs"] = digest([run_fingerprint(r, config) for r in expand_experiments(config)])
out["calibration"] = digest(calibration_fingerprint(config))
# parameters added since main, left out at the default that switches them off
ADDED = {"corr_noise_sigma": 0.0, "corr_noise_length": 100.0}

def as_main(p):
    d = json.loads(p.to_json())
    return json.dumps({k: v for k, v in d.items() if not (k in ADDED and v == ADDED[k])},
                      sort_keys=True)

out["params_default"] = digest(as_main(Params()))
for s in config["substrates"]:
    out[f"params:{s}"] = digest(as_main(resolve_params(config, s)))
print(json.dumps(out, sort_keys=True))
'''


def digests(root: Path) -> dict:
    """The digests of the checkout at ``root``, with its own package (PYTHONPATH=root/src)."""
    env = {**os.environ, "PYTHONPATH": str(root / "src")}
    out = subprocess.run([sys.executable, "-c", SCRIPT, str(root)], cwd=root, env=env,
                         capture_output=True, text=True, check=True).stdout
    return json.loads(out)


def test_fingerprints_equal_mains():
    now = digests(ROOT)
    assert now["validate_added_nothing"] is True
    assert {k: now.get(k) for k in MAIN} == MAIN
    assert set(now) - set(MAIN) == {"block:finger_search"}     # a block added since (issue 32)



if __name__ == "__main__":
    print(json.dumps(digests(Path(sys.argv[1]).resolve()), indent=4, sort_keys=True))


def test_the_schemas_defaults_would_enter_a_config_validated_with_set_default():
    """Why the Snakefile passes set_default=False: Snakemake's validate otherwise writes every
    parameter's `default:` into the model block and every substrate block (and so into every
    run's fingerprint)."""
    import yaml
    from snakemake.utils import validate

    from leadercells.planning.schema import PACKAGE_SCHEMA

    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    filled = copy.deepcopy(config)
    validate(filled, str(PACKAGE_SCHEMA))
    assert all(set(filled["substrates"][s]) > set(block) for s, block in config["substrates"].items())
    validate(config, str(PACKAGE_SCHEMA), set_default=False)
    assert config == yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
