"""What decides an output, in the one form the workflow compares: a job's rerun trigger (a rule's
``params:``). A run, a numerics job, a time-step check job and a calibration study each name the
config sections they read (``section``) and their own parts; ``fingerprint`` makes the dict."""

from __future__ import annotations

import json
from collections.abc import Mapping
from typing import Any


def section(config: Mapping, *path: str) -> Any:
    """The config's value at ``path`` (e.g. ``section(config, "substrates", "21kPa")``); {} where
    a key on the way is absent or empty."""
    value: Any = config
    for key in path:
        value = (value.get(key) if isinstance(value, Mapping) else None) or {}
    return value


def fingerprint(**parts: Any) -> dict:
    """The parts, in the order given, JSON-normalised (tuples as lists, a value JSON cannot hold
    as its text): the dict a finished job stored compares equal to the one the planner builds."""
    return json.loads(json.dumps(parts, default=str))
