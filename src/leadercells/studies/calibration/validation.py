"""The checks of the ``calibration:`` block before any job (ConfigError naming the key): the
schema's part first (keys, types, bounds), then what spans keys: the stages, the loss's claim
parts against the scenes, the start overlay, and every scene condition resolved with every
parameter at both ends of its range."""

from __future__ import annotations

from collections.abc import Mapping

from ...claims.definitions import EXPERIMENTS as PART_EXPERIMENTS
from ...claims.definitions import PARTS
from ...config.checks import check_keys, describe
from ...config.params import ConfigError
from ...planning.experiments import substrates_of
from ...planning.schema import check_block
from ..search.evaluate import OBSERVABLES
from ..search.space import check_run, substrate_values, table2_values
from .block import is_number
from .racing import validate_race
from .trial import (
    calibration_dimensions,
    run_overrides,
    scene_points,
    scene_substrates,
    start_point,
)

__all__ = ["validate_calibration"]


LOSS_KEYS = ("claims", "cap", "tolerance", "distance_weight", "alpha", "floor", "sanity")
SANITY_READS = ("bounds", "means")


def validate_calibration(config: Mapping) -> None:
    """Check the `calibration:` block; ConfigError naming the key. Every scene condition is
    resolved with every parameter at both ends of its range, before any job."""
    block = config.get("calibration")
    if block is None:
        return
    check_block(block, "calibration")      # keys, types, minima, enums: the schema
    hours = block["hours"]
    if hours < float(config["analysis"]["measure_time"]):
        raise ConfigError(f"calibration.hours: expected a number >= analysis.measure_time, got "
                          f"{describe(hours)}")
    fixed = block.get("set") or {}
    scenes = block["scenes"]
    known = config.get("substrates") or {}
    for name, sc in scenes.items():
        for s in substrates_of(sc):
            if s not in known:
                raise ConfigError(f"calibration.scenes.{name}.substrate: {s!r} is not under "
                                  f"substrates: ({', '.join(known)})")
    if "start" in block:
        start_point(config)             # the file reads and every value lies in its range
    _validate_loss(block, scenes)
    if block.get("sampler") == "cmaes" and block.get("objective", "weighted") == "front":
        raise ConfigError("calibration.objective: the cmaes sampler takes one objective "
                          "(weighted or held), got front")
    _validate_stages(block)
    validate_race(config)
    low, high = block["constraints"]["area_range"]
    if not low < high:
        raise ConfigError(f"calibration.constraints.area_range: expected [low, high] with low < "
                          f"high, got {describe([low, high])}")
    dims = calibration_dimensions(config)
    for name, sc in scenes.items():
        for sub in substrates_of(sc):
            base = table2_values(config, sub, [d.parameter for d in dims])
            for end in ("low", "high"):
                x = {d.name: getattr(d, end) for d in dims}
                for point in scene_points(sc):
                    over = run_overrides(substrate_values(dims, x, base, sub), fixed, sc, point)
                    check_run(config, sub, over, hours, f"calibration (scene {name}, {sub}, "
                              f"parameters at their {end} end)", "calibration.hours")


def _validate_stages(block: Mapping) -> None:
    stages = block.get("stages")
    if stages is None:
        return
    names, total = set(), 0
    for i, st in enumerate(stages):             # the stages' structure: the schema
        w = f"calibration.stages[{i}]"
        if st["name"] in names:
            raise ConfigError(f"{w}.name: expected a new non-empty name, got {describe(st['name'])}")
        names.add(st["name"])
        ps = st["parameters"]
        known = list(block["parameters"])
        if ps != "all" and (not isinstance(ps, list) or not ps or any(p not in known for p in ps)):
            raise ConfigError(f"{w}.parameters: expected 'all' or a list of calibration.parameters "
                              f"({', '.join(known)}), got {describe(ps)}")
        subs = st.get("substrates")
        if subs is not None:
            known_subs = scene_substrates({"calibration": block})
            if not isinstance(subs, list) or not subs or any(x not in known_subs for x in subs):
                raise ConfigError(f"{w}.substrates: expected a list of the scenes' substrates "
                                  f"({', '.join(known_subs)}), got {describe(subs)}")
            per = [p for p in (known if ps == "all" else ps)
                   if (block["parameters"][p] or {}).get("per_substrate")]
            if not per:
                raise ConfigError(f"{w}.substrates: none of the stage's parameters is "
                                  "per_substrate, so no dimension moves one substrate alone")
        total += st["trials"]
    if total != block["trials"]:
        raise ConfigError(f"calibration.trials: expected the sum of the stages' trials ({total}), "
                          f"got {block['trials']}")


def _validate_loss(block: Mapping, scenes: Mapping) -> None:
    loss = block["loss"]
    check_keys(loss, "calibration.loss", LOSS_KEYS)
    a = loss.get("alpha")
    if a is not None and (not is_number(a) or not 0 < a < 0.5):
        raise ConfigError(f"calibration.loss.alpha: expected a number in (0, 0.5), got {describe(a)}")
    if block.get("objective") == "held" and a is None:
        raise ConfigError("calibration.loss.alpha: missing (objective held counts the margins "
                          "whose 1 - alpha lower bound clears 0)")
    read = loss.get("sanity", "bounds")
    if read not in SANITY_READS:
        raise ConfigError(f"calibration.loss.sanity: expected one of {', '.join(SANITY_READS)}, "
                          f"got {describe(read)}")
    for key in ("cap", "tolerance", "distance_weight", "floor"):
        if key in loss and (not is_number(loss[key]) or loss[key] < 0):
            raise ConfigError(f"calibration.loss.{key}: expected a number >= 0, got {describe(loss[key])}")
    _validate_claims(loss.get("claims"), scenes)


def _validate_claims(names, scenes: Mapping) -> None:
    """calibration.loss.claims: a list of claim parts (claims.definitions.PARTS), each reading
    a scene of calibration.scenes named as its experiment, with the substrates and the grid key
    it compares."""
    if not isinstance(names, list) or not names:
        raise ConfigError(f"calibration.loss.claims: expected a non-empty list of claim parts "
                          f"(known: {', '.join(PARTS)}), got {describe(names)}")
    for i, name in enumerate(names):
        w = f"calibration.loss.claims[{i}]"
        if not isinstance(name, str) or name not in PARTS:
            raise ConfigError(f"{w}: {name!r} is not a claim part (known: {', '.join(PARTS)})")
        if name in names[:i]:
            raise ConfigError(f"{w}: {name!r} is listed twice")
        p = PARTS[name]
        if p.observable not in OBSERVABLES:      # a definition the summary cannot give
            raise ConfigError(f"{w}: {name} reads {p.observable!r}, not a summary column "
                              f"({', '.join(OBSERVABLES)})")
        if p.experiment not in scenes:
            raise ConfigError(f"{w}: {name} reads {PART_EXPERIMENTS[p.experiment]}, and "
                              f"calibration.scenes has no scene {p.experiment} "
                              f"(scenes: {', '.join(scenes)})")
        sc, where = scenes[p.experiment], f"calibration.scenes.{p.experiment}"
        missing = [s for s in p.substrates if s not in substrates_of(sc)]
        if missing:
            raise ConfigError(f"{w}: {name} compares {', '.join(p.substrates)}; {where} does not "
                              f"run {', '.join(missing)}")
        if p.x is not None and p.x not in (sc.get("grid") or {}):
            raise ConfigError(f"{w}: {name} sweeps {p.x}, which is not a grid key of {where} "
                              f"({', '.join(sc.get('grid') or {}) or 'no grid'})")
