"""Tables of the numerics study from the jobs' rows: one row per run (with the statistical
errors), one per setting (with the Pareto flags), the observed orders and the stability summary.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from .errors import observed_order, pareto_front, statistical_error
from .plan import SHORTCUT_KEYS, Plan

PATHWISE_COLUMNS = ["pathwise_error_um", "pathwise_median_um", "pathwise_max_um", "n_jump",
                    "velocity_error_um_h", "pathwise_dt_error_um", "pathwise_dt_median_um",
                    "pathwise_dt_max_um", "n_jump_dt", "velocity_dt_error_um_h"]
SETTING_COLUMNS = ["setting", "kind", "shortcut", "scheme", "dt", "dt_label", *SHORTCUT_KEYS,
                   "border_interval_h", "density_interval_h", "bound_dt", "predicted_growth",
                   "graph_bound_dt", "graph_growth"]


def _is_default(df: pd.DataFrame, default: Mapping) -> pd.Series:
    ok = (df["scheme"] == default["integrator"]) & np.isclose(df["dt"], default["dt"])
    for k in SHORTCUT_KEYS:
        ok &= df[k] == default[k]
    return ok


def with_statistical_errors(table: pd.DataFrame, plan: Plan) -> pd.DataFrame:
    """Add stat_error_<m>, stat_z_<m> (per setting, repeated on its seeds' rows), stat_resolution
    (the largest over measurements) and stat_consistent to the statistical rows."""
    table = table.copy()
    st = table[table["part"] == "statistical"]
    ref = st[st["setting"] == plan.stat_reference.name]
    M = len(plan.measurements)
    for _name, g in st.groupby("setting", sort=False):
        res, consistent = [], True
        for m in plan.measurements:
            r = statistical_error(g[m].to_numpy(float) if m in g else [],
                                  ref[m].to_numpy(float) if m in ref else [],
                                  plan.significance, M)
            idx = g.index
            table.loc[idx, f"stat_error_{m}"] = r["error"]
            table.loc[idx, f"stat_z_{m}"] = r["z"]
            res.append(r["resolution"])
            consistent &= bool(r["consistent"])
        table.loc[g.index, "stat_resolution"] = np.nanmax(res) if np.isfinite(res).any() else np.nan
        table.loc[g.index, "stat_consistent"] = consistent and bool(g["stable"].all())
    return table


def settings_table(table: pd.DataFrame, plan: Plan) -> pd.DataFrame:
    """One row per setting: means over groups and seeds, the errors, the Pareto flag.

    cost_s_per_h: pathwise window cost (division off; mean over substrates and seeds);
    cost_16h_s_per_h: the statistical runs' cost; pathwise errors: means over groups; stat
    errors per measurement, their max, resolution and consistency; stable: every run of the
    setting ran; pareto: on the (cost_s_per_h, pathwise_error_um) front of the stable settings
    (the full scene, the reference, excluded), pareto_median: the same with the median error;
    default: the model's defaults.
    """
    keep = [c for c in SETTING_COLUMNS if c in table]
    rows = []
    for _name, g in table.groupby("setting", sort=False):
        rec = {c: g[c].iloc[0] for c in keep
               if c not in ("bound_dt", "predicted_growth", "graph_bound_dt", "graph_growth")}
        pw, st = g[g["part"] == "pathwise"], g[g["part"] == "statistical"]
        rec["stable"] = bool(g["stable"].all())
        rec["stable_pathwise"] = bool(pw["stable"].all()) if len(pw) else np.nan
        rec["stable_statistical"] = bool(st["stable"].all()) if len(st) else np.nan
        pw_ok, st_ok = len(pw) and pw["stable"].all(), len(st) and st["stable"].all()
        rec["cost_s_per_h"] = pw["cost_s_per_h"].mean() if pw_ok else np.nan
        rec["cost_16h_s_per_h"] = st["cost_s_per_h"].mean() if st_ok else np.nan
        for c in PATHWISE_COLUMNS:
            rec[c] = pw[c].mean() if len(pw) and c in pw and pw["stable"].all() else np.nan
        if len(st):
            for m in plan.measurements:
                for pre in ("stat_error_", "stat_z_"):
                    col = pre + m
                    rec[col] = st[col].iloc[0] if col in st else np.nan
            errs = [rec.get(f"stat_error_{m}", np.nan) for m in plan.measurements]
            rec["stat_error_max"] = np.nanmax(errs) if np.isfinite(errs).any() else np.nan
            rec["stat_resolution"] = st["stat_resolution"].iloc[0]
            rec["stat_consistent"] = bool(st["stat_consistent"].iloc[0])
            rec["n_seeds"] = int(st["stable"].sum())
        rows.append(rec)
    out = pd.DataFrame(rows)
    out["default"] = _is_default(out, plan.default)
    roles = {plan.full_scene.name: "full_scene", plan.ladder_reference.name: "ladder_reference",
             plan.stat_reference.name: "stat_reference"}
    out["reference"] = out["setting"].map(roles).fillna("")
    ok = out["stable_pathwise"].eq(True) & (out["kind"] != "full_scene")
    for col, err in (("pareto", "pathwise_error_um"), ("pareto_median", "pathwise_median_um")):
        front = pareto_front(out.loc[ok, "cost_s_per_h"], out.loc[ok, err])
        out[col] = False
        out.loc[out.index[ok][front], col] = True
    return out


def orders_table(table: pd.DataFrame, plan: Plan) -> pd.DataFrame:
    """Observed order per scheme (per substrate, and all substrates pooled) on the pathwise ladder.

    Slopes of log error against log dt (`observed_order`) over the stable ladder runs with
    min_ratio x dt_fine <= dt <= max_dt (numerics.order_fit), the ladder reference excluded, for
    the RMS position error (`order`), the median over cells (`order_median`, robust to the few
    cells with a discontinuous force event) and the RMS velocity error (`order_velocity`), all
    against the ladder reference (the time step's error alone).
    """
    pw = table[(table["part"] == "pathwise") & (table["kind"] == "dt") & table["stable"]]
    sel = pw[(pw["dt"] >= plan.order_min_ratio * plan.dt_fine * (1 - 1e-9))
             & (pw["dt"] <= plan.order_max_dt * (1 + 1e-9))
             & (pw["setting"] != plan.ladder_reference.name)]
    out = []
    for scheme in dict.fromkeys(pw["scheme"]):
        g = sel[sel["scheme"] == scheme]
        for sub in ["all"] + list(dict.fromkeys(g["substrate"])):
            h = g if sub == "all" else g[g["substrate"] == sub]
            p, c, n = observed_order(h["dt"], h["pathwise_dt_error_um"])
            pm, cm, _ = observed_order(h["dt"], h["pathwise_dt_median_um"])
            pv, _, _ = observed_order(h["dt"], h["velocity_dt_error_um_h"])
            out.append({"scheme": scheme, "substrate": sub, "order": p, "prefactor_um": c,
                        "order_median": pm, "prefactor_median_um": cm, "order_velocity": pv,
                        "points": n, "dt_min": h["dt"].min() if len(h) else np.nan,
                        "dt_max": h["dt"].max() if len(h) else np.nan})
    return pd.DataFrame(out)


def build_tables(pathwise: Sequence[pd.DataFrame], statistical: Sequence[pd.DataFrame],
                 plan: Plan) -> dict[str, pd.DataFrame]:
    """table (one row per run), settings, orders and stability from the jobs' row tables."""
    table = pd.concat(list(pathwise) + list(statistical), ignore_index=True, sort=False)
    table["stable"] = table["stable"].astype(bool)
    table = with_statistical_errors(table, plan)
    table["default"] = _is_default(table, plan.default)
    first = ["part", "substrate", "seed", *SETTING_COLUMNS, "default", "stable", "cost_s_per_h",
             *PATHWISE_COLUMNS]
    stat_cols = [c for c in table if c.startswith("stat_")]
    rest = [c for c in table if c not in first and c not in stat_cols]
    table = table[[c for c in first if c in table] + stat_cols + rest]
    return {"table": table, "settings": settings_table(table, plan),
            "orders": orders_table(table, plan), "stability": stability_summary(table)}


def stability_summary(rows: pd.DataFrame) -> pd.DataFrame:
    """Per part x scheme x substrate: the largest stable and smallest failing dt of the ladder.

    rows: one row per run with columns part, scheme, substrate, dt, kind, stable, bound_dt,
    predicted_growth, fail_t_h, fail_step, growth_factor and optionally graph_bound_dt,
    graph_growth (from `linear_rates` at the seeding). Only kind == 'dt' rows count (the
    ladders); a dt is stable when every run at it ran. Returns columns part, scheme, substrate,
    bound_dt, graph_bound_dt (taken from the pathwise rows of the same scheme and substrate where
    a part lacks it), largest_stable_dt, smallest_failing_dt, stable_to_bound (largest stable /
    bound), n_dt, n_failed, and for the first failing run at the smallest failing dt: fail_t_h,
    fail_steps, growth_factor, predicted_growth, graph_growth.
    """
    out = []
    ladder = rows[rows["kind"] == "dt"]
    graph = {}
    if "graph_bound_dt" in ladder:
        pw = ladder[ladder["part"] == "pathwise"]
        graph = pw.groupby(["scheme", "substrate"])["graph_bound_dt"].first().to_dict()
    for (part, scheme, sub), g in ladder.groupby(["part", "scheme", "substrate"], sort=False):
        by_dt = g.groupby("dt")["stable"].agg(lambda v: bool(np.all(v.astype(bool))))
        stable = by_dt.index[by_dt.to_numpy(bool)]
        failing = by_dt.index[~by_dt.to_numpy(bool)]
        bound = float(g["bound_dt"].iloc[0]) if "bound_dt" in g else np.nan
        gb = g["graph_bound_dt"].iloc[0] if "graph_bound_dt" in g else np.nan
        if not np.isfinite(gb):
            gb = graph.get((scheme, sub), np.nan)
        rec = {"part": part, "scheme": scheme, "substrate": sub, "bound_dt": bound,
               "graph_bound_dt": gb,
               "largest_stable_dt": float(stable.max()) if len(stable) else np.nan,
               "smallest_failing_dt": float(failing.min()) if len(failing) else np.nan,
               "n_dt": len(by_dt), "n_failed": int(len(failing))}
        rec["stable_to_bound"] = (rec["largest_stable_dt"] / bound if np.isfinite(bound)
                                  else np.nan)
        if len(failing):
            f = g[np.isclose(g["dt"], failing.min()) & ~g["stable"].astype(bool)].iloc[0]
            rec.update(fail_t_h=f.get("fail_t_h", np.nan), fail_steps=f.get("fail_step", np.nan),
                       growth_factor=f.get("growth_factor", np.nan),
                       predicted_growth=f.get("predicted_growth", np.nan),
                       graph_growth=f.get("graph_growth", np.nan))
        out.append(rec)
    return pd.DataFrame(out)
