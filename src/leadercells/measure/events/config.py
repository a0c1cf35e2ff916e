"""The ``analysis.events`` block of the config, typed and checked, and the axes it defines."""

from __future__ import annotations

import numpy as np

from ...errors import ConfigError
from ...planning.schema import check_block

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
    checked: the block against its part of the schema (``leadercells.planning.schema``), then what spans
    its keys. Raises ConfigError naming the key, what was expected and what was given."""
    ev = analysis.get("events")
    if ev is None:
        raise ConfigError(f"analysis.events: missing (required: {', '.join(EVENT_KEYS)})")
    check_block(ev, "analysis", "events")
    out = {key: float(ev[key]) for key in _POSITIVE}
    out.update({key: int(ev[key]) for key in ("controls_per_event", "bootstrap", "seed")})
    out.update({key: [float(x) for x in ev[key]] for key in ("onset_lags_min", "division_lags_min")})
    if out["deep_interior"] < out["edge_width"]:
        raise ConfigError(f"analysis.events.deep_interior: expected a distance >= edge_width "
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
