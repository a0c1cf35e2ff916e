"""What the calibration's modules share (leadercells.studies.calibration.block): the config's
block, the study's storage, the number check and a trials-table row's parameter values."""

import math

import numpy as np
import pandas as pd
import pytest
from testkit import shipped_config

from leadercells.studies.calibration.block import (
    NOT_VALUES,
    calibration_block,
    is_number,
    row_values,
    storage_path,
)


def test_the_block_is_the_configs_calibration_mapping_itself():
    config = shipped_config()
    assert calibration_block(config) is config["calibration"]
    with pytest.raises(KeyError):
        calibration_block({})


def test_storage_is_the_configs_or_the_journal_under_results():
    assert storage_path({"calibration": {}}) == "results/calibration/study.journal"
    assert storage_path({"calibration": {"storage": "sqlite:///x.db"}}) == "sqlite:///x.db"


@pytest.mark.parametrize(("v", "expected"), [
    (1, True), (0, True), (-3, True), (0.25, True), (float("nan"), True), (np.float64(2.0), True),
    (True, False), (False, False), (None, False), ("0.1", False), ([0.1], False),
])
def test_a_number_is_an_int_or_float_and_never_a_bool(v, expected):
    assert is_number(v) is expected


def test_a_rows_values_are_its_parameter_at_substrate_columns():
    row = pd.Series({
        "trial": 4, "loss": 1.25, "state": "COMPLETE",
        "Fmax@9.4kPa": 1600.0, "Fmax@21kPa": 1900, "T0@21kPa": np.float64(0.5),
        "T0@33kPa": float("nan"),                      # not run there: left out
        "x_Fmax@21kPa": math.log(1.2),                 # the coordinate, not a value
        "margin_claim3@21kPa": -0.1, "estimate_claim3@21kPa": 0.2, "term_claim3@21kPa": 0.4,
        "alpha@sub@x": 7.0,                            # split at the first @ only
        ("tuple", "@"): 9.0,                           # a column that is not a string
    })
    got = row_values(row)
    assert got == {"9.4kPa": {"Fmax": 1600.0}, "21kPa": {"Fmax": 1900.0, "T0": 0.5},
                   "sub@x": {"alpha": 7.0}}
    assert all(type(v) is float for sub in got.values() for v in sub.values())
    assert set(NOT_VALUES) == {"x_", "margin_", "estimate_", "term_"}


def test_a_row_without_values_gives_none():
    assert row_values(pd.Series({"trial": 1, "loss": 0.3})) == {}
    assert row_values(pd.Series({"Fmax@21kPa": np.nan})) == {}
