"""One trial of the calibration (``study``): its parameter values, its runs, its score.

A trial is a point x of the `parameters:` space (`leadercells.studies.search.space`; factor dimensions
are ln of the factor on Table 2). It runs every `scenes:` condition (the three substrates, the
ends of the Fmax and Fcable sweeps) on the same `seeds` for every trial (common random numbers:
every trial sees the same seeding and noise streams; a sweep's levels keep their own streams,
`experiments.run_stream`), with the calibrated values standing where Table 2's stand: the scene's
`set:`/`grid:` and the block's `set:` (dt, integrator) win over them. From the runs' summary
tables (`trial_result`): each claim part of `loss.claims` (`claims.definitions`; `margins.margin`; with `loss.alpha` its
one-sided lower bound too), the claims held and the held loss (`margins.held_loss`), the claims
loss (`margins.claims_loss`), the constraints (`margins.sanity_constraints`, plus `stable`: the
number of runs that went numerically unstable), and the log distance from Table 2 over every
moved value (`margins.log_distance`).

``start_point``: the first stage's start from the ``start:`` overlay (after Table 2).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from ...claims import margins as mg
from ...claims.definitions import PARTS
from ...config.checks import describe
from ...config.overlays import read_overlay
from ...config.params import ConfigError
from ...planning.experiments import run_stream, substrates_of
from ...planning.seeds import study_seeds
from ..search.evaluate import Task, run_tasks
from ..search.space import Dimension, dimensions, substrate_values, table2_values
from .block import calibration_block, is_number

__all__ = ["calibration_dimensions", "dimension_names", "evaluate_trial", "run_overrides",
           "scene_points", "scene_substrates", "start_point", "task_key", "trial_result",
           "trial_tasks", "trial_values"]


def calibration_dimensions(config: Mapping) -> list[Dimension]:
    subs = scene_substrates(config)
    return dimensions(calibration_block(config)["parameters"], subs, "calibration.parameters",
                      per_substrate_allowed=True, kinds=("factor",))


def scene_substrates(config: Mapping) -> list[str]:
    """The substrates the scenes run, in first-appearance order."""
    out: list[str] = []
    for sc in calibration_block(config)["scenes"].values():
        out += [s for s in substrates_of(sc) if s not in out]
    return out


def scene_points(scene: Mapping) -> list[dict]:
    """The scene's grid points ({key: level}; [{}] without a grid)."""
    grid = scene.get("grid") or {}
    import itertools

    keys = list(grid)
    return [dict(zip(keys, lv)) for lv in itertools.product(*(grid[k] for k in keys))]


def run_overrides(values: Mapping, fixed: Mapping, scene: Mapping, point: Mapping) -> dict:
    """Calibrated values < the scene's set < its grid point < the block's set."""
    return {**values, **dict(scene.get("set") or {}), **point, **fixed}


def trial_values(config: Mapping, x: Mapping[str, float]) -> dict:
    """substrate -> {parameter: value} at the point x, for every substrate of the scenes."""
    dims = calibration_dimensions(config)
    params = sorted({d.parameter for d in dims})
    out = {}
    for sub in scene_substrates(config):
        base = table2_values(config, sub, params)
        out[sub] = substrate_values(dims, x, base, sub)
    return out


def trial_tasks(config: Mapping, values: Mapping[str, Mapping],
                seeds: Sequence[int] | None = None) -> list[Task]:
    """Every run of a trial: scene x substrate x grid point x seed (labels: scene, grid keys);
    seeds: the calibration's own by default (the racing passes its own)."""
    block = calibration_block(config)
    fixed = dict(block.get("set") or {})
    seeds = list(study_seeds(config, "calibration") if seeds is None else seeds)
    out = []
    for name, sc in block["scenes"].items():
        for sub in substrates_of(sc):
            for point in scene_points(sc):
                over = run_overrides(values[sub], fixed, sc, point)
                for seed in seeds:
                    out.append(Task(sub, seed, float(block["hours"]), over, run_stream(point),
                                    {"scene": name, **point}))
    return out


def trial_result(config: Mapping, tables: Mapping[str, pd.DataFrame],
                 values: Mapping[str, Mapping], on_means: bool = False) -> dict:
    """What a trial scores from its scenes' summary tables and its parameter values: margins,
    loss terms, claims_loss, constraints (feasible where every value <= 0), distance, and the
    objective value(s) `objective`."""
    block = calibration_block(config)
    loss = block["loss"]
    parts = [PARTS[n] for n in loss["claims"]]          # claims.definitions
    tol = float(loss.get("tolerance", 1.0))
    held_objective = block.get("objective", "weighted") == "held"
    alpha = loss.get("alpha")
    estimates = {p.name: mg.margin(p, tables, tol) for p in parts}
    bounds = {p.name: mg.margin(p, tables, tol, alpha=alpha) for p in parts} \
        if alpha is not None else estimates
    margins = bounds if held_objective else estimates      # what the objective reads
    claims, terms = mg.claims_loss(margins, cap=float(loss.get("cap", 1.0)))
    subs_scene = next((n for n, sc in block["scenes"].items() if len(substrates_of(sc)) > 1),
                      next(iter(block["scenes"])))
    # objective held: a sanity limit is broken where a one-sided test says so (the search's few
    # seeds, loss.sanity: bounds), or where the means break it (loss.sanity: means; and always
    # at the race's last level, on_means)
    lenient = held_objective and not on_means and loss.get("sanity", "bounds") == "bounds"
    cons = mg.sanity_constraints(tables[subs_scene], block["constraints"],
                                 alpha if lenient else None)
    cons["stable"] = float(sum(int((t.get("status", pd.Series(dtype=str)) != "ok").sum())
                               for t in tables.values()))
    base = {(p, s): v for s in values for p, v in
            table2_values(config, s, sorted(values[s])).items()}
    new = {(p, s): v for s, vals in values.items() for p, v in vals.items()}
    distance = mg.log_distance(base, new)
    dw = float(loss.get("distance_weight", 0.0))
    front = block.get("objective", "weighted") == "front"
    feasible = all(v <= 0 for v in cons.values())
    out = {"margins": margins, "estimates": estimates, "terms": terms, "claims_loss": claims,
           "constraints": cons, "distance": distance, "loss": claims + dw * distance,
           "feasible": feasible}
    held_value, held, tie = mg.held_loss(bounds, feasible, _violation(cons),
                                         float(loss.get("cap", 1.0)), float(loss.get("floor", 10.0)))
    out.update(held=held, tie=tie)
    if held_objective:
        out["loss"] = held_value
    out["objective"] = [claims, distance] if front else [out["loss"]]
    return out


def _violation(cons: Mapping[str, float]) -> float:
    """The summed positive constraint values (each in its own units: fingers, %, psi6, ...)."""
    return float(sum(max(float(v), 0.0) if np.isfinite(v) else 1e12 for v in cons.values()))


def task_key(task: Task) -> str:
    """What decides a run's row: substrate, seed, stream, hours, overrides and labels."""
    return json.dumps([task.substrate, task.seed, task.stream, task.hours,
                       sorted(task.overrides.items()), sorted(task.labels.items())], default=str)


def evaluate_trial(config: Mapping, x: Mapping[str, float], processes: int = 1, pool=None,
                   cache: dict | None = None) -> dict:
    """Run a trial's runs in process (or in `pool`) and score them (`trial_result`).

    cache (task_key -> row): rows of runs done before. A run is a function of its task (seeded
    from seed, substrate and stream; same task, same bytes), so a trial that moves only one
    substrate's values re-uses the other substrates' rows of an earlier trial instead of running
    them again (`n_simulated` counts the runs this trial did; `wall_s` their time)."""
    values = trial_values(config, x)
    todo = trial_tasks(config, values)
    keys = [task_key(t) for t in todo]
    fresh = [i for i, key in enumerate(keys) if cache is None or key not in cache]
    new = dict(zip(fresh, run_tasks(config, [todo[i] for i in fresh], processes, pool=pool)))
    if cache is not None:
        cache.update({keys[i]: row for i, row in new.items()})
    rows = pd.DataFrame([new[i] if i in new else cache[key] for i, key in enumerate(keys)])
    tables = {name: rows[rows["scene"] == name].reset_index(drop=True)
              for name in calibration_block(config)["scenes"]}
    out = trial_result(config, tables, values)
    out["values"] = values
    out["n_runs"] = len(todo)
    out["n_simulated"] = len(fresh)
    out["wall_s"] = float(sum(row["wall_s"] for row in new.values()))
    return out


def substrate_overlay(path: str, where: str) -> Mapping:
    """The `substrates: {substrate: {parameter: value}}` mapping of the YAML overlay at ``path``
    (as config/calibrated.yaml; ``config.overlays.read_overlay``, any other key let be);
    ConfigError naming ``where`` if it does not read or has none."""
    return read_overlay(path, where, allowed=None)["substrates"]


def start_point(config: Mapping) -> dict:
    """The first stage's start: every coordinate 0 (Table 2), or, with `calibration.start: PATH`
    (a YAML file with `substrates: {substrate: {parameter: value}}`, as config/calibrated.yaml),
    ln(value / Table 2 value) for each searched parameter the file sets (0 where it sets none).
    ConfigError naming calibration.start where the file does not read or a value lies outside
    its parameter's range."""
    dims = calibration_dimensions(config)
    path = calibration_block(config).get("start")
    if path is None:
        return {d.name: 0.0 for d in dims}
    subs = substrate_overlay(path, "calibration.start")
    where = f"calibration.start ({path})"
    out = {}
    for d in dims:
        value = (subs.get(d.substrate) or {}).get(d.parameter)
        if value is None:
            out[d.name] = 0.0
            continue
        if not is_number(value) or value <= 0:
            raise ConfigError(f"{where}: substrates.{d.substrate}.{d.parameter}: expected a number "
                              f"> 0, got {describe(value)}")
        base = table2_values(config, d.substrate, [d.parameter])[d.parameter]
        x = math.log(float(value) / base)
        if not d.low - 1e-9 <= x <= d.high + 1e-9:
            raise ConfigError(f"{where}: substrates.{d.substrate}.{d.parameter} = {value:g} is x"
                              f"{math.exp(x):.3g} of Table 2, outside calibration.parameters."
                              f"{d.parameter}.factor [{math.exp(d.low):.3g}, {math.exp(d.high):.3g}]")
        out[d.name] = min(max(x, d.low), d.high)
    return out


def dimension_names(config: Mapping) -> Sequence[str]:
    return [d.name for d in calibration_dimensions(config)]
