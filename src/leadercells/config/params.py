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
from dataclasses import dataclass, field, fields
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


# --- the parameter set -------------------------------------------------------------------------

#: The integrators' config names (leadercells.core.integrators.SCHEMES, in this order, as the docs
#: and figures list them).
SCHEME_NAMES = ("exponential", "euler_maruyama", "heun")

_CHOICES = {
    "neighbours": ("sectors", "delaunay"),
    "sector_frame": ("lab", "velocity", "random"),
    "cable_direction": ("outward", "inward"),
    "curvature_method": ("circle", "tangent"),
    "integrator": SCHEME_NAMES,
    "density_method": ("grid", "pairs"),
    "border_method": ("band", "full"),
}


def _f(default, doc, minimum=None, strict_min=False, maximum=None):
    return field(default=default, metadata={"doc": doc, "min": minimum, "strict": strict_min,
                                            "max": maximum})


@dataclass(frozen=True)
class Params:
    """All model parameters of one run (Table 1, Table 2 and the knobs of docs/model.md).
    Units: um, h."""

    # Table 1: seeding
    diameter: float = _f(354.0, "um, diameter of the seeded disc", 0.0, True)
    n_cells: int = _f(406, "cells seeded at t = 0", 1)
    # Table 2: pair force (Eq 2)
    U0: float = _f(660.0, "1/h^2, short-range repulsion strength")
    A0: float = _f(7.0, "um, short-range repulsion length", 0.0, True)
    U1: float = _f(3.0, "1/h^2, linear attraction strength")
    A1: float = _f(2.0, "um, linear attraction onset")
    U2: float = _f(2.0, "um/h^2, exponential repulsion strength")
    A2: float = _f(25.0, "um, exponential repulsion length", 0.0, True)
    U3: float = _f(0.6, "1/(um h^2), quadratic attraction strength")
    A3: float = _f(10.0, "um, quadratic attraction onset")
    # Table 2: bulk dynamics
    alpha: float = _f(21.3, "1/h, substrate friction", 0.0)
    tau: float = _f(1.39, "h, noise correlation time (Eq 4)", 0.0, True)
    beta: float = _f(50.0, "1/h, Vicsek alignment strength", 0.0)
    T0: float = _f(28.0, "h, division time at zero density (Eq 7)", 0.0, True)
    kappa: float = _f(2.5, "um^4/h^2, bending modulus (Eq 5)", 0.0)
    Fcable: float = _f(800.0, "um/h^2, acto-myosin cable force on concave border", 0.0)
    Fmax: float = _f(1900.0, "um/h^2, maximal motility force (Eq 6)", 0.0)
    Hmax: float = _f(0.045, "1/um, curvature of full motility and of a leader", 0.0, True)
    sigma0: float = _f(250.0, "um/h^(3/2), noise amplitude at rho = rho0 (Eq 3)", 0.0)
    sigma1: float = _f(400.0, "um/h^(3/2), noise amplitude at rho = 0 (Eq 3)", 0.0)
    rho0: float = _f(0.004, "1/um^2, reference (seeding) density", 0.0, True)
    sigma_G: float = _f(35.0, "um, width of the Gaussian density kernel", 0.0, True)
    # the choices the paper leaves open (docs/model.md section 11)
    neighbours: str = _f("sectors", "sectors | delaunay")
    sector_frame: str = _f("random", "lab | velocity | random: where each cell's sectors start (random: docs/reproduction.md)")
    r_cut: float = _f(45.0, "um, neighbour cutoff", 0.0, True)
    symmetric: bool = _f(True, "symmetrise the sector-neighbour relation (true: docs/reproduction.md)")
    u1_sign: int = _f(-1, "-1 (U1 attractive, default) or +1 (Eq 2 as printed)")
    F0: float = _f(0.0, "um/h^2, Eq 6 force where H > 0")
    cable_direction: str = _f("outward", "outward | inward")
    cable_flat_eps: float = _f(0.0, "1/um, cable also acts where |H| < eps", 0.0)
    curvature_method: str = _f("circle", "circle | tangent")
    curvature_stencil: int = _f(1, "loop cells each side in the curvature stencil", 1)
    curvature_smoothing: int = _f(0, "moving-average width over loop cells (0 = none)", 0)
    bending: bool = _f(True, "include the Eq 5 bending force")
    border_edge_max: float = _f(45.0, "um, alpha-shape edge length for the border", 0.0, True)
    division_distance: float = _f(5.0, "um, separation of two daughters", 0.0, True)
    clip_density_ratio: bool = _f(False, "clip rho/rho0 to [0, 1] in sigma(rho)")
    dt: float = _f(1.0 / 60.0, "h, time step", 0.0, True)
    integrator: str = _f("exponential", "exponential | euler_maruyama | heun")
    record_interval: float = _f(1.0 / 12.0, "h, interval of recorded frames and summaries", 0.0, True)
    checkpoint_interval: float = _f(1.0, "h between the checkpoints a run file keeps (0 = none)", 0.0)
    max_step_fraction: float = _f(0.5, "guard: max per-step displacement / spacing", 0.0, True)
    density_method: str = _f("grid", "grid (CIC + Gaussian filter) | pairs (exact sum)")
    density_grid: float = _f(8.0, "um, grid spacing of density_method grid", 0.0, True)
    density_interval: int = _f(20, "steps between density refreshes", 1)
    border_interval: int = _f(5, "steps between alpha-shape border refreshes", 1)
    border_method: str = _f("band", "band (triangulate the cells near an edge) | full")
    neighbour_skin: float = _f(5.0, "um, Verlet skin of the candidate pair list", 0.0)
    seed_min_distance: float = _f(0.75, "RSA minimum distance / hexagonal spacing", 0.0, True, 0.9)
    seed_relax_time: float = _f(0.0, "h, relaxation under F_int and friction after seeding", 0.0)

    def to_json(self) -> str:
        return json.dumps(dataclasses.asdict(self), sort_keys=True)

    def replace(self, **changes) -> Params:
        return resolve_overrides(self, changes)


FIELDS = {f.name: f for f in fields(Params)}
SUBSTRATE_KEYS = ("diameter", "n_cells", "U0", "A0", "U1", "A1", "U2", "A2", "U3", "A3", "alpha",
                  "tau", "beta", "T0", "kappa", "Fcable", "Fmax", "Hmax", "sigma0", "sigma1",
                  "rho0", "sigma_G")
MODEL_KEYS = tuple(FIELDS)
#: Keys an older config may still set, with why they went: refused with that reason.
REMOVED_KEYS = {
    "division_clock": "removed: nothing read it; division is always the Eq 7 clock (probability "
                      "dt/T(rho) per step). Delete the key",
}
_TYPES = {"float": float, "int": int, "bool": bool, "str": str}


def _type_of(name: str) -> type:
    return _TYPES[FIELDS[name].type] if isinstance(FIELDS[name].type, str) else FIELDS[name].type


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
    elif kind is str:
        if not isinstance(value, str) or value not in _CHOICES[name]:
            raise ConfigError(f"{key}: expected one of {', '.join(_CHOICES[name])}, got {value!r}")
    lo, hi = meta.get("min"), meta.get("max")
    if lo is not None and (value < lo or (meta.get("strict") and value <= lo)):
        rel = ">" if meta.get("strict") else ">="
        raise ConfigError(f"{key}: expected a value {rel} {lo}, got {value!r}")
    if hi is not None and value > hi:
        raise ConfigError(f"{key}: expected a value <= {hi}, got {value!r}")
    if name == "u1_sign" and value not in (-1, 1):
        raise ConfigError(f"{key}: expected -1 or +1, got {value!r}")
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

TOP_KEYS = ("model", "substrates", "analysis", "experiments", "numerics", "variants", "videos",
            "seed_ranges", "parameter_sets", "sensitivity", "calibration", "robustness", "leaders")
#: The packaged defaults (model, substrates and analysis blocks), read through importlib.resources
#: so that `leadercells simulate` works from any directory. config/config.yaml repeats these blocks
#: for the workflow; tests/test_params.py asserts that they are equal.
DEFAULT_CONFIG = "leadercells/data/config.yaml"


def _yaml_mapping(text: str, name: str) -> Any:
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ConfigError(f"config: expected valid YAML in {name!r}, got a parse error: "
                          f"{str(exc).splitlines()[0]}") from None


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

