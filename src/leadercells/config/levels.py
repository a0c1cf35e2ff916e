"""A level as text: the one format of a grid level, a number on the command line or a seed in a
message (file names, run names, stream names, `simulate_command`)."""

from __future__ import annotations

from typing import Any


def format_level(value: Any) -> str:
    """A level as it appears in a file name: 2100.0 -> '2100', 0.5 -> '0.5', True -> 'true'."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if value.is_integer() and abs(value) < 1e15:
            return str(int(value))
        return repr(value)
    return str(value)
