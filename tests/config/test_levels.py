"""leadercells.config.levels: the one format of a grid level gives today's text (issue 23: a
refactoring moves no number)."""


import pytest

from leadercells.config.levels import format_level


@pytest.mark.parametrize("value, text", [(2100.0, "2100"), (0.5, "0.5"), (True, "true"),
                                         (False, "false"), (3, "3"), ("9.4kPa", "9.4kPa"),
                                         (1e20, "1e+20"), (-2.0, "-2"),
                                         (1 / 3, "0.3333333333333333")])
def test_the_level_format_is_todays(value, text):
    from leadercells.planning import experiments

    assert format_level(value) == text
    assert experiments.format_level is format_level
