"""The searched parameter space of the sensitivity screen and the calibration.

A config `ranges:` / `parameters:` block maps a model parameter to its range, one of

    Fmax: {factor: [0.5, 2.0]}     # log-uniform between 0.5 and 2 x the substrate's own value
    F0: {range: [0.0, 800.0]}      # uniform between two absolute values, on every substrate

and, in the calibration, `per_substrate: true` (one dimension per substrate; default: one factor
shared by every substrate, which keeps Table 2's differences between them). A factor dimension
is searched as x = ln(value / Table 2 value) in [ln lo, ln hi]; a range dimension as the value.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from ...config.params import FIELDS, MODEL_KEYS, ConfigError, resolve_params

__all__ = ["Dimension", "check_run", "dimensions", "substrate_values", "table2_values"]

RANGE_KEYS = ("factor", "range", "per_substrate")


@dataclass(frozen=True)
class Dimension:
    """One searched coordinate.

    name: the coordinate's name ('Fmax', or 'Fmax@21kPa' for a per-substrate dimension);
    parameter: the model parameter; substrate: the substrate it moves (None: every substrate);
    kind: 'factor' (x = ln of the factor on the substrate's value) or 'range' (x = the value);
    low, high: the bounds of x.
    """

    name: str
    parameter: str
    substrate: str | None
    kind: str
    low: float
    high: float


def _pair(value: Any, where: str) -> tuple[float, float]:
    """[low, high] of a range the schema has checked (two numbers, factors > 0): low < high."""
    lo, hi = float(value[0]), float(value[1])
    if not lo < hi:
        raise ConfigError(f"{where}: expected low < high, got {value}")
    return lo, hi


def dimensions(ranges: Mapping, substrates: Sequence[str], where: str,
               per_substrate_allowed: bool = False, kinds: Sequence[str] = ("factor", "range")
               ) -> list[Dimension]:
    """The dimensions of a `ranges:` block (its structure checked by the schema first);
    ConfigError naming `where.<parameter>.<key>`."""
    out = []
    for param, spec in ranges.items():
        w = f"{where}.{param}"
        if param not in MODEL_KEYS or FIELDS[param].type not in ("float", float):
            raise ConfigError(f"{w}: not a numeric model parameter (see leadercells.config.params.MODEL_KEYS)")
        for key in spec:
            if key not in RANGE_KEYS or (key == "per_substrate" and not per_substrate_allowed):
                allowed = [k for k in RANGE_KEYS if per_substrate_allowed or k != "per_substrate"]
                raise ConfigError(f"{w}.{key}: unknown key (allowed: {', '.join(allowed)})")
        given = [k for k in ("factor", "range") if k in spec]
        if len(given) != 1:
            raise ConfigError(f"{w}: expected exactly one of factor: or range:, got {sorted(spec)}")
        kind = given[0]
        if kind not in kinds:
            raise ConfigError(f"{w}.{kind}: not allowed here (allowed: {', '.join(kinds)})")
        lo, hi = _pair(spec[kind], f"{w}.{kind}")
        if kind == "factor":
            lo, hi = math.log(lo), math.log(hi)
        if spec.get("per_substrate", False):
            out += [Dimension(f"{param}@{s}", param, s, kind, lo, hi) for s in substrates]
        else:
            out.append(Dimension(param, param, None, kind, lo, hi))
    return out


def table2_values(config: Mapping, substrate: str, parameters: Sequence[str],
                  overrides: Mapping | None = None) -> dict:
    """The resolved values of `parameters` for `substrate` (config, then `overrides`)."""
    p = resolve_params(config, substrate, overrides or {})
    return {k: float(getattr(p, k)) for k in parameters}


def substrate_values(dims: Sequence[Dimension], x: Mapping[str, float], base: Mapping[str, float],
                     substrate: str) -> dict:
    """The parameter values of `substrate` at the point x (dimension name -> coordinate).

    base: the substrate's own values (`table2_values`) that factor dimensions multiply.
    """
    out = {}
    for d in dims:
        if d.substrate not in (None, substrate):
            continue
        v = float(x[d.name])
        out[d.parameter] = base[d.parameter] * math.exp(v) if d.kind == "factor" else v
    return out


def check_run(config: Mapping, substrate: str, overrides: Mapping, hours: float, where: str,
              hours_key: str) -> None:
    """A run of `hours` on `substrate` with `overrides` resolves (ConfigError prefixed with
    `where`) and `hours` is a whole multiple of its dt (ConfigError naming `hours_key`)."""
    try:
        p = resolve_params(config, substrate, overrides)
    except ConfigError as err:
        raise ConfigError(f"{where}: {err}") from None
    steps = hours / p.dt
    if abs(steps - round(steps)) > 1e-6 * max(1.0, steps):
        raise ConfigError(f"{hours_key}: {hours} h is not a whole multiple of dt = {p.dt:.6g} h")
