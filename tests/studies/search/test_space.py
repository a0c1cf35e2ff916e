"""The searched parameter space (leadercells.studies.search.space): a `ranges:` block's dimensions
and bounds, per-substrate names, a point's round trip to parameter values, and bad blocks refused
with a ConfigError naming the key."""

import math

import pytest
from testkit import shipped_config

from leadercells.config.params import ConfigError
from leadercells.studies.search.space import (
    Dimension,
    check_run,
    dimensions,
    substrate_values,
    table2_values,
)

SUBS = ["9.4kPa", "21kPa", "33kPa"]


def test_a_factor_is_searched_as_its_log_and_a_range_as_the_value():
    dims = dimensions({"Fmax": {"factor": [0.5, 2.0]}, "F0": {"range": [10.0, 800.0]}}, SUBS, "s")
    assert dims == [Dimension("Fmax", "Fmax", None, "factor", math.log(0.5), math.log(2.0)),
                    Dimension("F0", "F0", None, "range", 10.0, 800.0)]
    # a symmetric factor range is symmetric about 0 (the Table 2 value) in x
    assert dims[0].low == pytest.approx(-dims[0].high)


def test_per_substrate_gives_one_named_dimension_per_substrate_in_order():
    dims = dimensions({"T0": {"factor": [0.25, 4.0], "per_substrate": True},
                       "beta": {"factor": [0.5, 2.0]}}, SUBS, "c", per_substrate_allowed=True)
    assert [d.name for d in dims] == ["T0@9.4kPa", "T0@21kPa", "T0@33kPa", "beta"]
    assert [d.substrate for d in dims] == [*SUBS, None]
    assert {d.parameter for d in dims[:3]} == {"T0"}
    assert all((d.low, d.high) == (math.log(0.25), math.log(4.0)) for d in dims[:3])
    # per_substrate: false is the shared dimension
    shared = dimensions({"T0": {"factor": [0.25, 4.0], "per_substrate": False}}, SUBS, "c",
                        per_substrate_allowed=True)
    assert [d.name for d in shared] == ["T0"]


def test_a_point_maps_to_the_substrates_parameter_values():
    config = shipped_config()
    dims = dimensions({"Fmax": {"factor": [0.5, 2.0], "per_substrate": True},
                       "T0": {"factor": [0.5, 2.0]}, "F0": {"range": [0.0, 800.0]}},
                      SUBS, "c", per_substrate_allowed=True)
    x = {"Fmax@9.4kPa": math.log(2.0), "Fmax@21kPa": 0.0, "Fmax@33kPa": math.log(0.5),
         "T0": math.log(1.5), "F0": 250.0}
    for s, fmax_factor in zip(SUBS, (2.0, 1.0, 0.5), strict=True):
        base = table2_values(config, s, ["Fmax", "T0", "F0"])
        got = substrate_values(dims, x, base, s)
        assert set(got) == {"Fmax", "T0", "F0"}
        assert got["Fmax"] == pytest.approx(fmax_factor * base["Fmax"])   # its own dimension only
        assert got["T0"] == pytest.approx(1.5 * base["T0"])               # the shared factor
        assert got["F0"] == 250.0                                         # a range: the value
    # the point x = 0 of every factor dimension is Table 2 itself
    zero = {d.name: 0.0 for d in dims if d.kind == "factor"} | {"F0": 0.0}
    base = table2_values(config, "21kPa", ["Fmax", "T0", "F0"])
    assert substrate_values(dims, zero, base, "21kPa") == pytest.approx(base)


def test_table2_values_are_the_substrates_own_then_the_overrides():
    config = shipped_config()
    soft, stiff = (table2_values(config, s, ["Fmax"])["Fmax"] for s in ("9.4kPa", "33kPa"))
    assert soft != stiff        # Table 2 differs between substrates (1600 vs 2300 here)
    assert table2_values(config, "9.4kPa", ["Fmax", "T0"], {"Fmax": 123.0})["Fmax"] == 123.0


@pytest.mark.parametrize(("ranges", "kw", "match"), [
    ({"n_cells": {"range": [10, 20]}}, {}, r"^s\.n_cells: not a numeric model parameter"),
    ({"nosuch": {"factor": [0.5, 2.0]}}, {}, r"^s\.nosuch: not a numeric model parameter"),
    ({"Fmax": {"factor": [0.5, 2.0], "step": 3}}, {}, r"^s\.Fmax\.step: unknown key"),
    ({"Fmax": {"factor": [0.5, 2.0], "per_substrate": True}}, {},
     r"^s\.Fmax\.per_substrate: unknown key \(allowed: factor, range\)"),
    ({"Fmax": {"factor": [0.5, 2.0], "range": [1.0, 2.0]}}, {},
     r"^s\.Fmax: expected exactly one of factor: or range:"),
    ({"Fmax": {}}, {}, r"^s\.Fmax: expected exactly one of factor: or range:"),
    ({"Fmax": {"factor": [2.0, 0.5]}}, {}, r"^s\.Fmax\.factor: expected low < high, got \[2\.0, 0\.5\]"),
    ({"F0": {"range": [5.0, 5.0]}}, {}, r"^s\.F0\.range: expected low < high"),
    ({"F0": {"range": [0.0, 800.0]}}, {"kinds": ("factor",)},
     r"^s\.F0\.range: not allowed here \(allowed: factor\)"),
])
def test_a_bad_block_is_refused_naming_the_key(ranges, kw, match):
    with pytest.raises(ConfigError, match=match):
        dimensions(ranges, SUBS, "s", **kw)


def test_a_run_must_resolve_and_last_whole_steps():
    config = shipped_config()
    check_run(config, "21kPa", {}, 16.0, "cal.x", "cal.hours")      # dt = 1 min: fine
    with pytest.raises(ConfigError, match=r"^cal\.hours: 1\.005 h is not a whole multiple of dt"):
        check_run(config, "21kPa", {}, 1.005, "cal.x", "cal.hours")
    with pytest.raises(ConfigError, match=r"^cal\.x: A0: expected a value > 0"):
        check_run(config, "21kPa", {"A0": -5.0}, 16.0, "cal.x", "cal.hours")
