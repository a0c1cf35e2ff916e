"""Named parameter sets: alternative columns of Table 2 that a study can carry as one choice.

The config's `parameter_sets:` block maps a name to parameter values, either for every substrate
(`{U0: 2650, A0: 8, ...}`) or per substrate (`{9.4kPa: {...}, 21kPa: {...}}`), or both (the
per-substrate values win). The shipped `parent` set is the ref 12 column of Table 2, the model
this paper's model extends.

A parameter set stands where the substrate block's Table 2 values stand: the seeding (diameter,
n_cells) and every key it does not name stay the substrate's, and what a scene fixes (its `set:`
and `grid:`) wins over it. A variant-study choice names one with `parameter_set: <name>` beside
any model knobs, which win over both (`leadercells.studies.variants.variant_blocks`).
"""

from __future__ import annotations

from collections.abc import Mapping

from .checks import describe
from .params import MODEL_KEYS, ConfigError, coerce

__all__ = ["parameter_set", "validate_parameter_sets"]


def parameter_set(config: Mapping, name: str, substrate: str) -> dict:
    """The values of parameter set `name` for `substrate` (shared values, then per substrate)."""
    sets = config.get("parameter_sets") or {}
    if name not in sets:
        raise ConfigError(f"parameter_set: {name!r} is not under parameter_sets: "
                          f"(known: {', '.join(sets) or 'none'})")
    block = sets[name] or {}
    shared = {k: v for k, v in block.items() if k in MODEL_KEYS}
    own = block.get(substrate) or {}
    return {**shared, **dict(own)}


def validate_parameter_sets(config: Mapping) -> None:
    """Every key a model parameter (type-checked) or a substrate name holding such a mapping."""
    sets = config.get("parameter_sets")
    if sets is None:
        return
    if not isinstance(sets, Mapping):
        raise ConfigError(f"parameter_sets: expected a mapping of name -> parameters, got "
                          f"{describe(sets)}")
    substrates = config.get("substrates") or {}
    for name, block in sets.items():
        where = f"parameter_sets.{name}"
        if not isinstance(block, Mapping) or not block:
            raise ConfigError(f"{where}: expected a non-empty mapping of parameter -> value, got "
                              f"{describe(block)}")
        for key, value in block.items():
            if key in MODEL_KEYS:
                coerce(key, value, f"{where}.")
            elif key in substrates:
                if not isinstance(value, Mapping):
                    raise ConfigError(f"{where}.{key}: expected a mapping of parameter -> value, "
                                      f"got {describe(value)}")
                for k, v in value.items():
                    coerce(k, v, f"{where}.{key}.")
            else:
                raise ConfigError(f"{where}.{key}: neither a model parameter nor a substrate "
                                  f"(substrates: {', '.join(substrates)})")
