"""Hand-built tables with known verdicts for the claims' tests (tests/claims/): per-substrate
runs, sweeps, per-run event sums and regions, and a substrates table with two sweeps."""


import numpy as np
import pandas as pd

from leadercells.claims import verdicts as C

SUBS = C.SUBSTRATES


def substrates_table(means: dict, sd: float = 0.5, n: int = 6, seed: int = 0) -> pd.DataFrame:
    """Runs with the given per-substrate means of each measurement (normal, fixed sd)."""
    rng = np.random.default_rng(seed)
    rows = []
    for s in SUBS:
        for k in range(n):
            row = {"substrate": s, "seed": k, "run": f"{s}_seed{k}"}
            for col, m in means.items():
                row[col] = m[s] + sd * rng.standard_normal()
            rows.append(row)
    return pd.DataFrame(rows)


def sweep(key, levels, lead, area, sd=0.3, n=6, seed=1, detached=None):
    rng = np.random.default_rng(seed)
    rows = []
    for i, (lv, ld, a) in enumerate(zip(levels, lead, area)):
        for k in range(n):
            rows.append({key: lv, "seed": k, "leader_pct_border": ld + sd * rng.standard_normal(),
                         "normalised_area": a + 0.02 * rng.standard_normal(),
                         "detached_pct": 0.0 if detached is None else detached(i, k)})
    return pd.DataFrame(rows)


def inputs(**tables) -> C.ClaimInputs:
    return C.ClaimInputs(**tables)


def row(verdicts, claim):
    return verdicts.table.set_index("claim").loc[claim]


def per_run_table(effects: dict, n_runs=6, seed=0, noise=0.01):
    """A per_run.csv with, per substrate and run, the event, random-control and matched-control
    sums of each (event, quantity, lag) given as {(event, quantity, lag): (event, control, matched)}
    means; 10 samples per group and run, run-level noise."""
    rng = np.random.default_rng(seed)
    rows = []
    for s in SUBS:
        for k in range(n_runs):
            for (ev, q, lag), means in effects.items():
                for g, m in zip(("event", "control", "matched"), means):
                    v = m + noise * rng.standard_normal()
                    rows.append(dict(run=f"{s}_seed{k}", substrate=s, seed=k, event=ev, group=g,
                                     lag_min=float(lag), quantity=q, n=10, sum=10 * v,
                                     sum_sq=10 * v * v, n_negative=5 if v < 0 else 0))
    return pd.DataFrame(rows)


def regions_table(sheet=(0.2, 0.3, 0.4), edge=(0.4, 0.5, 0.6), deep=(0.0, 0.1, 0.2), n_runs=6):
    rng = np.random.default_rng(4)
    return pd.DataFrame([dict(run=f"{s}_seed{k}", substrate=s, seed=k,
                              order_sheet=sheet[i] + 0.01 * rng.standard_normal(),
                              order_edge=edge[i] + 0.01 * rng.standard_normal(),
                              order_deep=deep[i] + 0.01 * rng.standard_normal(), n_frames=41)
                         for i, s in enumerate(SUBS) for k in range(n_runs)])


ONSET_LAGS = (-120, -60, -30, -15, 0)


def onset_effects(order=(0.5, 0.4, 0.45), change=(0.05, 0.0, -0.01), level=(1.0, 1.0, 1.0)):
    e = {}
    for lag in ONSET_LAGS:
        e[("onset", "order_100um", lag)] = order
        e[("onset", "follower_density_behind", lag)] = level
    e[("onset", "follower_density_change", 0)] = change
    return e


def division_effects(before=(-0.02, 0.0, 0.0), after=(0.1, 0.0, 0.0)):
    e = {}
    for lag in (-60, -30, -15, 5):
        m = before if lag < 0 else after
        for q in ("divergence_site", "divergence_cells"):
            e[("division", q, lag)] = m
    e[("division", "dip_site", -15)] = (0.2, 0.15, 0.1)     # events, random, matched controls
    e[("division", "dip_cells", -15)] = (0.2, 0.15, 0.1)
    return e


def tables(seed, n=4, holes=False):
    """A substrates table with every observable and two sweeps; holes: NaNs, one substrate with
    a single finite run, and a sweep level where every run ties."""
    rng = np.random.default_rng(seed)
    cols = ("leader_pct_border", "normalised_area", "radial_velocity", "piv_velocity", "n_cells")
    rows = [{"substrate": s, "seed": k, **{c: rng.normal(i, 1.0 + i) for c in cols}}
            for i, s in enumerate(SUBS) for k in range(n)]
    subs = pd.DataFrame(rows)
    fmax = pd.DataFrame([{"substrate": "33kPa", "seed": k, "Fmax": lv,
                          "leader_pct_border": rng.normal(j, 1.0), "normalised_area": rng.normal(2 + j, 0.3)}
                         for j, lv in enumerate((1600.0, 2000.0, 2500.0)) for k in range(n)])
    fcable = pd.DataFrame([{"substrate": "33kPa", "seed": k, "Fcable": lv,
                            "leader_pct_border": rng.normal(0.5 * j, 1.0)}
                           for j, lv in enumerate((100.0, 900.0)) for k in range(n)])
    if holes:
        subs.loc[subs["substrate"] == "33kPa", "n_cells"] = [5.0] + [np.nan] * (n - 1)
        subs.loc[0, "piv_velocity"] = np.nan
        fcable.loc[fcable["Fcable"] == 100.0, "leader_pct_border"] = 1.0
        fcable.loc[fcable["Fcable"] == 900.0, "leader_pct_border"] = 1.0
    return {"substrates": subs, "fmax": fmax, "fcable": fcable}


def subs_table(values: dict, column="leader_pct_border") -> pd.DataFrame:
    """substrate -> list of values, one row per value."""
    return pd.DataFrame([{"substrate": s, "seed": i, column: v}
                         for s, vs in values.items() for i, v in enumerate(vs)])


def sweep_table(values: dict, x="Fcable", column="leader_pct_border") -> pd.DataFrame:
    return pd.DataFrame([{"substrate": "33kPa", x: lv, column: v}
                         for lv, vs in values.items() for v in vs])
