"""Parameters: load the YAML config, validate it, resolve one substrate's frozen `Params`.

Config values are parsed with `yaml.safe_load` and type-checked here; nothing is evaluated.
Every error is a `ConfigError` whose one-line message names the key, what was expected and what
was given, raised before any simulation work starts. Units: um, h.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import json
import math
import re
from collections.abc import Mapping
from dataclasses import field, fields
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from ..errors import ConfigError

# --- numbers as a user types them --------------------------------------------------------------

_FRACTION = re.compile(r"^\s*([0-9]+(?:\.[0-9]*)?)\s*/\s*([0-9]+(?:\.[0-9]*)?)\s*$")


def parse_number(value: Any, where: str) -> float:
    """A finite number from an int, a float or a fraction string 'a/b' such as '1/60'.

    The one parser for numbers a user types (config values, --set, --hours, --record, the
    numerics block's time steps). 'a' and 'b' are non-negative decimals; the string is matched,
    never evaluated. Refuses booleans, other strings, b = 0 and non-finite values with a
    ConfigError naming `where`.
    """
    expected = "expected a number or a fraction 'a/b'"
    if isinstance(value, bool):
        raise ConfigError(f"{where}: {expected}, got {value!r}")
    if isinstance(value, (int, float)):
        out = float(value)
    elif isinstance(value, str) and _FRACTION.match(value):
        a, b = (float(g) for g in _FRACTION.match(value).groups())
        if b == 0:
            raise ConfigError(f"{where}: {expected} with b != 0, got {value!r}")
        out = a / b
    elif isinstance(value, str):
        try:  # a decimal typed as text ('2100', '1e-3'): float() parses, never evaluates
            out = float(value.strip())
        except ValueError:
            raise ConfigError(f"{where}: {expected}, got {value!r}") from None
    else:
        raise ConfigError(f"{where}: {expected}, got {value!r}")
    if not math.isfinite(out):
        raise ConfigError(f"{where}: expected a finite number, got {value!r}")
    return out


# --- the parameter set, from the packaged schema -----------------------------------------------

#: The config's JSON schema, shipped in the package (read through importlib.resources, so that an
#: installed package validates a config from any directory). The Snakefile validates against this
#: same file (leadercells.planning.schema.PACKAGE_SCHEMA; workflow/schemas/config.schema.yaml is a
#: symlink to it for readers).
SCHEMA_RESOURCE = "leadercells/data/config.schema.yaml"
#: that file's path (a real file in an editable and in a regular, wheel, install alike)
SCHEMA_FILE = Path(str(resources.files("leadercells").joinpath("data", "config.schema.yaml")))


@functools.lru_cache(maxsize=1)
def packaged_schema() -> dict:
    """The packaged JSON schema, parsed once (shared: do not modify it)."""
    return _yaml_mapping(SCHEMA_FILE.read_text(), SCHEMA_RESOURCE)


def _yaml_mapping(text: str, name: str) -> Any:
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ConfigError(f"config: expected valid YAML in {name!r}, got a parse error: "
                          f"{str(exc).splitlines()[0]}") from None


_KINDS = {"number": float, "integer": int, "boolean": bool, "string": str}


def _resolved(entry: Mapping, defs: Mapping) -> dict:
    """``entry`` with its $ref followed (the entry's own keys win) and a oneOf of a number and a
    fraction string reduced to the number's branch (fractions go through `parse_number`)."""
    out = dict(entry)
    while "$ref" in out:
        target = defs[out.pop("$ref").rsplit("/", 1)[-1]]
        out = {**target, **out}
    if "oneOf" in out:
        numbers = [b for b in out.pop("oneOf") if b.get("type") in ("number", "integer")]
        out = {**numbers[0], **out}
    return out


def _spec(name: str, entry: Mapping, defs: Mapping) -> tuple[str, type, dict, Any]:
    """One parameter's schema entry as (name, type, metadata, default): the metadata its doc,
    group, bounds (min, strict, max) and choices, which `coerce` enforces; ConfigError for an
    entry without a type, a default or a group."""
    e = _resolved(entry, defs)
    where = f"{SCHEMA_RESOURCE}: parameter {name}"
    choices = tuple(e["enum"]) if "enum" in e else None
    if choices:
        kinds = {type(c) for c in choices}
        if len(kinds) != 1 or kinds - {str, int}:
            raise ConfigError(f"{where}: expected an enum of strings or of integers, got {choices}")
        kind = kinds.pop()
    elif e.get("type") in _KINDS:
        kind = _KINDS[e["type"]]
    else:
        raise ConfigError(f"{where}: expected a type (number, integer, boolean) or an enum")
    if "default" not in e or "x-group" not in e:
        raise ConfigError(f"{where}: expected a default: and an x-group:")
    lo, strict = ((e["minimum"], False) if "minimum" in e else
                  (e["exclusiveMinimum"], True) if "exclusiveMinimum" in e else (None, False))
    hi = e.get("maximum")
    if kind is float:
        lo, hi = (None if b is None else float(b) for b in (lo, hi))
    meta = {"doc": e.get("description", ""), "group": e["x-group"], "min": lo, "strict": strict,
            "max": hi, "choices": choices}
    return name, kind, meta, e["default"]


_DEFS = packaged_schema()["$defs"]
#: (name, type, metadata, schema default) of every model parameter: the substrate keys, then the
#: model knobs, in the schema's order
_SPECS = [_spec(name, entry, _DEFS) for name, entry in
          {**_DEFS["substrate_keys"]["properties"], **_DEFS["model_keys"]["properties"]}.items()]

#: The integrators' config names (leadercells.core.integrators.SCHEMES, in this order, as the docs
#: and figures list them): the schema's `scheme` enum.
SCHEME_NAMES = tuple(_DEFS["scheme"]["enum"])
#: parameter -> its allowed values, for the parameters the schema gives an enum
_CHOICES = {name: meta["choices"] for name, kind, meta, _ in _SPECS if kind is str}
#: The parameters a substrate block must set (Table 1 seeding, Table 2): the schema's substrate_keys.
SUBSTRATE_KEYS = tuple(_DEFS["substrate_keys"]["properties"])
#: group -> its parameters, as the schema's `x-group:` sorts them (seeding: the t = 0 sheet;
#: model: the physics; numerics: how a run is integrated and recorded), in the schema's order.
GROUPS: dict[str, tuple[str, ...]] = {}
for _name, _kind, _meta, _ in _SPECS:
    GROUPS[_meta["group"]] = (*GROUPS.get(_meta["group"], ()), _name)
del _name, _kind, _meta


def _default(name: str, kind: type, value: Any) -> Any:
    # the schema's default as a config value would be read (dt: '1/60' -> 1/60 h)
    if kind is float:
        return parse_number(value, f"{SCHEMA_RESOURCE}: {name}.default")
    return value


def _to_json(self) -> str:
    return json.dumps(dataclasses.asdict(self), sort_keys=True)


def _replace(self, **changes) -> Params:
    """These parameters with ``changes`` applied after the type and bound checks (`coerce`)."""
    return resolve_overrides(self, changes)


def _group(self, name: str) -> dict:
    """The values of one group (``GROUPS``: seeding, model, numerics), name -> value."""
    if name not in GROUPS:
        raise ConfigError(f"group: expected one of {', '.join(GROUPS)}, got {name!r}")
    return {k: getattr(self, k) for k in GROUPS[name]}


_DOC = ("All model parameters of one run (Table 1, Table 2 and the knobs of docs/model.md), built "
        "from the packaged schema's substrate_keys and model_keys: one frozen field per entry, "
        "its type, default, bounds and choices the schema's. Units: um, h.\n\nGroups (the "
        "schema's x-group; ``p.group(name)`` gives one as a dict, attribute access is flat, "
        "``p.dt``):\n" + "\n".join(f"    {g}: {', '.join(keys)}" for g, keys in GROUPS.items()))

Params = dataclasses.make_dataclass(
    "Params",
    [(name, kind, field(default=_default(name, kind, value), metadata=meta))
     for name, kind, meta, value in _SPECS],
    frozen=True,
    namespace={"__doc__": _DOC, "__module__": __name__, "to_json": _to_json, "replace": _replace,
               "group": _group})

FIELDS = {f.name: f for f in fields(Params)}
MODEL_KEYS = tuple(FIELDS)
#: Keys an older config may still set, with why they went: refused with that reason.
REMOVED_KEYS = {
    "division_clock": "removed: nothing read it; division is always the Eq 7 clock (probability "
                      "dt/T(rho) per step). Delete the key",
}


def _type_of(name: str) -> type:
    return FIELDS[name].type


def coerce(name: str, value: Any, where: str = "") -> Any:
    """Check and convert one parameter value; raise ConfigError naming the key otherwise."""
    key = f"{where}{name}"
    if name in REMOVED_KEYS:
        raise ConfigError(f"{key}: {REMOVED_KEYS[name]}")
    if name not in FIELDS:
        raise ConfigError(f"{key}: unknown parameter (expected one of: {', '.join(MODEL_KEYS)})")
    kind = _type_of(name)
    meta = FIELDS[name].metadata
    if kind is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{key}: expected true or false, got {value!r}")
    elif kind is int:
        if isinstance(value, bool) or not (isinstance(value, int)
                                           or (isinstance(value, float) and value.is_integer())):
            raise ConfigError(f"{key}: expected an integer, got {value!r}")
        value = int(value)
    elif kind is float:
        value = parse_number(value, key)
    elif kind is str and not isinstance(value, str):
        raise ConfigError(f"{key}: expected one of {', '.join(meta['choices'])}, got {value!r}")
    if meta.get("choices") is not None and value not in meta["choices"]:
        raise ConfigError(f"{key}: expected one of {', '.join(map(str, meta['choices']))}, "
                          f"got {value!r}")
    lo, hi = meta.get("min"), meta.get("max")
    if lo is not None and (value < lo or (meta.get("strict") and value <= lo)):
        rel = ">" if meta.get("strict") else ">="
        raise ConfigError(f"{key}: expected a value {rel} {lo}, got {value!r}")
    if hi is not None and value > hi:
        raise ConfigError(f"{key}: expected a value <= {hi}, got {value!r}")
    return value


def _check_consistency(p: Params) -> Params:
    ratio = p.record_interval / p.dt
    if abs(ratio - round(ratio)) > 1e-6 * max(1.0, ratio) or round(ratio) < 1:
        raise ConfigError(f"record_interval: expected a whole multiple of dt = {p.dt!r} h, "
                          f"got {p.record_interval!r} h")
    return p


def resolve_overrides(base: Params, overrides: Mapping[str, Any], where: str = "") -> Params:
    """`base` with `overrides` applied after type checks."""
    changes = {k: coerce(k, v, where) for k, v in dict(overrides).items()}
    return _check_consistency(dataclasses.replace(base, **changes))


# --- config files --------------------------------------------------------------------------------

#: The config's top-level keys: the schema's properties (a new study's block is a new property
#: there, and nothing here changes).
TOP_KEYS = tuple(packaged_schema()["properties"])
#: The packaged defaults (model, substrates and analysis blocks), read through importlib.resources
#: so that `leadercells simulate` works from any directory. config/config.yaml repeats these blocks
#: for the workflow; tests/config/test_params.py asserts that they are equal.
DEFAULT_CONFIG = "leadercells/data/config.yaml"


def default_config() -> dict:
    """The packaged default config (a fresh dict on every call; the file is parsed once)."""
    return copy.deepcopy(_packaged_config())


@functools.lru_cache(maxsize=1)
def _packaged_config() -> dict:
    text = resources.files("leadercells").joinpath("data", "config.yaml").read_text()
    return _yaml_mapping(text, DEFAULT_CONFIG)


def load_config(path: str | Path | Mapping | None = None) -> dict:
    """Read and validate a config file, or the packaged defaults for None (or pass a dict through
    validation). Returns a dict."""
    if path is None:
        cfg = default_config()
    elif isinstance(path, Mapping):
        cfg = dict(path)
    else:
        p = Path(path)
        if not p.is_file():
            raise ConfigError(f"config: expected an existing YAML file, got {str(p)!r} (not found)")
        cfg = _yaml_mapping(p.read_text(), str(p))
    if not isinstance(cfg, dict):
        raise ConfigError(f"config: expected a mapping at the top level, got {type(cfg).__name__}")
    unknown = set(cfg) - set(TOP_KEYS)
    if unknown:
        raise ConfigError(f"{sorted(unknown)[0]}: unknown top-level key (expected one of "
                          f"{', '.join(TOP_KEYS)})")
    model = cfg.get("model") or {}
    if not isinstance(model, dict):
        raise ConfigError(f"model: expected a mapping of parameters, got {model!r}")
    for k, v in model.items():
        coerce(k, v, "model.")
    subs = cfg.get("substrates")
    if not isinstance(subs, dict) or not subs:
        raise ConfigError(f"substrates: expected a mapping of substrate blocks, got {subs!r}")
    for name, block in subs.items():
        if not isinstance(block, dict):
            raise ConfigError(f"substrates.{name}: expected a mapping, got {block!r}")
        for k, v in block.items():
            coerce(k, v, f"substrates.{name}.")
    return cfg


def resolve_params(config: Mapping | str | Path | None, substrate: str,
                   overrides: Mapping[str, Any] | None = None) -> Params:
    """Params of `substrate`: dataclass defaults < config `model:` < substrate block < overrides."""
    cfg = load_config(config) if not isinstance(config, dict) else config
    subs = cfg.get("substrates") or {}
    if substrate not in subs:
        raise ConfigError(f"substrate: expected one of {', '.join(map(str, subs))}, "
                          f"got {substrate!r}")
    p = resolve_overrides(Params(), cfg.get("model") or {}, "model.")
    p = resolve_overrides(p, subs[substrate], f"substrates.{substrate}.")
    return resolve_overrides(p, overrides or {}, "")


def parse_set(items: list[str] | None) -> dict:
    """Parse `KEY=VALUE` strings (command-line --set) with yaml.safe_load, then type-check
    (`coerce`: numbers go through `parse_number`, so `dt=1/24` is 1/24 h)."""
    out: dict[str, Any] = {}
    for item in items or []:
        if "=" not in item:
            raise ConfigError(f"--set: expected KEY=VALUE, got {item!r}")
        key, raw = item.split("=", 1)
        key = key.strip()
        try:
            value = yaml.safe_load(raw)
        except yaml.YAMLError:
            raise ConfigError(f"{key}: expected a YAML scalar, got {raw!r}") from None
        out[key] = coerce(key, value)
    return out

