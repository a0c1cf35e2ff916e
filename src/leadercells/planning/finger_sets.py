"""The parameter sets the finger measure runs on (workflow/rules/fingers.smk; docs/morphology.md,
"Fingers on the shipped sets" and "Fingers on the held-out seeds").

The config's `fingers:` block (``finger_settings``) names the seeds (`seeds`: the default target
`fingers`, seeds 0 .. seeds-1 of `seed_ranges.verdict.experiments`, as the experiments;
`heldout_seeds`: the target `fingers_heldout`, that many seeds from the first of
`seed_ranges.verdict.robustness`, 1000-1023 by default, the robustness study's), the run length and
frames, and the extra sets measured beside the three built-in ones (``BUILTIN``: Table 2, the
calibrated set config/calibrated.yaml, the parent model `parameter_sets.parent`):

    fingers:
      sets:
        searched: {overlay: config/searched.yaml}      # a config overlay (substrates:, model:)
        extension: {parameter_set: extension}          # a set of parameter_sets:

An overlay file holds `substrates:` (substrate -> model values, as config/calibrated.yaml) and/or
`model:` (values for every substrate; the per-substrate values win); its `experiments:` (the
sweeps' values, as config/calibrated.yaml has) is not read: the finger runs are substrate runs. ``set_overrides`` gives the
model overrides of one set on one substrate (what ``leadercells.simulate`` takes), ``set_overlay``
what the held-out ledger's parameter_set hash reads. This module reads the config and the overlay
files only.
"""

from __future__ import annotations

import re
from collections.abc import Mapping

from ..config.checks import describe
from ..config.overlays import read_overlay
from ..config.parameter_sets import parameter_set
from ..config.params import MODEL_KEYS, ConfigError, resolve_params
from .seeds import check_held_out, verdict_ranges

__all__ = ["BUILTIN", "CALIBRATED", "DEFAULTS", "LOOKS", "finger_settings", "finger_sets",
           "heldout_seeds", "look_seeds", "overlay_files", "run_paths", "set_overlay",
           "set_overrides"]

#: the sets every finger target measures, in figure order
BUILTIN = ("table2", "calibrated", "parent")
#: the calibrated set's overlay (the shipped calibration)
CALIBRATED = "config/calibrated.yaml"
#: the `fingers:` block's defaults
DEFAULTS = {"seeds": 6, "heldout_seeds": 24, "hours": 24.0, "times": [16.0, 24.0], "sets": {}}
#: the workflow's looks (the folder under results/) -> which seeds they run
LOOKS = {"morphology": "default seeds", "fingers_heldout": "held-out seeds"}
#: an overlay's keys (experiments: the sweeps' own values, which the substrate runs do not read)
OVERLAY_KEYS = ("substrates", "model", "experiments")
#: a set's name: it is part of the run files' names (<set>_<substrate>_seed<seed>.nc)
NAME = re.compile(r"[a-z0-9]+")


def finger_settings(config: Mapping) -> dict:
    """The `fingers:` block over ``DEFAULTS``, checked: ConfigError naming the key, expected and
    given (every extra set's name, kind and target; the times within the run)."""
    block = config.get("fingers") or {}
    if not isinstance(block, Mapping):
        raise ConfigError(f"fingers: expected a mapping, got {describe(block)}")
    unknown = sorted(set(block) - set(DEFAULTS))
    if unknown:
        raise ConfigError(f"fingers.{unknown[0]}: not a key of fingers: (known: {', '.join(DEFAULTS)})")
    out = {**DEFAULTS, **block}
    for key in ("seeds", "heldout_seeds"):
        v = out[key]
        if isinstance(v, bool) or not isinstance(v, int) or v < 1:
            raise ConfigError(f"fingers.{key}: expected a whole number of seeds >= 1, got {v!r}")
    hours = out["hours"]
    if isinstance(hours, bool) or not isinstance(hours, (int, float)) or hours <= 0:
        raise ConfigError(f"fingers.hours: expected a run length > 0 (h), got {hours!r}")
    times = out["times"]
    if (not isinstance(times, list) or not times
            or any(isinstance(t, bool) or not isinstance(t, (int, float)) or not 0 < t <= hours
                   for t in times)):
        raise ConfigError(f"fingers.times: expected a list of frames (h) in (0, fingers.hours = "
                          f"{hours:g}], got {times!r}")
    sets = out["sets"] or {}
    if not isinstance(sets, Mapping):
        raise ConfigError(f"fingers.sets: expected a mapping of name -> {{overlay: <file>}} or "
                          f"{{parameter_set: <name>}}, got {describe(sets)}")
    for name, spec in sets.items():
        where = f"fingers.sets.{name}"
        if not isinstance(name, str) or not NAME.fullmatch(name) or name in BUILTIN:
            raise ConfigError(f"{where}: expected a name of lower-case letters and digits other "
                              f"than {', '.join(BUILTIN)}, got {name!r}")
        if not isinstance(spec, Mapping) or len(spec) != 1 or \
                next(iter(spec)) not in ("overlay", "parameter_set"):
            raise ConfigError(f"{where}: expected {{overlay: <file>}} or {{parameter_set: <name>}}, "
                              f"got {describe(spec)}")
        for sub in config.get("substrates") or {}:
            set_overrides(config, name, sub, sets)        # the file, the set, the values resolve
    return {**out, "times": [float(t) for t in times], "hours": float(hours), "sets": dict(sets)}


def finger_sets(config: Mapping) -> list[str]:
    """The sets the finger targets measure: ``BUILTIN``, then `fingers.sets` in config order."""
    return list(BUILTIN) + list(finger_settings(config)["sets"])


def heldout_seeds(config: Mapping) -> list[int]:
    """`fingers.heldout_seeds` seeds from the first of `seed_ranges.verdict.robustness` (checked:
    held out from every search)."""
    first = verdict_ranges(config)["robustness"][0]
    seeds = list(range(first, first + finger_settings(config)["heldout_seeds"]))
    check_held_out(config, seeds, "fingers.heldout_seeds")
    return seeds


def look_seeds(config: Mapping, look: str) -> list[int]:
    """The seeds of a look (``LOOKS``): seeds 0 .. `fingers.seeds` - 1, or ``heldout_seeds``."""
    if look not in LOOKS:
        raise ConfigError(f"fingers: {look!r} is not a look (known: {', '.join(LOOKS)})")
    return list(range(finger_settings(config)["seeds"])) if look == "morphology" \
        else heldout_seeds(config)


def run_paths(config: Mapping, look: str) -> list[str]:
    """results/<look>/runs/<set>_<substrate>_seed<seed>.nc of every set, substrate and seed."""
    return [f"results/{look}/runs/{s}_{sub}_seed{seed}.nc" for s in finger_sets(config)
            for sub in config.get("substrates") or {} for seed in look_seeds(config, look)]


def overlay_files(config: Mapping, name: str, calibrated: str = CALIBRATED) -> list[str]:
    """The overlay file set `name` reads, as a list (none for Table 2, the parameter sets)."""
    if name == "calibrated":
        return [calibrated]
    spec = finger_settings(config)["sets"].get(name) or {}
    return [spec["overlay"]] if "overlay" in spec else []


def _read_overlay(path, where: str) -> dict:
    """model:, substrates: and experiments: of a set's overlay (``config.overlays.read_overlay``),
    ConfigError naming `where`.overlay."""
    data = read_overlay(path, f"{where}.overlay", allowed=OVERLAY_KEYS, required=())
    return {k: data[k] for k in ("model", "substrates", "experiments")}


def set_overlay(config: Mapping, name: str, sets: Mapping | None = None,
                calibrated: str = CALIBRATED) -> dict:
    """What a set changes, as the held-out ledger's parameter_set hash reads it
    (``planning.ledger.parameter_set``): {} for Table 2 (its rows' hash); an overlay file's
    substrates: and experiments: (and model: where it has one), as the robustness overlays are
    hashed (so the calibrated set keeps its rows' hash); a parameter set's name and values."""
    if name == "table2":
        return {}
    if sets is None and name not in BUILTIN:
        sets = finger_settings(config)["sets"]
    spec = {"overlay": calibrated} if name == "calibrated" else \
        {"parameter_set": "parent"} if name == "parent" else sets[name]
    if "overlay" in spec:
        data = _read_overlay(spec["overlay"], f"fingers.sets.{name}")
        return {k: v for k, v in data.items() if v or k != "model"}
    subs = config.get("substrates") or {}
    return {"parameter_set": spec["parameter_set"],
            "substrates": {sub: parameter_set(config, spec["parameter_set"], sub) for sub in subs}}


def set_overrides(config: Mapping, name: str, substrate: str, sets: Mapping | None = None,
                  calibrated: str = CALIBRATED) -> dict:
    """The model overrides of set `name` on `substrate`: {} (Table 2), the calibrated overlay's
    values, `parameter_sets.parent`, or an extra set of `fingers.sets` (`sets`: that block,
    default the config's). Checked by ``config.params.resolve_params``; ConfigError naming the
    key."""
    where = f"fingers.sets.{name}"
    if name == "table2":
        return {}
    if name == "calibrated":
        return dict(_read_overlay(calibrated, "calibrated")["substrates"].get(substrate) or {})
    if name == "parent":
        return parameter_set(config, "parent", substrate)
    if sets is None:
        sets = finger_settings(config)["sets"]
    if name not in sets:
        raise ConfigError(f"{where}: not a finger set (known: {', '.join([*BUILTIN, *sets])})")
    spec = sets[name]
    if "parameter_set" in spec:
        try:
            out = parameter_set(config, spec["parameter_set"], substrate)
        except ConfigError as err:
            raise ConfigError(f"{where}: {err}") from None
    else:
        data = _read_overlay(spec["overlay"], where)
        bad = sorted(set(data["substrates"]) - set(config.get("substrates") or {}))
        if bad:
            raise ConfigError(f"{where}.overlay: substrates.{bad[0]}: not a substrate of the config")
        out = {**data["model"], **data["substrates"].get(substrate, {})}
    unknown = sorted(set(out) - set(MODEL_KEYS))
    if unknown:
        raise ConfigError(f"{where}: {unknown[0]}: not a model parameter")
    try:
        resolve_params(config, substrate, out)
    except ConfigError as err:
        raise ConfigError(f"{where} ({substrate}): {err}") from None
    return out
