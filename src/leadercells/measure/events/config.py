"""The ``analysis.events`` block of the config, typed and checked, and the axes it defines."""

from __future__ import annotations

import numpy as np

#: every key of ``analysis.events`` (all required; config/README.md documents each)
EVENT_KEYS = ("leader_min_duration", "origin_lag", "map_radius", "map_grid", "onset_lags_min",
              "division_lags_min", "controls_per_event", "onset_control_window",
              "division_control_window", "edge_width", "site_radius", "behind_width",
              "behind_depth", "flow_radius", "deep_interior", "region_interval", "bootstrap",
              "seed")
_POSITIVE = ("leader_min_duration", "origin_lag", "map_radius", "map_grid", "onset_control_window",
             "division_control_window", "edge_width", "site_radius", "behind_width",
             "behind_depth", "flow_radius", "deep_interior", "region_interval")


def event_config(analysis: dict) -> dict:
    """The ``analysis`` config block's ``events`` keys and ``piv_interval``, ``piv_grid``, typed and
    checked. Raises ValueError naming the key, what was expected and what was given."""
    ev = analysis.get("events")
    if not isinstance(ev, dict):
        raise ValueError(f"analysis.events: expected a mapping with keys {list(EVENT_KEYS)}, got {ev!r}")
    missing = [k for k in EVENT_KEYS if k not in ev]
    if missing:
        raise ValueError(f"analysis.events: missing key(s) {missing}")
    unknown = [k for k in ev if k not in EVENT_KEYS]
    if unknown:
        raise ValueError(f"analysis.events: unknown key(s) {unknown} (allowed: {list(EVENT_KEYS)})")
    out = {}
    for key in _POSITIVE:
        v = ev[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not v > 0:
            raise ValueError(f"analysis.events.{key}: expected a number > 0, got {v!r}")
        out[key] = float(v)
    for key in ("controls_per_event", "bootstrap"):
        v = ev[key]
        if isinstance(v, bool) or not isinstance(v, int) or v < 1:
            raise ValueError(f"analysis.events.{key}: expected an integer >= 1, got {v!r}")
        out[key] = int(v)
    if isinstance(ev["seed"], bool) or not isinstance(ev["seed"], int) or ev["seed"] < 0:
        raise ValueError(f"analysis.events.seed: expected an integer >= 0, got {ev['seed']!r}")
    out["seed"] = int(ev["seed"])
    for key in ("onset_lags_min", "division_lags_min"):
        v = ev[key]
        if (not isinstance(v, list) or not v
                or any(isinstance(x, bool) or not isinstance(x, (int, float)) for x in v)
                or len(set(v)) != len(v)):
            raise ValueError(f"analysis.events.{key}: expected a non-empty list of distinct numbers "
                             f"(minutes), got {v!r}")
        out[key] = [float(x) for x in v]
    if out["deep_interior"] < out["edge_width"]:
        raise ValueError(f"analysis.events.deep_interior: expected a distance >= edge_width "
                         f"({out['edge_width']} um), got {out['deep_interior']}")
    out["piv_interval"], out["piv_grid"] = float(analysis["piv_interval"]), float(analysis["piv_grid"])
    return out


def lag_axis(cfg: dict) -> np.ndarray:
    """The union of the onset and division lags (min), sorted: the ``lag`` coordinate of the maps."""
    return np.array(sorted(set(cfg["onset_lags_min"]) | set(cfg["division_lags_min"])))


def map_axis(cfg: dict) -> np.ndarray:
    """u and v coordinates of the maps (um): -map_radius .. map_radius in steps of map_grid."""
    n = int(np.floor(cfg["map_radius"] / cfg["map_grid"] + 1e-9))
    return np.arange(-n, n + 1) * cfg["map_grid"]
