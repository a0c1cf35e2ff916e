"""The global sensitivity screen: Morris elementary effects (SALib) of every 16 h observable on
each substrate, over the parameter ranges of the config's `sensitivity:` block.

The design (`design_table`) is SALib's Morris sample of `trajectories` one-at-a-time paths
through the `ranges:` grid of `levels` levels, each path D + 1 points (D parameters): a factor
parameter is sampled as the log of its factor on the substrate's own value (Table 2), a range
parameter as its value. Every point runs on every substrate with the same `seeds` (from the search
range, `leadercells.planning.seeds`; common random numbers: every point sees the same seeding and noise
streams), 16 h, with the block's `set:` (e.g. dt, integrator) on top. The runs are split into
`chunks` jobs (`run_chunk`, in process), and `indices` reads them back: per (parameter,
observable, substrate) SALib's mu, mu_star (mean |elementary effect|), sigma (sd of the effects)
and a bootstrap interval of mu_star (`bootstrap` resamples of the trajectories, SALib's normal
interval at `confidence`). An elementary effect is the change of the observable when the
parameter moves by one grid step, divided by that step as a fraction of the range: mu_star is in
the observable's units per full range. A trajectory with a missing value (an unstable run, an
undefined velocity) is left out for that observable; `n_trajectories` says how many remain.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from ..config.checks import describe
from ..config.params import ConfigError
from ..planning.schema import check_block
from ..planning.seeds import study_seeds
from .search.evaluate import OBSERVABLES, Progress, Task, chunks, run_tasks
from .search.space import Dimension, check_run, dimensions, substrate_values, table2_values

__all__ = ["design_table", "indices", "morris_indices", "run_chunk",
           "screen_dimensions", "tasks", "validate_sensitivity"]

INDEX_COLUMNS = ["parameter", "observable", "substrate", "mu", "mu_star", "sigma", "mu_star_low",
                 "mu_star_high", "n_trajectories", "n_runs"]


def screen_dimensions(config: Mapping) -> list[Dimension]:
    block = config["sensitivity"]
    return dimensions(block["ranges"], block["substrates"], "sensitivity.ranges")


def validate_sensitivity(config: Mapping) -> None:
    """Check the `sensitivity:` block; ConfigError naming the key. Resolves every substrate at
    both ends of every range (with `set:`), so a bad value fails before any job."""
    block = config.get("sensitivity")
    if block is None:
        return
    check_block(block, "sensitivity")      # keys, types, minima, the observables: the schema
    subs = block["substrates"]
    known = config.get("substrates") or {}
    if any(s not in known for s in subs):
        raise ConfigError(f"sensitivity.substrates: expected a list of substrates of substrates: "
                          f"({', '.join(known)}), got {describe(subs)}")
    hours = block["hours"]
    if hours < float(config["analysis"]["measure_time"]):
        raise ConfigError(f"sensitivity.hours: expected a number >= analysis.measure_time, got "
                          f"{describe(hours)}")
    fixed = block.get("set") or {}
    dims = screen_dimensions(config)
    for sub in subs:
        try:
            base = table2_values(config, sub, [d.parameter for d in dims], fixed)
        except ConfigError as err:
            raise ConfigError(f"sensitivity.set ({sub}): {err}") from None
        for end in ("low", "high"):
            x = {d.name: getattr(d, end) for d in dims}
            check_run(config, sub, {**fixed, **substrate_values(dims, x, base, sub)}, hours,
                      f"sensitivity.ranges ({sub}, every range at its {end} end)", "sensitivity.hours")


def design_table(config: Mapping) -> pd.DataFrame:
    """The Morris design: one row per point (`point`, `trajectory`, then each dimension's
    coordinate: ln factor or value)."""
    from SALib.sample import morris as morris_sample

    block = config["sensitivity"]
    dims = screen_dimensions(config)
    problem = {"num_vars": len(dims), "names": [d.name for d in dims],
               "bounds": [[d.low, d.high] for d in dims]}
    X = morris_sample.sample(problem, N=int(block["trajectories"]),
                             num_levels=int(block.get("levels", 4)),
                             seed=int(block.get("design_seed", 0)))
    df = pd.DataFrame(X, columns=problem["names"])
    df.insert(0, "trajectory", np.arange(len(df)) // (len(dims) + 1))
    df.insert(0, "point", np.arange(len(df)))
    return df


def tasks(config: Mapping, design: pd.DataFrame) -> list[Task]:
    """Every run of the screen: point x substrate x seed, points outer."""
    block = config["sensitivity"]
    dims = screen_dimensions(config)
    fixed = dict(block.get("set") or {})
    seeds = list(study_seeds(config, "sensitivity"))
    base = {s: table2_values(config, s, [d.parameter for d in dims], fixed) for s in block["substrates"]}
    out = []
    for _, row in design.iterrows():
        x = {d.name: float(row[d.name]) for d in dims}
        for sub in block["substrates"]:
            over = {**fixed, **substrate_values(dims, x, base[sub], sub)}
            for seed in seeds:
                out.append(Task(sub, seed, float(block["hours"]), over, 0, {"point": int(row["point"])}))
    return out


def run_chunk(config: Mapping, design: pd.DataFrame, index: int, count: int,
              processes: int = 1) -> pd.DataFrame:
    """The rows of chunk `index` of `count` (every count-th run), simulated in process."""
    todo = chunks(tasks(config, design), index, count)
    progress = Progress(f"sensitivity chunk {index + 1}/{count}", len(todo))
    rows = run_tasks(config, todo, processes, progress=lambda d, n, r: progress(d))
    return pd.DataFrame(rows)


def morris_indices(names: Sequence[str], bounds: Sequence[Sequence[float]], X: np.ndarray,
                   Y: np.ndarray, levels: int = 4, bootstrap: int = 1000, confidence: float = 0.95,
                   seed: int = 0) -> pd.DataFrame:
    """SALib's Morris analysis of outputs Y (n_points,) at the design X (n_points, D), after
    leaving out every trajectory with a non-finite Y. One row per name: mu, mu_star, sigma,
    mu_star_low, mu_star_high (mu_star -+ SALib's bootstrap half-width), n_trajectories."""
    from SALib.analyze import morris as morris_analyze

    d = len(names)
    X, Y = np.asarray(X, float), np.asarray(Y, float)
    keep = np.isfinite(Y).reshape(-1, d + 1).all(axis=1)
    n = int(keep.sum())
    out = pd.DataFrame({"parameter": list(names)})
    if n < 2:
        for c in ("mu", "mu_star", "sigma", "mu_star_low", "mu_star_high"):
            out[c] = np.nan
        out["n_trajectories"] = n
        return out
    rows = np.repeat(keep, d + 1)
    problem = {"num_vars": d, "names": list(names), "bounds": [list(b) for b in bounds]}
    res = morris_analyze.analyze(problem, X[rows], Y[rows], num_resamples=int(bootstrap),
                                 conf_level=float(confidence), num_levels=int(levels),
                                 seed=int(seed))
    out["mu"] = np.asarray(res["mu"], float)
    out["mu_star"] = np.asarray(res["mu_star"], float)
    out["sigma"] = np.asarray(res["sigma"], float)
    conf = np.asarray(res["mu_star_conf"], float)
    out["mu_star_low"] = out["mu_star"] - conf
    out["mu_star_high"] = out["mu_star"] + conf
    out["n_trajectories"] = n
    return out


def indices(config: Mapping, design: pd.DataFrame, runs: pd.DataFrame) -> pd.DataFrame:
    """results/sensitivity/indices.csv: one row per (parameter, observable, substrate), columns
    INDEX_COLUMNS (n_runs: the runs behind the row's trajectories, seeds included)."""
    block = config["sensitivity"]
    dims = screen_dimensions(config)
    names = [d.name for d in dims]
    bounds = [[d.low, d.high] for d in dims]
    X = design.sort_values("point")[names].to_numpy(float)
    n_seeds = len(study_seeds(config, "sensitivity"))
    tables = []
    for sub in block["substrates"]:
        mine = runs[runs["substrate"].astype(str) == sub]
        for obs in block.get("observables", list(OBSERVABLES)):
            vals = pd.to_numeric(mine[obs], errors="coerce") if obs in mine else pd.Series(
                np.nan, index=mine.index)
            # mean over seeds per point; a point missing any seed's value is missing
            per = vals.groupby(mine["point"]).agg(lambda v: v.mean() if v.notna().all() else np.nan)
            Y = per.reindex(design["point"].sort_values()).to_numpy(float)
            t = morris_indices(names, bounds, X, Y, int(block.get("levels", 4)),
                               int(block.get("bootstrap", 1000)), float(block.get("confidence", 0.95)),
                               int(block.get("design_seed", 0)))
            t.insert(1, "observable", obs)
            t.insert(2, "substrate", sub)
            t["n_runs"] = t["n_trajectories"] * (len(dims) + 1) * n_seeds
            tables.append(t)
    return pd.DataFrame(pd.concat(tables, ignore_index=True), columns=INDEX_COLUMNS)
