"""The shared checks of a config block: every error names the key, in the block's own words."""

import pytest

from leadercells.config.checks import check_keys, describe
from leadercells.errors import ConfigError


def test_describe_gives_the_value_and_its_type():
    assert describe("3") == "'3' (str)" and describe(None) == "None (NoneType)"


@pytest.mark.parametrize("block, message", [
    ([1, 2], "study: expected a mapping of a and b, got [1, 2] (list)"),
    ({"a": 1, "c": 2}, "study.c: unknown key (allowed: a, b)"),
    ({"b": 1}, "study.a: missing"),
])
def test_check_keys_names_the_offending_key(block, message):
    with pytest.raises(ConfigError) as err:
        check_keys(block, "study", ("a", "b"), ("a",), expected="a mapping of a and b")
    assert str(err.value) == message


def test_check_keys_accepts_a_block_with_the_allowed_keys_only():
    check_keys({"a": 1}, "study", ("a", "b"), ("a",))
    check_keys({}, "study", ("a", "b"))
