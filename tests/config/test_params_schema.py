"""The packaged schema is the one statement of the model's parameters: Params has exactly its
entries, with their types, defaults, bounds and choices; coerce refuses what the schema refuses
(a value just outside each bound, a value outside each enum, a value of the wrong type) with a
ConfigError naming the key, and accepts the bound itself where the schema does; the workflow's
config, the packaged defaults and the schema agree; the checkout's workflow/schemas/ file is the
packaged one."""

import math
import tomllib
from pathlib import Path

import pytest
import yaml

from leadercells.config import params
from leadercells.config.params import (
    FIELDS,
    GROUPS,
    MODEL_KEYS,
    SUBSTRATE_KEYS,
    TOP_KEYS,
    ConfigError,
    Params,
    coerce,
    default_config,
    packaged_schema,
)
from leadercells.planning.schema import (
    PACKAGE_SCHEMA,
    SCHEMA_IN_CHECKOUT,
    check_block,
    check_schema,
)

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = packaged_schema()
DEFS = SCHEMA["$defs"]
ENTRIES = {**DEFS["substrate_keys"]["properties"], **DEFS["model_keys"]["properties"]}


def _resolved(name):
    """The entry with its $ref followed and a number-or-fraction oneOf reduced to the number."""
    e = dict(ENTRIES[name])
    while "$ref" in e:
        e = {**DEFS[e.pop("$ref").split("/")[-1]], **e}
    if "oneOf" in e:
        e = {**next(b for b in e.pop("oneOf") if b.get("type") == "number"), **e}
    return e


def test_every_field_has_a_schema_entry_and_every_entry_a_field():
    assert list(FIELDS) == list(ENTRIES) == list(MODEL_KEYS)
    assert SUBSTRATE_KEYS == tuple(DEFS["substrate_keys"]["properties"])
    # a substrate block must set every substrate key, and nothing else is required of it
    block = SCHEMA["properties"]["substrates"]["additionalProperties"]
    assert block["required"] == list(SUBSTRATE_KEYS)
    assert TOP_KEYS == tuple(SCHEMA["properties"])


def test_every_entry_states_type_default_group_and_description():
    for name in ENTRIES:
        e = _resolved(name)
        assert "enum" in e or e.get("type") in ("number", "integer", "boolean"), name
        assert {"default", "x-group", "description"} <= set(ENTRIES[name]), name
    assert sorted(k for g in GROUPS.values() for k in g) == sorted(MODEL_KEYS)
    assert set(GROUPS) == {"model", "numerics", "seeding"}
    for group, keys in GROUPS.items():
        assert f"{group}: {', '.join(keys)}" in Params.__doc__


def test_defaults_are_the_schemas_and_pass_their_own_checks():
    p = Params()
    for name, f in FIELDS.items():
        default = ENTRIES[name]["default"]
        assert coerce(name, default) == getattr(p, name) == f.default, name
        assert type(getattr(p, name)) is f.type, name
    assert p.dt == 1 / 60 and p.record_interval == 1 / 12


def test_field_types_bounds_and_choices_are_the_schemas():
    kinds = {"number": float, "integer": int, "boolean": bool}
    for name, f in FIELDS.items():
        e = _resolved(name)
        if "enum" in e:
            assert f.metadata["choices"] == tuple(e["enum"]), name
            assert f.type is type(e["enum"][0]), name
        else:
            assert f.type is kinds[e["type"]], name
        lo = e.get("minimum", e.get("exclusiveMinimum"))
        assert f.metadata["min"] == lo and f.metadata["max"] == e.get("maximum"), name
        assert f.metadata["strict"] == ("exclusiveMinimum" in e), name


def _substrate_block(name, value):
    block = dict(default_config()["substrates"]["33kPa"])
    block[name] = value
    return {"33kPa": block}


def _schema_refuses(name, value):
    """The schema's own verdict on ``value`` for parameter ``name``, in the block it lives in."""
    try:
        if name in SUBSTRATE_KEYS:
            check_block(_substrate_block(name, value), "substrates")
        else:
            check_block({name: value}, "model")
    except ConfigError as err:
        return str(err)
    return None


def _outside(name):
    """(value, why) pairs just outside each bound and choice of the entry, and of its type."""
    e = _resolved(name)
    out = []
    if "enum" in e:
        out.append(("nope", "enum") if isinstance(e["enum"][0], str) else (2, "enum"))
        out.append((True, "type"))
        return out
    if "minimum" in e:
        out.append((math.nextafter(float(e["minimum"]), -math.inf), "minimum"))
    if "exclusiveMinimum" in e:
        out.append((float(e["exclusiveMinimum"]), "exclusiveMinimum"))
    if "maximum" in e:
        out.append((math.nextafter(float(e["maximum"]), math.inf), "maximum"))
    if e["type"] == "integer":
        out += [(1.5, "type"), (True, "type")]
        if "minimum" in e:
            out.append((e["minimum"] - 1, "minimum"))
    elif e["type"] == "number":
        out += [("many", "type"), (False, "type")]
    else:
        out += [(1, "type"), ("yes", "type")]
    return out


CASES = [(name, value, why) for name in ENTRIES for value, why in _outside(name)]


@pytest.mark.parametrize("name,value,why", CASES, ids=[f"{n}-{w}-{v!r}" for n, v, w in CASES])
def test_a_value_the_schema_refuses_coerce_refuses_naming_the_key(name, value, why):
    assert _schema_refuses(name, value), (name, value, "the schema takes it")
    with pytest.raises(ConfigError, match=rf"^model\.{name}: expected"):
        coerce(name, value, "model.")


def test_every_bound_and_choice_is_met_by_a_case():
    bounded = {n for n in ENTRIES if {"minimum", "exclusiveMinimum", "maximum", "enum"} & set(_resolved(n))}
    assert bounded == {n for n, _, w in CASES if w != "type"}
    # the bounds settled by physics (config/README.md): magnitudes and moduli, and the seeding
    for name in ("Fcable", "Fmax", "kappa", "sigma0", "sigma1"):
        assert _resolved(name)["minimum"] == 0
    assert _resolved("seed_min_distance")["maximum"] == 0.9


@pytest.mark.parametrize("name", list(ENTRIES))
def test_the_bound_itself_and_the_default_pass_where_the_schema_takes_them(name):
    e = _resolved(name)
    values = [ENTRIES[name]["default"]]
    values += [e[k] for k in ("minimum", "maximum") if k in e]
    values += list(e.get("enum", []))
    for value in values:
        assert _schema_refuses(name, value) is None, (name, value)
        coerce(name, value)


def test_workflow_config_packaged_defaults_and_schema_agree():
    workflow = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    packaged = yaml.safe_load((ROOT / "src" / "leadercells" / "data" / "config.yaml").read_text())
    for key in packaged:
        assert packaged[key] == workflow[key], key
    check_schema(workflow)
    check_schema({**packaged, "experiments": workflow["experiments"]})
    params.load_config(workflow)
    for block in (workflow["model"], *workflow["substrates"].values()):
        for k, v in block.items():
            coerce(k, v)


def test_the_checkouts_schema_is_the_packaged_file_and_the_package_ships_it():
    link = ROOT / SCHEMA_IN_CHECKOUT
    assert link.is_symlink() and link.resolve() == (ROOT / "src/leadercells/data/config.schema.yaml")
    assert PACKAGE_SCHEMA.read_bytes() == link.read_bytes()
    shipped = tomllib.loads((ROOT / "pyproject.toml").read_text())
    data = shipped["tool"]["setuptools"]["package-data"]["leadercells"]
    assert "data/config.schema.yaml" in data and "data/config.yaml" in data
    for name in data:
        assert (ROOT / "src" / "leadercells" / name).is_file(), name
    assert 'validate(config, str(PACKAGE_SCHEMA), set_default=False)' in (ROOT / "Snakefile").read_text()
