"""A config overlay file: what `snakemake --configfile` merges over config/config.yaml (as
config/calibrated.yaml: per-substrate values under `substrates:`, an experiment's `set:` under
`experiments:`, values for every substrate under `model:`). Read here once, for every study that
lays one over the config: the calibration's start, the finger search's base set, the robustness
overlays and the finger sets; each then checks the keys and values it reads itself."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from ..errors import ConfigError
from .checks import check_keys, describe

__all__ = ["SECTIONS", "read_overlay"]

#: the sections an overlay may hold, and the form each is read into
SECTIONS = ("substrates", "experiments", "model")


def read_overlay(path, where: str, allowed: Sequence[str] | None = None,
                 required: Sequence[str] = ("substrates",)) -> dict:
    """The overlay file at `path` (``yaml.safe_load``: parsed, never evaluated) as
    {"substrates": {substrate: {parameter: value}}, "experiments": {name: {key: value}},
    "model": {parameter: value}, and any other key as it is}, a section {} where absent or
    empty.

    ConfigError naming `where` before anything is read from it: the path not a non-empty string;
    the file missing, unreadable or not YAML; not a mapping; a key outside `allowed` (None: any
    key), a `required` key absent (``config.checks.check_keys``, naming `where (path).key`); a
    section or a substrate's block that is not a mapping."""
    import yaml

    if not isinstance(path, str) or not path:
        raise ConfigError(f"{where}: expected the path of a config overlay file, got {describe(path)}")
    try:
        with open(path) as fh:
            data = yaml.safe_load(fh)
    except OSError as err:
        raise ConfigError(f"{where}: cannot read {path}: {err.strerror}") from None
    except yaml.YAMLError as err:
        raise ConfigError(f"{where}: cannot read {path}: not YAML ({err})") from None
    if not isinstance(data, Mapping) or not data:
        raise ConfigError(f"{where}: {path} holds {describe(data)}, expected a mapping of "
                          f"{', '.join(allowed or SECTIONS)}")
    inside = f"{where} ({path})"
    check_keys(data, inside, list(allowed) if allowed is not None else list(data), required)
    out = dict(data)
    for key in SECTIONS:
        block = data.get(key) or {}
        if not isinstance(block, Mapping):
            raise ConfigError(f"{inside}: {key}: expected a mapping, got {describe(block)}")
        if key == "model":
            out[key] = dict(block)
            continue
        for name, values in block.items():
            if values is not None and not isinstance(values, Mapping):
                raise ConfigError(f"{inside}: {key}.{name}: expected a mapping, got {describe(values)}")
        out[key] = {name: dict(values or {})
                    for name, values in block.items()}
    return out
