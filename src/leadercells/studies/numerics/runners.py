"""Runners of the numerics study: they call the simulator and return row tables (one row per
run); the workflow scripts are thin adapters around `run_pathwise_group` and
`run_statistical_job`. This module sits at the run layer (it imports the simulator and the
measurements); the rest of the package sits below the simulator.
Units: um, h.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Mapping

import numpy as np
import pandas as pd

from ...config.params import resolve_params
from ...core.simulate import NumericalInstability, simulate
from ...measure.observables import frame, measure_run
from ...model.noise import coarse_noise
from ...model.streams import NUMERICS_NOISE, run_seed_sequence
from .errors import pathwise_error, pathwise_error_stats
from .plan import (
    PATHWISE_T0,
    SHORTCUT_KEYS,
    Plan,
    Setting,
    StatJob,
    dt_label,
    stat_frames,
    stat_stream,
    study_plan,
)
from .stability import (
    amplification,
    failure_info,
    linear_bound,
    linear_growth,
    linear_rates,
    stability_bound,
    stiffest_rate,
)


def _noise(plan: Plan, substrate: str, seed: int, n_cells: int) -> np.ndarray:
    """Standard normals on the finest dt for the pathwise window: (K, N, 2)."""
    ss = run_seed_sequence(seed, substrate, NUMERICS_NOISE)
    k = int(round(plan.window / plan.dt_fine))
    return np.random.default_rng(ss).standard_normal((k, n_cells, 2))


def _setting_columns(s: Setting, p) -> dict:
    cols = {"setting": s.name, "kind": s.kind, "shortcut": s.label, "scheme": s.scheme,
            "dt": s.dt, "dt_label": dt_label(s.dt)}
    for k in SHORTCUT_KEYS:
        cols[k] = getattr(p, k)
    cols["border_interval_h"] = p.border_interval * p.dt
    cols["density_interval_h"] = p.density_interval * p.dt
    bound = stability_bound(s.scheme, stiffest_rate(p))
    cols["bound_dt"] = np.nan if bound is None else bound
    cols["predicted_growth"] = amplification(s.scheme, s.dt, p.alpha, p.beta)
    return cols


def _simulate(substrate, seed, hours, p, record, noise_xi=None, stream=0):
    """One run: (Dataset or None, run columns, speed trace of a failure or None)."""
    t0 = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            ds = simulate(substrate, seed, hours=hours, params=p, record=record,
                          noise_xi=noise_xi, stream=stream)
        except NumericalInstability as err:
            wall = time.perf_counter() - t0
            info = failure_info(err)
            info.update(hours=hours, wall_time_s=wall,
                        cost_s_per_h=np.nan, warned=bool(caught))
            trace = np.asarray(err.speed_trace, float).reshape(-1, 2)
            return None, info, trace
    cols = {"stable": True, "hours": hours, "wall_time_s": float(ds.attrs["wall_time_s"]),
            "cost_s_per_h": float(ds.attrs["wall_time_s"]) / hours, "steps": int(ds.attrs["steps"]),
            "warned": bool(caught)}
    for k, v in ds.attrs.items():
        if k.startswith("cost_") and k.endswith("_s"):
            cols[f"{k[:-2]}_s_per_h"] = float(v) / hours
    return ds, cols, None


def _end_state(ds, t):

    f = frame(ds, t)
    order = np.argsort(f["ids"])
    return f["xy"][order], f["v"][order]


def run_pathwise_group(config: Mapping, substrate: str, seed: int,
                       plan: Plan | None = None, log=print) -> tuple[pd.DataFrame, list]:
    """Every pathwise setting on one (substrate, seed): rows and the failure speed traces.

    Division off (T0 = 1e12); every run starts from the same Table 1 seeding (same seed and
    substrate) and sees the same OU noise path. Rows: one per setting with the run columns,
    pathwise_error_um / velocity_error_um_h against the full scene and pathwise_dt_error_um /
    velocity_dt_error_um_h against the ladder reference (NaN for a failed run).
    """
    plan = plan or study_plan(config)
    base = resolve_params(config, substrate, {"T0": PATHWISE_T0})
    xi_fine = _noise(plan, substrate, seed, base.n_cells)
    W = plan.window
    rows, traces, ends = [], [], {}
    rates = None  # of the linear velocity operator at the shared seeding
    for s in plan.pathwise:
        p = resolve_params(config, substrate, {**s.overrides(), "T0": PATHWISE_T0,
                                               "record_interval": W})
        m = int(round(s.dt / plan.dt_fine))
        xi = xi_fine if m == 1 else coarse_noise(xi_fine, m, plan.dt_fine, p.tau)
        ds, cols, trace = _simulate(substrate, seed, W, p, [0.0, W], xi)
        row = {"part": "pathwise", "substrate": substrate, "seed": seed,
               **_setting_columns(s, p), **cols}
        if ds is not None:
            ends[s.name] = _end_state(ds, W)
        else:
            traces.append({"part": "pathwise", "substrate": substrate, "seed": seed,
                           "setting": s.name, "scheme": s.scheme, "dt": s.dt,
                           "trace": trace.tolist()})
        if rates is None and ds is not None:
            rates = linear_rates(_end_state(ds, 0.0)[0], p)
        rows.append(row)
        log(f"{substrate} seed {seed} {s.name}: "
            + (f"{cols['cost_s_per_h']:.3g} s/h" if ds is not None
               else f"FAILED {cols['failure']}"))
    for row in rows:
        row["graph_bound_dt"] = linear_bound(row["scheme"], rates) if rates is not None else np.nan
        row["graph_growth"] = (linear_growth(row["scheme"], row["dt"], rates)
                               if rates is not None else np.nan)
        for ref, suffix in ((plan.full_scene.name, ""), (plan.ladder_reference.name, "_dt")):
            ok = row["setting"] in ends and ref in ends
            (x, v), (x_ref, v_ref) = (ends[row["setting"]], ends[ref]) if ok else ((0, 0), (1, 1))
            e = pathwise_error_stats(x, x_ref, plan.jump_um) if ok else {}
            row[f"pathwise{suffix}_error_um"] = e.get("rms", np.nan)
            row[f"pathwise{suffix}_median_um"] = e.get("median", np.nan)
            row[f"pathwise{suffix}_max_um"] = e.get("max", np.nan)
            row[f"n_jump{suffix}"] = e.get("n_jump", np.nan)
            row[f"velocity{suffix}_error_um_h"] = pathwise_error(v, v_ref) if ok else np.nan
    return pd.DataFrame(rows), traces


def run_statistical_job(config: Mapping, job: StatJob, plan: Plan | None = None,
                        log=print) -> tuple[pd.DataFrame, list]:
    """The seeds of one statistical setting: per seed the run columns and the measurements."""
    plan = plan or study_plan(config)
    s, sub = job.setting, plan.stat_substrate
    analysis = config.get("analysis") or {}
    rows, traces = [], []
    for seed in job.seeds:
        frames = stat_frames(plan, s.dt)
        p = resolve_params(config, sub, {**s.overrides(), "record_interval": plan.stat_hours})
        ds, cols, trace = _simulate(sub, seed, plan.stat_hours, p, frames,
                                    stream=stat_stream(s, plan))
        cols["stream"] = stat_stream(s, plan)
        row = {"part": "statistical", "substrate": sub, "seed": seed, **_setting_columns(s, p),
               **cols}
        if ds is not None:
            values = measure_run(ds, plan.measure_time, tuple(analysis.get("band", (50, 100))),
                                 frames[2] - frames[1], float(analysis.get("piv_grid", 16.0)))
            row.update({m: values[m] for m in plan.measurements})
            row["piv_dt_h"] = values["piv_dt_h"]
        else:
            traces.append({"part": "statistical", "substrate": sub, "seed": seed,
                           "setting": s.name, "scheme": s.scheme, "dt": s.dt,
                           "trace": trace.tolist()})
        rows.append(row)
        log(f"{s.name} seed {seed}: " + (f"{cols['cost_s_per_h']:.3g} s/h" if ds is not None
                                         else f"FAILED {cols['failure']}"))
    return pd.DataFrame(rows), traces


