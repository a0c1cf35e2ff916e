"""How the documents' tables write a value (leadercells.reporting.formats): known answers for
numbers by their format spec, shares as whole percentages and the one-word verdicts."""

import numpy as np
import pandas as pd
import pytest

from leadercells.claims import evidence
from leadercells.reporting.formats import SHORT_VERDICT, format_share, format_value


@pytest.mark.parametrize(("v", "spec", "expected"), [
    (3.14159, ".2f", "3.14"),
    (-2.5, ".1f", "-2.5"),
    (-0.04, "+.2f", "-0.04"),
    (0.04, "+.2f", "+0.04"),
    (7, "d", "7"),
    (np.int64(12), "d", "12"),
    (1234.5, ".0f", "1234"),      # half to even, as format() does
    (0.000123, ".2g", "0.00012"),
    (np.float64(2.0), ".1f", "2.0"),
])
def test_a_number_is_written_by_its_format_spec(v, spec, expected):
    assert format_value(v, spec) == expected


@pytest.mark.parametrize("v", [None, float("nan"), np.nan, np.float64("nan"), float("inf"),
                               -np.inf])
def test_a_missing_or_infinite_value_is_written_empty(v):
    assert format_value(v, ".2f") == ""


def test_an_integer_is_never_taken_for_missing():
    # 0 and False-like values are numbers, not gaps
    assert format_value(0, "d") == "0"
    assert format_value(0.0, ".1f") == "0.0"


@pytest.mark.parametrize(("v", "expected"), [
    (0.42, "42 %"),
    (0.0, "0 %"),
    (1.0, "100 %"),
    (1, "100 %"),
    (0.996, "100 %"),
    (0.125, "12 %"),        # 12.5 rounds half to even
    (0.5, "50 %"),
    (np.float64(0.071), "7 %"),
    (-0.05, "-5 %"),
])
def test_a_share_is_a_whole_percentage(v, expected):
    assert format_share(v) == expected


@pytest.mark.parametrize("v", [None, float("nan"), np.nan, pd.NA, pd.NaT])
def test_a_missing_share_is_written_empty(v):
    assert format_share(v) == ""


def test_every_verdict_has_one_short_word():
    verdicts = {evidence.REPRODUCED, evidence.PARTLY, evidence.NOT, evidence.NOT_TESTABLE}
    assert set(SHORT_VERDICT) == verdicts
    assert SHORT_VERDICT == {"reproduced": "yes", "partly": "partly", "not reproduced": "no",
                             "not testable": "n/t"}
    words = list(SHORT_VERDICT.values())
    assert len(set(words)) == len(words)          # no two verdicts read alike
    assert all(" " not in w and w for w in words)  # one word each, never empty
