"""Experimental reference values from the paper, for the red markers of Figs 1-4.

The paper gives its experimental values (Balcioglu et al. 2020) only as red markers in its
figures; its text has no numbers. ``config/reference.yaml`` is where a user transcribes them.
It ships with every figure value ``null``; only Table 1 (seeding), which the paper prints, is
filled. The paper's qualitative claims (docs/model.md section 10) live in :data:`CLAIMS`
and are written on the figures whenever no experimental value has been transcribed.

File layout (every leaf is a number or null)::

    source: null | "free text: who transcribed what, from which figure"
    seeding:                     # Table 1
      <substrate>: {diameter_um, n_cells, distance_mean_um, distance_sd_um,
                    angle_mean_deg, angle_sd_deg}
    experiment:                  # Figs 3 and 4, per substrate, at 16 h
      <measurement>: {<substrate>: {mean, sd}}
    sweeps:                      # Fig 2, the 33 kPa experiment
      <fmax_sweep|fcable_sweep>: {leader_pct_border: {mean, sd}}

Keys may be left out (they read as null); unknown keys are an error, so typos are caught.
"""

from __future__ import annotations

import copy
import math
import os

import yaml

from ..errors import ReferenceValueError

SUBSTRATES = ("9.4kPa", "21kPa", "33kPa")

#: measurements with per-substrate experimental values (Figs 3 and 4)
EXPERIMENT_MEASUREMENTS = ("leader_pct_border", "normalised_area", "radial_velocity",
                           "piv_velocity", "n_cells")
#: sweep experiments (Fig 2) and the measurements with an experimental value
SWEEP_MEASUREMENTS = {"fmax_sweep": ("leader_pct_border",),
                      "fcable_sweep": ("leader_pct_border",)}

SEEDING_KEYS = ("diameter_um", "n_cells", "distance_mean_um", "distance_sd_um",
                "angle_mean_deg", "angle_sd_deg")

#: Table 1 of the paper: cell seeding parameters (the only experimental numbers in its text)
TABLE1 = {
    "9.4kPa": {"diameter_um": 331.0, "n_cells": 325, "distance_mean_um": 19.56,
               "distance_sd_um": 4.84, "angle_mean_deg": 60.0, "angle_sd_deg": 19.48},
    "21kPa": {"diameter_um": 356.0, "n_cells": 444, "distance_mean_um": 17.69,
              "distance_sd_um": 3.99, "angle_mean_deg": 60.05, "angle_sd_deg": 18.65},
    "33kPa": {"diameter_um": 354.0, "n_cells": 406, "distance_mean_um": 18.50,
              "distance_sd_um": 4.26, "angle_mean_deg": 60.03, "angle_sd_deg": 18.93},
}

#: The paper's qualitative claims (docs/model.md section 10), short enough to print on a panel.
CLAIMS = {
    ("experiment", "leader_pct_border"): "paper: highest on 21 kPa; 9.4 ≈ 33 kPa (n.s.)",
    ("experiment", "normalised_area"): "paper: greatest on 33 kPa; 9.4 ≈ 21 kPa",
    ("experiment", "radial_velocity"): "paper: highest on 33 kPa, lowest on 9.4 kPa",
    ("experiment", "piv_velocity"): "paper: highest on 33 kPa, lowest on 9.4 kPa",
    ("experiment", "n_cells"): "paper: highest on 21 kPa",
    ("fmax_sweep", "leader_pct_border"): ("paper: rises with $F_{max}$ until cells detach at "
                                          "high $F_{max}$; differences n.s."),
    ("fmax_sweep", "detached_pct"): "paper: detachment causes the drop at high $F_{max}$",
    ("fcable_sweep", "leader_pct_border"): "paper: no significant change over $F_{cable}$ 100-900",
    ("seeding", "distance"): "paper (Table 1)",
}

NO_VALUES_NOTE = "no experimental values transcribed (config/reference.yaml)"
EXP_LABEL = "experiment (paper)"



def _value_template():
    return {"mean": None, "sd": None}


def default_reference() -> dict:
    """What the shipped config/reference.yaml holds: Table 1 filled, every figure value null.

    It is also the shape every reference file is validated against."""
    return {
        "source": None,
        "seeding": copy.deepcopy(TABLE1),
        "experiment": {m: {s: _value_template() for s in SUBSTRATES}
                       for m in EXPERIMENT_MEASUREMENTS},
        "sweeps": {e: {m: _value_template() for m in ms} for e, ms in SWEEP_MEASUREMENTS.items()},
    }


def _empty_like(node):
    if isinstance(node, dict):
        return {k: _empty_like(v) for k, v in node.items()}
    return None


def _check_number(key: str, value, *, integer=False, nonnegative=False):
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ReferenceValueError(
            f"reference: {key}: expected a number or null, got {type(value).__name__} {value!r}")
    if not math.isfinite(value):
        raise ReferenceValueError(f"reference: {key}: expected a finite number, got {value!r}")
    if nonnegative and value < 0:
        raise ReferenceValueError(f"reference: {key}: expected a value >= 0, got {value!r}")
    if integer:
        if value != int(value):
            raise ReferenceValueError(f"reference: {key}: expected a whole number, got {value!r}")
        return int(value)
    return float(value)


def _merge(key: str, given, shape):
    """Validate ``given`` against the ``shape`` of the template; missing keys read as null."""
    if isinstance(shape, dict):
        if given is None:
            return _empty_like(shape)
        if not isinstance(given, dict):
            raise ReferenceValueError(
                f"reference: {key}: expected a mapping, got {type(given).__name__} {given!r}")
        unknown = [k for k in given if k not in shape]
        if unknown:
            raise ReferenceValueError(
                f"reference: {key + '.' if key else ''}{unknown[0]}: unknown key "
                f"(expected one of {', '.join(map(str, shape))})")
        out = {k: _merge(f"{key}.{k}" if key else str(k), given.get(k), v)
               for k, v in shape.items()}
        if set(out) == {"mean", "sd"} and out["sd"] is not None and out["mean"] is None:
            raise ReferenceValueError(f"reference: {key}.sd: given without a mean")
        return out
    leaf = key.rsplit(".", 1)[-1]
    if key == "source":
        if given is not None and not isinstance(given, str):
            raise ReferenceValueError(f"reference: source: expected text or null, got {given!r}")
        return given
    return _check_number(key, given, integer=(leaf == "n_cells"), nonnegative=(leaf != "mean"))


def validate_reference(data) -> dict:
    """Validate a reference mapping (as parsed from YAML); returns the complete structure."""
    if data is None:
        data = {}
    return _merge("", data, default_reference())


def load_reference(path) -> dict:
    """Read and validate a reference YAML file (``yaml.safe_load``).

    Returns the complete structure (see module doc), every missing value as None.
    Raises :class:`ReferenceValueError` naming the key on a bad type or unknown key.
    """
    with open(os.fspath(path), encoding="utf-8") as fh:
        try:
            data = yaml.safe_load(fh)
        except yaml.YAMLError as exc:
            raise ReferenceValueError(f"reference: {path}: not valid YAML: {exc}") from exc
    try:
        return validate_reference(data)
    except ReferenceValueError as exc:
        raise ReferenceValueError(f"{os.fspath(path)}: {exc}") from None


def as_reference(reference) -> dict:
    """None -> :func:`default_reference`; a path -> :func:`load_reference`; a dict -> validated."""
    if reference is None:
        return default_reference()
    if isinstance(reference, (str, os.PathLike)):
        return load_reference(reference)
    return validate_reference(reference)


def value(ref: dict, *keys) -> tuple[float, float] | None:
    """(mean, sd) at ref[keys...], sd NaN if not given; None if the mean is null or absent."""
    node = ref
    for k in keys:
        if not isinstance(node, dict) or k not in node:
            return None
        node = node[k]
    if not isinstance(node, dict) or node.get("mean") is None:
        return None
    sd = node.get("sd")
    return float(node["mean"]), (float("nan") if sd is None else float(sd))


def experiment_values(ref: dict, measurement: str) -> dict[str, tuple[float, float]]:
    """{substrate: (mean, sd)} of the non-null experimental values of a measurement."""
    out = {}
    for sub in SUBSTRATES:
        v = value(ref, "experiment", measurement, sub)
        if v is not None:
            out[sub] = v
    return out


def sweep_value(ref: dict, sweep: str, measurement: str) -> tuple[float, float] | None:
    """The 33 kPa experimental value for a sweep panel; falls back to experiment.<m>.33kPa."""
    v = value(ref, "sweeps", sweep, measurement)
    if v is None:
        v = value(ref, "experiment", measurement, "33kPa")
    return v


def claim(key: str, measurement: str) -> str | None:
    return CLAIMS.get((key, measurement))
