"""Checking a config before any work: its structure against the one JSON schema
(the packaged src/leadercells/data/config.schema.yaml, the file the Snakefile validates with), then what a schema
cannot see: parameter names and types (``leadercells.config.params``), substrates that exist, hours that
cover the measurements, levels that can go into file names, reserved experiment names.

``check_schema(config, schema)`` raises ConfigError naming the key of the first structural error;
``validate_experiments(config, schema=None)`` checks the experiments (``schema``: a schema path to
check the structure first; None when the caller has, as the Snakefile does).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from ..config.levels import format_level
from ..config.params import MODEL_KEYS, ConfigError, resolve_params
from .experiments import RESERVED_NAMES, SAFE_LEVEL, grid_points, reserved_name, substrates_of
from .schema import check_schema as _check_schema


def check_schema(config: Mapping, schema: str | Path) -> None:
    """The config's structure against the JSON schema at ``schema`` (``leadercells.planning.schema``):
    ConfigError for the most relevant error, as `key.path: what is wrong`."""
    _check_schema(config, schema)


def _check_names(exp: str, block: Mapping, substrates: Mapping, measure_time: float) -> None:
    where = f"experiments.{exp}"
    if reserved_name(exp):
        raise ConfigError(f"{where}: the experiment name {exp!r} is taken by results/{exp}/ "
                          f"(reserved: {', '.join(RESERVED_NAMES)})")
    for s in substrates_of(block):
        if s not in substrates:
            raise ConfigError(f"{where}.substrate: {s!r} is not under substrates: "
                              f"(known: {', '.join(substrates) or 'none'})")
    if float(block["hours"]) < measure_time:
        raise ConfigError(f"{where}.hours: {block['hours']} h is shorter than analysis.measure_time = "
                          f"{measure_time} h, which the measurements read")


def _check_overrides(exp: str, block: Mapping) -> None:
    where = f"experiments.{exp}"
    fixed = block.get("set") or {}
    grid = block.get("grid") or {}
    for part, keys in (("set", fixed), ("grid", grid)):
        for key in keys:
            if key not in MODEL_KEYS:
                raise ConfigError(f"{where}.{part}.{key}: {key!r} is not a model parameter "
                                  "(see leadercells.config.params.MODEL_KEYS)")
    for key, levels in grid.items():
        if key in fixed:
            raise ConfigError(f"{where}.grid.{key}: {key!r} is both in set: and in grid:")
        for level in levels:
            if not SAFE_LEVEL.match(format_level(level)):
                raise ConfigError(f"{where}.grid.{key}: level {level!r} cannot go into a file "
                                  f"name (allowed characters: {SAFE_LEVEL.pattern})")
        shown = [format_level(v) for v in levels]
        if len(set(shown)) != len(shown):
            raise ConfigError(f"{where}.grid.{key}: levels repeat once written as names: {shown}")


def validate_experiments(config: Mapping, schema: str | Path | None = None) -> None:
    """Check every experiment block; raise `leadercells.ConfigError` naming the offending key.

    With ``schema`` (a path), the whole config's structure first (``check_schema``). Then: reserved
    names, substrates that exist, hours >= analysis.measure_time, every `set:`/`grid:` key in
    `leadercells.config.params.MODEL_KEYS`, levels that make file names, and every substrate x grid
    combination through `leadercells.resolve_params`, which type-checks the values (a string level
    for a numeric parameter fails here, before any job starts).
    """
    if schema is not None:
        check_schema(config, schema)
    experiments = config.get("experiments")
    if not isinstance(experiments, Mapping) or not experiments:
        raise ConfigError("experiments: expected a non-empty mapping of experiment name -> block")
    substrates = config.get("substrates") or {}
    measure_time = float(config["analysis"]["measure_time"])
    for exp, block in experiments.items():
        _check_names(exp, block, substrates, measure_time)
        _check_overrides(exp, block)
        fixed = dict(block.get("set") or {})
        for substrate in substrates_of(block):
            for point in grid_points(block):
                try:
                    resolve_params(config, substrate, {**fixed, **point})
                except ConfigError as err:
                    # resolve_params names the offending parameter first: "beta: expected ..."
                    key = str(err).split(":", 1)[0]
                    part = "grid" if key in point else "set" if key in fixed else None
                    where = ", ".join([f"substrate {substrate}"]
                                      + [f"{k}={v!r}" for k, v in point.items()])
                    prefix = f"experiments.{exp}" + (f".{part}.{key}" if part else "")
                    raise ConfigError(f"{prefix} ({where}): {err}") from err
