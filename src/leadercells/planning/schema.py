"""The config's JSON Schema (src/leadercells/data/config.schema.yaml, shipped in the package and
read through importlib.resources: the one statement of every key, type, bound, enum and default;
the Snakefile validates against the same file, ``PACKAGE_SCHEMA``) as the package checks it: the
whole config (``check_schema``) or one block at a path (``check_block``, for a study that validates
its block before any work), each error as a ConfigError that names the key, what was expected and
what was given."""

from __future__ import annotations

import functools
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from ..config.checks import describe
from ..config.params import SCHEMA_FILE, packaged_schema
from ..errors import ConfigError

#: where a checkout keeps a link to the schema for its readers (a symlink to the packaged file)
SCHEMA_IN_CHECKOUT = Path("workflow") / "schemas" / "config.schema.yaml"
#: the packaged schema's file (``config.params.SCHEMA_FILE``), the one the package reads and the
#: Snakefile validates with (``validate(config, str(PACKAGE_SCHEMA), set_default=False)``)
PACKAGE_SCHEMA = SCHEMA_FILE


def load_schema(path: str | Path = PACKAGE_SCHEMA) -> dict:
    """The schema at ``path`` (the packaged one by default, parsed once); ConfigError if there is
    none."""
    if Path(path) == PACKAGE_SCHEMA:
        return packaged_schema()
    return _load_file(str(path))


@functools.lru_cache(maxsize=4)
def _load_file(path: str) -> dict:
    p = Path(path)
    if not p.is_file():
        raise ConfigError(f"config: expected a JSON schema file, got {str(p)!r} (not found)")
    return yaml.safe_load(p.read_text())


def result_folders(schema: Mapping | None = None) -> tuple[str, ...]:
    """The results/ folders the config's studies write, as their schema blocks declare them
    (``x-results:``, names or shell patterns such as ``robustness_*``), in the schema's order."""
    root = packaged_schema() if schema is None else schema
    return tuple(name for block in root["properties"].values()
                 for name in block.get("x-results", ()))


def _bound(schema: Mapping) -> str:
    lo = ((">= ", schema["minimum"]) if "minimum" in schema else
          ("> ", schema["exclusiveMinimum"]) if "exclusiveMinimum" in schema else None)
    hi = (("<= ", schema["maximum"]) if "maximum" in schema else
          ("< ", schema["exclusiveMaximum"]) if "exclusiveMaximum" in schema else None)
    if lo and hi:
        left = "[" if lo[0] == ">= " else "("
        right = "]" if hi[0] == "<= " else ")"
        return f" in {left}{lo[1]}, {hi[1]}{right}"
    if lo:
        return f" {lo[0]}{lo[1]}"
    if hi:
        return f" {hi[0]}{hi[1]}"
    return ""


_ARTICLE = {"integer": "an integer", "number": "a number", "string": "a string",
            "boolean": "true or false", "object": "a mapping", "array": "a list", "null": "null"}


def expected(schema: Mapping) -> str:
    """What ``schema`` asks for, in words: 'an integer >= 2', 'a number in (0, 1)', 'one of
    tpe, nsga2, cmaes', 'a list of at least 1 item'."""
    if "const" in schema:
        return repr(schema["const"])
    if "enum" in schema:
        return "one of " + ", ".join(map(str, schema["enum"]))
    kinds = schema.get("type")
    kinds = [kinds] if isinstance(kinds, str) else list(kinds or [])
    if not kinds:
        for key in ("oneOf", "anyOf"):
            if key in schema:
                return " or ".join(expected(s) for s in schema[key])
        return "a valid value"
    words = " or ".join(_ARTICLE.get(k, k) for k in kinds)
    if set(kinds) & {"integer", "number"}:
        words += _bound(schema)
        if "multipleOf" in schema:
            words += f", a multiple of {schema['multipleOf']}"
    if "array" in kinds:
        lo, hi = schema.get("minItems"), schema.get("maxItems")
        if lo == 1 and hi is None:
            words = words.replace("a list", "a non-empty list")
        elif lo is not None and lo == hi:
            words += f" of {lo} item{'s' * (lo != 1)}"
        elif lo is not None:
            words += f" of at least {lo} item{'s' * (lo != 1)}"
        elif hi is not None:
            words += f" of at most {hi} items"
        if schema.get("uniqueItems"):
            words += ", each distinct"
    if "object" in kinds and "minProperties" in schema:
        words += f" with at least {schema['minProperties']} key{'s' * (schema['minProperties'] != 1)}"
    if "string" in kinds and "pattern" in schema:
        words += f" matching {schema['pattern']}"
    return words


def _message(error, where: str) -> str:
    prefix = f"{where}." if where else ""
    if error.validator in ("additionalProperties", "unevaluatedProperties"):
        allowed = sorted(error.schema.get("properties") or {})
        extra = sorted(set(error.instance) - set(allowed))
        return (f"{prefix}{extra[0] if extra else '?'}: unknown key"
                + (f" (allowed: {', '.join(allowed)})" if allowed else ""))
    if error.validator == "required":
        missing = [k for k in error.validator_value if k not in error.instance]
        return f"{prefix}{missing[0]}: missing (required: {', '.join(error.validator_value)})"
    if error.validator == "propertyNames":
        return f"{where or 'config'}: {error.message}"
    if error.validator in ("type", "minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum",
                           "enum", "const", "multipleOf", "minItems", "maxItems", "uniqueItems",
                           "minProperties", "oneOf", "anyOf", "pattern"):
        return f"{where or 'config'}: expected {expected(error.schema)}, got {describe(error.instance)}"
    return f"{where or 'config'}: {error.message}"


def _raise_first(instance: Any, schema: Mapping, prefix: tuple[str, ...]) -> None:
    import jsonschema

    validator = jsonschema.Draft202012Validator(schema)
    error = jsonschema.exceptions.best_match(validator.iter_errors(instance))
    if error is not None:
        where = ".".join([*prefix, *(str(p) for p in error.absolute_path)])
        raise ConfigError(_message(error, where))


def check_schema(config: Mapping, schema: str | Path = PACKAGE_SCHEMA) -> None:
    """The whole config against the schema: ConfigError for the most relevant error, as
    `key.path: what is wrong` (an unknown key and a missing one by name; a bad value as
    `expected <what the schema says>, got <value> (<type>)`)."""
    _raise_first(dict(config), load_schema(schema), ())


def sub_schema(*path: str, schema: str | Path = PACKAGE_SCHEMA) -> dict:
    """The schema of the block at ``path`` (e.g. 'analysis', 'events'), with the root's $defs."""
    root = load_schema(schema)
    node = root
    for key in path:
        node = node["properties"][key]
    return {"$defs": root.get("$defs", {}), **node}


def check_block(value: Any, *path: str, schema: str | Path = PACKAGE_SCHEMA) -> None:
    """``value``, the config block at ``path`` (e.g. ``check_block(config["robustness"],
    "robustness")``), against its part of the schema; ConfigError naming `path.key`."""
    _raise_first(value, sub_schema(*path, schema=schema), tuple(path))


def check_blocks(config: Mapping, *names: str, schema: str | Path = PACKAGE_SCHEMA) -> None:
    """Each top-level block of ``names`` that the config has, against its part of the schema."""
    for name in names:
        if config.get(name) is not None:
            check_block(config[name], name, schema=schema)
