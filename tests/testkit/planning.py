"""The experiments' tests' helpers (tests/planning/): a config with one experiment block, a
block to vary, and the checks a varied block must fail."""
from __future__ import annotations

import copy

import pytest

from leadercells import ConfigError
from leadercells.planning.validation import validate_experiments
from testkit import ROOT


def with_block(config, name, block):
    cfg = copy.deepcopy(config)
    cfg["experiments"] = {name: block}
    return cfg


BETA = {"substrate": "21kPa", "seeds": 6, "hours": 16, "record": "snapshots",
        "grid": {"beta": [20, 30, 40]}}


SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"


def bad(config, match, **changes):
    """The block with ``changes`` fails the checks (the schema's, then the package's) with a
    message matching ``match``."""
    block = {**BETA, **changes}
    block = {k: v for k, v in block.items() if v is not None}
    with pytest.raises(ConfigError, match=match):
        validate_experiments(with_block(config, "beta_21kPa", block), schema=SCHEMA)
