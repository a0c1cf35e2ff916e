"""What the checks of every config block share: how a bad value is described in an error
message, and a block's keys against the allowed and the required ones. Imports nothing of the
package but its error type, so every block's validation can use it."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from ..errors import ConfigError


def describe(v: Any) -> str:
    """A value as an error message shows it: its repr and its type."""
    return f"{v!r} ({type(v).__name__})"


def check_keys(block: Any, where: str, allowed: Sequence[str], required: Sequence[str] = (),
               expected: str = "a mapping") -> None:
    """`block` a mapping with only `allowed` keys and every `required` one; otherwise a
    ConfigError naming `where` (not a mapping: "expected <expected>") or `where.<key>`."""
    if not isinstance(block, Mapping):
        raise ConfigError(f"{where}: expected {expected}, got {describe(block)}")
    for key in block:
        if key not in allowed:
            raise ConfigError(f"{where}.{key}: unknown key (allowed: {', '.join(allowed)})")
    for key in required:
        if key not in block:
            raise ConfigError(f"{where}.{key}: missing")
