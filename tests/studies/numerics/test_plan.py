"""leadercells.studies.numerics.plan: dt values as numbers and fractions, refresh steps that
hold the physical interval."""

from __future__ import annotations

import pytest

import leadercells as lc
from leadercells.studies import numerics as nm
from leadercells.studies.numerics.plan import dt_label


def test_parse_dt_numbers_and_fractions():
    assert nm.parse_dt("1/60") == pytest.approx(1 / 60)
    assert nm.parse_dt(0.002) == 0.002
    assert nm.parse_dt("1.5/3") == 0.5
    for bad in ("1/0", "eval(1)", "-1/60", True, 0, "1/60/2"):
        with pytest.raises(lc.ConfigError, match="dt"):
            nm.parse_dt(bad)
    assert nm.dt_label(1 / 60) == "1/60" and nm.dt_label(0.003) == "0.003"


def test_refresh_steps_hold_the_physical_interval():
    five_min = 5 / 60
    assert nm.refresh_steps(five_min, 1 / 60) == 5
    assert nm.refresh_steps(five_min, 1 / 1200) == 100
    assert nm.refresh_steps(five_min, 1 / 24) == 2
    assert nm.refresh_steps(five_min, 1 / 6) == 1        # at least one step
    assert nm.refresh_steps(five_min, 1 / 40) == 3       # nearest whole number of steps


def test_the_dt_label_is_todays():
    assert [dt_label(d) for d in (1 / 60, 1 / 24, 0.002, 1 / 7.5, 0.05)] == \
        ["1/60", "1/24", "1/500", "0.133333", "1/20"]
    assert dt_label(1 / 60, "-") == "1-60"
