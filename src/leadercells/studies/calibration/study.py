"""The calibration: seeded optuna studies over the parameters the paper says it tuned, stage by
stage (`stages:`, the paper's order: counts, velocities, border forces, cohesion, then jointly;
CMA-ES from Table 2 by default), ranking trials by the claim margins they hold (`objective:
held`) with the sanity checks as constraints; the race (`leadercells.studies.calibration.racing`) then re-runs
the best on new seeds before one is chosen (docs/reproduction.md, "The calibration"; the config's
`calibration:` block, config/README.md).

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

objective `held`: one value, claims held first, then summed bounds, feasible first; `weighted`:
claims loss + distance_weight x distance; `front`: two, (claims loss, distance), whose Pareto
front says how far the parameters must move for how much of the claims. Each stage's first trial
is its start: Table 2 itself in the first stage (worker 0 runs it: every factor 1), the best trial
so far in the others. Without a race the best trial (`best_trial`) is the feasible complete trial
with the smallest loss; with one, the race's winner.

Persistence and resume: trials live in an optuna storage (`storage:`, a journal file under
results/ by default, or a database URL), so a killed worker loses only the trial it was running.
Each trial's sampler is seeded by (sampler_seed, worker, number of complete trials), so with one
worker the study is a function of its config: a study killed midway and resumed proposes the
same points as one run straight through. A worker re-runs its own trial left running by a kill,
as that same trial (same number, same point), when it starts again: CMA-ES seeds its samples by
the trial number, so a new trial in its place would go on elsewhere. Several workers (`workers:`, each its own worker index) share one
storage; their trials interleave, so that study is reproducible only in distribution.
"""

from __future__ import annotations

import json
import math
import os
import warnings
from typing import Callable, Mapping, Sequence

import numpy as np
import pandas as pd
import yaml

from ...claims import margins as mg
from ...claims.definitions import EXPERIMENTS as PART_EXPERIMENTS
from ...claims.definitions import PARTS
from ...config.checks import check_keys, describe
from ...config.levels import format_level
from ...config.params import ConfigError
from ...planning.experiments import run_stream, substrates_of
from ...planning.seeds import study_seeds
from ..search.evaluate import OBSERVABLES, Progress, Task, make_pool, run_tasks
from ..search.space import Dimension, check_run, dimensions, substrate_values, table2_values
from ...planning.fingerprint import fingerprint as make_fingerprint
from ...planning.fingerprint import section
from ...planning.schema import check_block
from ...model.streams import sampler_seed

__all__ = ["best_overlay", "best_trial", "calibration_dimensions",
           "evaluate_trial", "open_study", "run_worker", "trial_result", "trial_tasks",
           "trial_values", "trials_table", "validate_calibration"]

LOSS_KEYS = ("claims", "cap", "tolerance", "distance_weight", "alpha", "floor", "sanity")
SANITY_READS = ("bounds", "means")
#: Keys that do not change what a trial computes: changing them keeps the stored study.
_RUN_KEYS = ("trials", "workers", "threads", "storage", "race")
#: CMA-ES's initial step in ln-factor units: one value x1.3 or /1.3
CMA_SIGMA = math.log(1.3)


def _block(config: Mapping) -> Mapping:
    return config["calibration"]


def calibration_dimensions(config: Mapping) -> list[Dimension]:
    subs = scene_substrates(config)
    return dimensions(_block(config)["parameters"], subs, "calibration.parameters",
                      per_substrate_allowed=True, kinds=("factor",))


def scene_substrates(config: Mapping) -> list[str]:
    """The substrates the scenes run, in first-appearance order."""
    out: list[str] = []
    for sc in _block(config)["scenes"].values():
        out += [s for s in substrates_of(sc) if s not in out]
    return out


# --------------------------------------------------------------------------------------------
# Validation


def _number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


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
    from .racing import validate_race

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
                for point in _points(sc):
                    over = _run_overrides(substrate_values(dims, x, base, sub), fixed, sc, point)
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
    if a is not None and (not _number(a) or not 0 < a < 0.5):
        raise ConfigError(f"calibration.loss.alpha: expected a number in (0, 0.5), got {describe(a)}")
    if block.get("objective") == "held" and a is None:
        raise ConfigError("calibration.loss.alpha: missing (objective held counts the margins "
                          "whose 1 - alpha lower bound clears 0)")
    read = loss.get("sanity", "bounds")
    if read not in SANITY_READS:
        raise ConfigError(f"calibration.loss.sanity: expected one of {', '.join(SANITY_READS)}, "
                          f"got {describe(read)}")
    for key in ("cap", "tolerance", "distance_weight", "floor"):
        if key in loss and (not _number(loss[key]) or loss[key] < 0):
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


# --------------------------------------------------------------------------------------------
# One trial


def _points(scene: Mapping) -> list[dict]:
    grid = scene.get("grid") or {}
    import itertools

    keys = list(grid)
    return [dict(zip(keys, lv)) for lv in itertools.product(*(grid[k] for k in keys))]


def _run_overrides(values: Mapping, fixed: Mapping, scene: Mapping, point: Mapping) -> dict:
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
    block = _block(config)
    fixed = dict(block.get("set") or {})
    seeds = list(study_seeds(config, "calibration") if seeds is None else seeds)
    out = []
    for name, sc in block["scenes"].items():
        for sub in substrates_of(sc):
            for point in _points(sc):
                over = _run_overrides(values[sub], fixed, sc, point)
                for seed in seeds:
                    out.append(Task(sub, seed, float(block["hours"]), over, run_stream(point),
                                    {"scene": name, **point}))
    return out


def trial_result(config: Mapping, tables: Mapping[str, pd.DataFrame],
                 values: Mapping[str, Mapping], on_means: bool = False) -> dict:
    """What a trial scores from its scenes' summary tables and its parameter values: margins,
    loss terms, claims_loss, constraints (feasible where every value <= 0), distance, and the
    objective value(s) `objective`."""
    block = _block(config)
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
              for name in _block(config)["scenes"]}
    out = trial_result(config, tables, values)
    out["values"] = values
    out["n_runs"] = len(todo)
    out["n_simulated"] = len(fresh)
    out["wall_s"] = float(sum(row["wall_s"] for row in new.values()))
    return out


# --------------------------------------------------------------------------------------------
# The study


def fingerprint(config: Mapping) -> dict:
    """What decides a trial's outcome: the calibration block without its run keys, the model,
    substrates and analysis blocks, the seeds. A stored study of another fingerprint is refused."""
    block = {k: v for k, v in _block(config).items() if k not in _RUN_KEYS}
    if "start" in block:                  # the start's values, not only its file name
        block = {**block, "start": {"path": block["start"], "x": start_point(config)}}
    return make_fingerprint(calibration=block, model=section(config, "model"),
                            substrates=section(config, "substrates"),
                            analysis=section(config, "analysis"),
                            seeds=list(study_seeds(config, "calibration")))


def storage_path(config: Mapping) -> str:
    return _block(config).get("storage", "results/calibration/study.journal")


def _storage(path: str):
    import optuna

    if "://" in path:
        return optuna.storages.RDBStorage(path)
    from optuna.storages.journal import JournalFileBackend, JournalStorage

    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    return JournalStorage(JournalFileBackend(path))


def stage_plan(config: Mapping) -> list[dict]:
    """The search's stages: [{name, study, dims, trials}], in order. Without `stages:` one stage
    over every dimension (study: the study_name); with them, stage k's study is
    `<study_name>.<stage name>` and searches the dimensions of its parameters (every substrate's),
    the others held at the best trial of the stages before it (`incumbent`); a stage with
    `substrates:` searches only those substrates' dimensions of its parameters."""
    block = _block(config)
    dims = calibration_dimensions(config)
    base = block.get("study_name", "calibration")
    stages = block.get("stages")
    if not stages:
        return [{"name": "all", "study": base, "dims": [d.name for d in dims],
                 "trials": int(block["trials"])}]
    return [{"name": st["name"], "study": f"{base}.{st['name']}",
             "dims": [d.name for d in dims
                      if (st["parameters"] == "all" or d.parameter in st["parameters"])
                      and (not st.get("substrates") or d.substrate in st["substrates"])],
             "trials": int(st["trials"])} for st in stages]


def open_study(config: Mapping, sampler=None, storage=None, name: str | None = None):
    """The study `name` (default: the first stage's) of the config's storage (or of `storage`, an
    optuna storage object), created on first use; ConfigError if it holds a study of another
    configuration (`fingerprint`)."""
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    block = _block(config)
    name = stage_plan(config)[0]["study"] if name is None else name
    path = storage_path(config)
    storage = _storage(path) if storage is None else storage
    n_obj = 2 if block.get("objective", "weighted") == "front" else 1
    study = optuna.create_study(storage=storage, study_name=name, load_if_exists=True,
                                directions=["minimize"] * n_obj, sampler=sampler)
    fp = fingerprint(config)
    stored = study.user_attrs.get("fingerprint")
    if stored is None:
        study.set_user_attr("fingerprint", fp)
    elif stored != fp:
        diff = sorted(k for k in set(fp) | set(stored) if fp.get(k) != stored.get(k))
        inner = ""
        if "calibration" in diff:
            a, b = fp["calibration"], stored["calibration"]
            inner = " (" + ", ".join(f"calibration.{k}" for k in sorted(set(a) | set(b))
                                     if a.get(k) != b.get(k)) + ")"
        raise ConfigError(f"calibration.storage: {path} holds study {name!r} of another "
                          f"configuration: {', '.join(diff)} differ{inner}; delete the storage, or "
                          "set calibration.study_name or calibration.storage to start a new study")
    return study


def make_sampler(config: Mapping, worker: int, k: int, stage: int = 0,
                 x0: Mapping[str, float] | None = None, width: float | None = None):
    """The sampler of the k-th complete trial of `worker` in stage `stage`, seeded by
    (sampler_seed, worker, k) (stage 0) or (sampler_seed, worker, k, stage). cmaes: CMA-ES from
    x0 (default: Table 2, every coordinate 0) with step `cma_sigma` in ln-factor units: optuna's
    CMA-ES works on every dimension scaled to [0, 1], so its sigma is cma_sigma / `width`, the
    widest of the searched dimensions' ln ranges (the widest takes steps of cma_sigma, a narrower
    one proportionally less). Its state lives in the storage, so a resumed study goes on where
    it stopped."""
    import optuna

    block = _block(config)
    key = [int(block.get("sampler_seed", 0)), int(worker), int(k)] + ([int(stage)] if stage else [])
    seed = sampler_seed(*key)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        if block.get("sampler", "tpe") == "cmaes":
            # x0 and sigma0 are deprecated since optuna 4.9 (to OptunaHub) and kept up to 6.0
            warnings.simplefilter("ignore", FutureWarning)
            if width is None:
                width = max(d.high - d.low for d in calibration_dimensions(config))
            return optuna.samplers.CmaEsSampler(
                x0=dict(x0) if x0 is not None else None,
                sigma0=float(block.get("cma_sigma", CMA_SIGMA)) / float(width), seed=seed,
                n_startup_trials=0, warn_independent_sampling=False)
        if block.get("sampler", "tpe") == "nsga2":
            return optuna.samplers.NSGAIISampler(seed=seed, population_size=int(block.get("population", 20)))
        return optuna.samplers.TPESampler(seed=seed, n_startup_trials=int(block.get("startup_trials", 10)),
                                          multivariate=True, constant_liar=True)


def _distributions(config: Mapping) -> dict:
    from optuna.distributions import FloatDistribution

    return {d.name: FloatDistribution(d.low, d.high) for d in calibration_dimensions(config)}


def run_worker(config: Mapping, worker: int = 0,
               evaluate: Callable[[Mapping, Mapping[str, float]], dict] | None = None,
               processes: int | None = None) -> int:
    """Run trials into the config's studies, stage by stage (`stage_plan`), until each holds its
    trials complete (counting those other workers are running). Returns the number of trials
    this call completed.

    evaluate(config, x) -> a `trial_result`-like dict (default: the simulations,
    `evaluate_trial`, their runs on `processes` processes, default the block's `threads`).
    """
    block = _block(config)
    storage = _storage(storage_path(config))
    processes = int(block.get("threads", 1)) if processes is None else processes
    pool = make_pool(processes) if evaluate is None and processes > 1 else None
    if evaluate is None:
        cache: dict = {}                  # rows of this worker's runs (evaluate_trial)

        def evaluate(cfg, x):
            return evaluate_trial(cfg, x, processes, pool, cache)
    done = 0
    try:
        for k, stage in enumerate(stage_plan(config)):
            done += _run_stage(config, worker, k, stage, storage, evaluate, processes, pool)
    finally:
        if pool is not None:
            pool.shutdown(cancel_futures=True)
    return done


def start_point(config: Mapping) -> dict:
    """The first stage's start: every coordinate 0 (Table 2), or, with `calibration.start: PATH`
    (a YAML file with `substrates: {substrate: {parameter: value}}`, as config/calibrated.yaml),
    ln(value / Table 2 value) for each searched parameter the file sets (0 where it sets none).
    ConfigError naming calibration.start where the file does not read or a value lies outside
    its parameter's range."""
    dims = calibration_dimensions(config)
    path = _block(config).get("start")
    if path is None:
        return {d.name: 0.0 for d in dims}
    where = f"calibration.start ({path})"
    if not isinstance(path, str) or not path:
        raise ConfigError(f"calibration.start: expected the path of a YAML overlay, got {describe(path)}")
    try:
        with open(path) as fh:
            doc = yaml.safe_load(fh) or {}
    except (OSError, yaml.YAMLError) as exc:
        raise ConfigError(f"{where}: cannot read it ({exc})") from None
    subs = doc.get("substrates") if isinstance(doc, Mapping) else None
    if not isinstance(subs, Mapping):
        raise ConfigError(f"{where}: expected a mapping substrates: {{substrate: {{parameter: value}}}}")
    out = {}
    for d in dims:
        value = (subs.get(d.substrate) or {}).get(d.parameter)
        if value is None:
            out[d.name] = 0.0
            continue
        if not _number(value) or value <= 0:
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


def incumbent(config: Mapping, stage: int, storage=None) -> dict:
    """The full coordinates of the best complete trial of the stages before `stage` (smallest
    loss, then the earliest); the start (`start_point`: Table 2 unless calibration.start names
    another set) before the first stage."""
    dims = [d.name for d in calibration_dimensions(config)]
    if stage == 0:
        return start_point(config)
    table = trials_table(stage_studies(config, storage)[:stage])
    done = table[table["state"] == "COMPLETE"]
    if done.empty:
        raise ValueError(f"calibration stage {stage}: the stages before it hold no complete trial")
    row = done.sort_values(["loss", "trial"]).iloc[0]
    return {d: float(row[f"x_{d}"]) for d in dims}


def _run_stage(config, worker, k, stage, storage, evaluate, processes, pool) -> int:
    with warnings.catch_warnings():
        # CMA-ES ignores optuna's constraints: the held objective ranks infeasible trials last
        warnings.filterwarnings("ignore", "Constraints have been set, but CmaEsSampler",
                                UserWarning)
        return _stage_loop(config, worker, k, stage, storage, evaluate, processes, pool)


def _stage_loop(config, worker, k, stage, storage, evaluate, processes, pool) -> int:
    import optuna
    from optuna.trial import TrialState

    study = open_study(config, storage=storage, name=stage["study"])
    # this worker's trials left running by a kill: re-run as the same trials, first
    pending = [t for t in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,))
               if t.user_attrs.get("worker") == worker]
    dists = {n: d for n, d in _distributions(config).items() if n in stage["dims"]}
    width = max(d.high - d.low for d in dists.values())      # ln units: CMA-ES's [0, 1] scale
    start = incumbent(config, k, storage)
    fixed = {n: v for n, v in start.items() if n not in dists}
    label = f"calibration worker {worker}" + (f", stage {stage['name']}" if k or fixed else "")
    done = 0
    best = math.inf
    while True:
        trials = study.get_trials(deepcopy=False)
        complete = [t for t in trials if t.state == TrialState.COMPLETE]
        running = [t for t in trials if t.state == TrialState.RUNNING]
        if not pending and len(complete) + len(running) >= stage["trials"]:
            break
        if done == 0:
            progress = Progress(label, stage["trials"], every=0.0, start=len(complete), unit="trials")
            feasible = [t.user_attrs.get("loss", math.inf) for t in complete
                        if t.user_attrs.get("feasible")]
            best = min(feasible, default=math.inf)
        study = optuna.load_study(study_name=study.study_name, storage=storage,
                                  sampler=make_sampler(config, worker, len(complete), k,
                                                       {n: start[n] for n in dists}, width))
        if pending:
            left = pending.pop(0)
            trial = optuna.trial.Trial(study, left._trial_id)
            x = dict(left.user_attrs.get("x") or {**fixed, **left.params})
        else:
            if worker == 0 and not trials:
                # the first trial is the stage's start: Table 2 itself (every coordinate 0, the
                # front's origin) in the first stage, the best trial so far in the others. It
                # also gives CMA-ES its search space, which it reads from complete trials: without
                # it a stage's first trial would be drawn uniformly over the whole range. With
                # calibration.start the first stage runs Table 2 (the race's reference) first and
                # its start second.
                if k == 0 and any(start.values()):
                    study.enqueue_trial({name: 0.0 for name in dists}, user_attrs={"table2": True})
                    study.enqueue_trial({name: start[name] for name in dists},
                                        user_attrs={"start": True})
                else:
                    study.enqueue_trial({name: start[name] for name in dists},
                                        user_attrs={"table2": True} if k == 0 else {"start": True})
            trial = study.ask(dists)
            trial.set_user_attr("worker", worker)
            x = {**fixed, **trial.params}
            if trial.user_attrs.get("table2"):    # Table 2 everywhere, whatever the start holds
                x = {name: 0.0 for name in start}
            trial.set_user_attr("x", x)
        res = evaluate(config, x) if evaluate is not None else \
            evaluate_trial(config, x, processes, pool)
        _record(trial, res)
        study.tell(trial, res["objective"])
        done += 1
        if res["feasible"]:
            best = min(best, res["loss"])
        progress(len(complete) + 1, extra=f"trial {trial.number}: loss {res['loss']:.4g} "
                 f"(held {res.get('held', '-')}, claims {res['claims_loss']:.3g}, distance "
                 f"{res['distance']:.3g}), {'feasible' if res['feasible'] else 'infeasible'}; "
                 f"best feasible {best:.4g}")
    return done


def stage_studies(config: Mapping, storage=None) -> list:
    """The stages' studies, in order (created empty where a stage has not started)."""
    storage = _storage(storage_path(config)) if storage is None else storage
    return [open_study(config, storage=storage, name=st["study"]) for st in stage_plan(config)]


def _record(trial, res: Mapping) -> None:
    cons = res["constraints"]
    for name, v in cons.items():        # the samplers' constraints: feasible where <= 0
        trial.set_constraint(name, float(v) if np.isfinite(v) else 1e300)
    trial.set_user_attr("constraint_names", list(cons))
    trial.set_user_attr("constraint_values", [float(v) if np.isfinite(v) else 1e300
                                              for v in cons.values()])
    for key in ("loss", "claims_loss", "distance", "held", "tie"):
        if key in res:
            trial.set_user_attr(key, float(res[key]))
    trial.set_user_attr("feasible", bool(res["feasible"]))
    trial.set_user_attr("margins", {k: _finite(v) for k, v in res["margins"].items()})
    trial.set_user_attr("estimates", {k: _finite(v) for k, v in (res.get("estimates") or {}).items()})
    trial.set_user_attr("terms", {k: float(v) for k, v in res["terms"].items()})
    if "values" in res:
        trial.set_user_attr("values", {s: dict(v) for s, v in res["values"].items()})
    for key in ("n_runs", "n_simulated", "wall_s"):
        if key in res:
            trial.set_user_attr(key, res[key])


def _finite(v: float):
    return float(v) if np.isfinite(v) else str(v)


def trials_table(studies) -> pd.DataFrame:
    """results/calibration/trials.csv: one row per trial (every state) of a study or of a list of
    stage studies (`stage_studies`), numbered on across the stages: trial, stage, state, worker,
    table2, start (a stage's first trial: Table 2, or the best of the stages before), loss, held, tie, claims_loss, distance, feasible, the coordinates (x_<dimension>: ln factor,
    those a stage held fixed included), the parameter values (<parameter>@<substrate>),
    margin_<name> (the objective's margins: lower confidence bounds with objective held),
    estimate_<name> (the point estimates), term_<name>, constraint_<name>, n_runs, wall_s."""
    studies = studies if isinstance(studies, (list, tuple)) else [studies]
    rows = []
    offset = 0
    for study in studies:
        stage = study.study_name
        trials = study.get_trials(deepcopy=False)
        for t in trials:
            ua = t.user_attrs
            row = {"trial": offset + t.number, "stage": stage, "state": t.state.name,
                   "worker": ua.get("worker"), "table2": bool(ua.get("table2", False)),
                   "start": bool(ua.get("table2", False) or ua.get("start", False))}
            for key in ("loss", "held", "tie", "claims_loss", "distance", "feasible"):
                row[key] = ua.get(key)
            row.update({f"x_{k}": v for k, v in {**(ua.get("x") or {}), **t.params}.items()})
            for sub, vals in (ua.get("values") or {}).items():
                row.update({f"{p}@{sub}": v for p, v in vals.items()})
            row.update({f"margin_{k}": float(v) for k, v in (ua.get("margins") or {}).items()})
            row.update({f"estimate_{k}": float(v) for k, v in (ua.get("estimates") or {}).items()})
            row.update({f"term_{k}": v for k, v in (ua.get("terms") or {}).items()})
            row.update({f"constraint_{k}": v for k, v in zip(ua.get("constraint_names") or [],
                                                              ua.get("constraint_values") or [])})
            row["n_runs"], row["wall_s"] = ua.get("n_runs"), ua.get("wall_s")
            row["n_simulated"] = ua.get("n_simulated", ua.get("n_runs"))
            rows.append(row)
        offset += len(trials)
    return pd.DataFrame(rows)


def best_trial(trials: pd.DataFrame, races: pd.DataFrame | None = None) -> pd.Series:
    """With a race (`racing.race`'s table): the race's winner, its trials-table row with the
    race's loss, held, seeds and the claims it gives up against Table 2 (`lost_vs_table2`).
    Without: the feasible complete trial with the smallest loss; if none is feasible, the
    complete trial with the smallest total constraint violation (then loss). Its `best_reason`
    says which."""
    done = trials[trials["state"] == "COMPLETE"].copy()
    if done.empty:
        raise ValueError("no complete trial in the study")
    if races is not None and len(races):
        from .racing import lost_claims, race_winner

        win = race_winner(races)
        row = done[done["trial"] == int(win["trial"])].iloc[0].copy()
        last = races[races["level"] == win["level"]]
        row["best_reason"] = (f"the best of the race's last level ({len(last)} candidates on "
                              f"{int(win['n_seeds'])} new seeds {win['seeds']}, ranked by claims "
                              f"held, then summed margins)")
        for key in ("loss", "held", "tie", "feasible", "n_seeds", "seeds"):
            row[f"race_{key}"] = win[key]
        row["lost_vs_table2"] = " ".join(lost_claims(races, int(win["trial"])))
        return row
    feasible = done[done["feasible"].astype(bool)]
    if len(feasible):
        row = feasible.sort_values(["loss", "trial"]).iloc[0].copy()
        row["best_reason"] = "the feasible trial with the smallest loss"
    else:
        cols = [c for c in done if c.startswith("constraint_")]
        done["violation"] = done[cols].clip(lower=0).sum(axis=1)
        row = done.sort_values(["violation", "loss", "trial"]).iloc[0].copy()
        row["best_reason"] = "no trial is feasible: the trial with the smallest constraint violation"
    return row


def with_race(trials: pd.DataFrame, races: pd.DataFrame | None) -> pd.DataFrame:
    """trials.csv's table with, per race level r that re-ran a trial, race<r>_n_seeds,
    race<r>_seeds, race<r>_loss, race<r>_held, race<r>_feasible (the seeds behind each
    estimate: the search's own are in `seeds`)."""
    if races is None or races.empty:
        return trials
    out = trials.copy()
    for level, part in races.groupby("level"):
        cols = {k: f"race{int(level)}_{k}" for k in ("n_seeds", "seeds", "loss", "held", "feasible")}
        out = out.merge(part[["trial", *cols]].rename(columns=cols), on="trial", how="left")
    return out


def best_overlay(config: Mapping, best: pd.Series) -> dict:
    """The best trial as a config overlay (`snakemake --configfile best.yaml`): its values in the
    substrate blocks, and in every experiments block whose `set:` fixes a calibrated parameter
    (the Fmax sweep's Fcable, the Fcable sweep's Fmax) the calibrated value of the block's
    substrate, as the calibration's own scenes ran them (unless a scene with the same grid keys
    fixed it too)."""
    values: dict[str, dict] = {}
    for col, v in best.items():
        if isinstance(col, str) and "@" in col and not col.startswith(("x_", "margin_", "estimate_", "term_")):
            p, sub = col.split("@", 1)
            if pd.notna(v):
                values.setdefault(sub, {})[p] = float(v)
    overlay: dict = {"substrates": values}
    scenes = _block(config)["scenes"]
    exps = {}
    for name, blk in (config.get("experiments") or {}).items():
        subs = substrates_of(blk)
        fixed = dict(blk.get("set") or {})
        if len(subs) != 1 or subs[0] not in values:
            continue
        grid = set(blk.get("grid") or {})
        same = [sc for sc in scenes.values() if set(sc.get("grid") or {}) == grid]
        new = {}
        for key in fixed:
            if key in values[subs[0]] and not any(key in (sc.get("set") or {}) for sc in same):
                new[key] = values[subs[0]][key]
        if new:
            exps[name] = {"set": new}
    if exps:
        overlay["experiments"] = exps
    return overlay


def overlay_text(config: Mapping, best: pd.Series, overlay: Mapping) -> str:
    """best.yaml: a header saying what it is, then the overlay."""
    import yaml

    seeds = study_seeds(config, "calibration")
    head = [
        "# The calibrated parameter set (leadercells.studies.calibration.study; docs/reproduction.md).",
        f"# Trial {int(best['trial'])} of study {_block(config).get('study_name', 'calibration')!r}: "
        f"{best['best_reason']}.",
    ]
    if _block(config).get("objective") == "held" and pd.notna(best.get("held")):
        head.append(f"# search: {int(best['held'])} of {len(_block(config)['loss']['claims'])} "
                    f"claim margins held, loss {best['loss']:.4g}, log distance {best['distance']:.4g}"
                    f" on seeds {format_level(seeds.start)}-{seeds[-1]} (search range).")
        if "race_held" in best:
            lost = best.get("lost_vs_table2") or "none"
            head.append(f"# race: {int(best['race_held'])} held, loss {best['race_loss']:.4g} on "
                        f"seeds {best['race_seeds']}; held by Table 2 and given up: {lost}.")
    else:
        head.append(
            f"# loss {best['loss']:.4g} = claims loss {best['claims_loss']:.4g} + "
            f"{float(_block(config)['loss'].get('distance_weight', 0.0)):g} x log distance "
            f"{best['distance']:.4g}; seeds {format_level(seeds.start)}-{seeds[-1]} (search range).")
    head += [
        "# Use: snakemake --cores 2 --configfile results/calibration/best.yaml (merged into the config).",
    ]
    return "\n".join(head) + "\n" + yaml.safe_dump(json.loads(json.dumps(overlay)), sort_keys=False)


def moves(config: Mapping, best: pd.Series) -> pd.DataFrame:
    """parameter, substrate, table2, calibrated, log2 ratio: each calibrated value against Table 2."""
    rows = []
    for col, v in best.items():
        if isinstance(col, str) and "@" in col and not col.startswith(("x_", "margin_", "estimate_", "term_")) \
                and pd.notna(v):
            p, sub = col.split("@", 1)
            t2 = table2_values(config, sub, [p])[p]
            rows.append({"parameter": p, "substrate": sub, "table2": t2, "calibrated": float(v),
                         "log2_ratio": math.log2(float(v) / t2)})
    return pd.DataFrame(rows)


def dimension_names(config: Mapping) -> Sequence[str]:
    return [d.name for d in calibration_dimensions(config)]


def frame_runs(config: Mapping, overlay: Mapping, paths: Sequence[str]) -> tuple[dict, int]:
    """Simulate Table 2 and the overlay's calibrated values on every substrate of the scenes (the
    calibration's first seed, hours and set:) and write the run files to `paths` (Table 2 runs
    first, then the calibrated ones, substrates in `scene_substrates` order).
    Returns ({'Table 2': {substrate: path}, 'calibrated': {...}}, seed)."""
    from ...core.simulate import simulate
    from ...planning.experiments import snapshot_times
    from ...core.io import write_dataset

    block = _block(config)
    subs = scene_substrates(config)
    seed = study_seeds(config, "calibration").start
    fixed = dict(block.get("set") or {})
    hours = float(block["hours"])
    if len(paths) != 2 * len(subs):
        raise ValueError(f"frame_runs: expected {2 * len(subs)} paths, got {len(paths)}")
    out: dict = {"Table 2": {}, "calibrated": {}}
    it = iter(paths)
    for label, over in (("Table 2", {}), ("calibrated", overlay.get("substrates") or {})):
        for sub in subs:
            path = next(it)
            ds = simulate(substrate=sub, seed=seed, hours=hours, config=config,
                          overrides={**dict(over.get(sub) or {}), **fixed},
                          record=snapshot_times(config, hours))
            write_dataset(ds, path)
            out[label][sub] = path
            print(f"{label}, {sub}: {path}", flush=True)
    return out, seed
