"""The reference file (leadercells.measure.reference): the shipped one loads, bad values are
refused by name."""
from __future__ import annotations

import pytest
from testkit import ROOT

from leadercells.measure.reference import (
    ReferenceValueError,
    default_reference,
    load_reference,
    validate_reference,
)


# --------------------------------------------------------------------------- reference file
def test_shipped_reference_loads_with_table1_and_null_figure_values():
    ref = load_reference(ROOT / "config" / "reference.yaml")
    assert ref == default_reference()
    assert ref["seeding"]["21kPa"]["distance_mean_um"] == 17.69
    assert ref["seeding"]["9.4kPa"]["n_cells"] == 325
    leaves = [v for m in ref["experiment"].values() for s in m.values() for v in s.values()]
    leaves += [v for e in ref["sweeps"].values() for m in e.values() for v in m.values()]
    assert leaves and all(v is None for v in leaves)


def test_bad_reference_value_names_the_key(tmp_path):
    bad = tmp_path / "reference.yaml"
    bad.write_text("experiment:\n  n_cells:\n    21kPa: {mean: lots, sd: null}\n")
    with pytest.raises(ReferenceValueError, match=r"experiment\.n_cells\.21kPa\.mean"):
        load_reference(bad)
    with pytest.raises(ReferenceValueError, match=r"seeding\.33kPa\.n_cells"):
        validate_reference({"seeding": {"33kPa": {"n_cells": 406.5}}})
    with pytest.raises(ReferenceValueError, match=r"experiment\.leader_pct\b"):
        validate_reference({"experiment": {"leader_pct": {}}})
    with pytest.raises(ReferenceValueError, match=r"sweeps\.fmax_sweep\.leader_pct_border\.sd"):
        validate_reference({"sweeps": {"fmax_sweep": {"leader_pct_border": {"sd": 1.0}}}})
