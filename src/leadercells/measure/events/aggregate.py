"""All runs of an experiment together: the event tables (per sample, per run, per substrate), the
order by region, and the maps averaged over events and controls (docs/events.md)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from ...stats import bootstrap_rng, run_weights
from .analyse import (
    EVENTS,
    GROUPS,
    MAP_FIELDS,
    QUANTITY_COLUMNS,
    REGION_COLUMNS,
    SAMPLE_COLUMNS,
    SELECT_FIELD,
)
from .config import lag_axis, map_axis
from .controls import CONTROL_GROUPS
from .detect import DIVISION_COLUMNS, ONSET_COLUMNS
from .frame import sample_maps
from .quantities import quantities

#: the columns of results/events/samples.csv
SAMPLES_CSV_COLUMNS = (["run", "substrate", "seed"]
                       + [{"index": "event_index", "lag": "lag_min"}.get(c, c)
                          for c in SAMPLE_COLUMNS if c != "col"])
#: the columns of results/events/per_run.csv: per run, event type, group, lag and quantity, the
#: number of finite sample values, their sum, sum of squares and number below 0
PER_RUN_COLUMNS = ["run", "substrate", "seed", "event", "group", "lag_min", "quantity", "n", "sum",
                   "sum_sq", "n_negative"]
#: the columns of results/figures/events.csv
EVENT_TABLE_COLUMNS = ["substrate", "event", "lag_min", "quantity", "controls", "event_mean",
                       "control_mean", "difference", "ci_low", "ci_high", "n_events", "n_controls",
                       "n_runs", "event_negative_pct", "control_negative_pct"]
_UNITS = {"order": "1", "divergence": "1/h", "vorticity": "1/h", "density_rel": "1", "vx": "um/h",
          "vy": "um/h"}


def samples_table(results: list) -> pd.DataFrame:
    """Every sample of every run (``analyse_run``'s ``samples``), labelled by run: the rows of
    results/events/samples.csv (``SAMPLES_CSV_COLUMNS``)."""
    parts = [r["samples"].assign(run=r["name"], substrate=r["substrate"], seed=r["seed"])
             for r in results]
    s = pd.concat(parts, ignore_index=True) if parts else pd.DataFrame(columns=SAMPLE_COLUMNS + ["run", "substrate", "seed"])
    s = s.rename(columns={"index": "event_index", "lag": "lag_min"})
    return s[SAMPLES_CSV_COLUMNS]


def per_run_table(samples: pd.DataFrame) -> pd.DataFrame:
    """Per run, event type, group, lag and quantity: n (finite values), sum, sum_sq, n_negative
    (``PER_RUN_COLUMNS``), from a samples table (``samples_table``). Every claim on the events
    and every interval of events.csv is a function of this table, so it can be re-evaluated on any
    subset of runs."""
    keys = ["run", "substrate", "seed", "event", "group", "lag_min"]
    parts = []
    for ev in EVENTS:
        s = samples[samples["event"] == ev]
        if s.empty:
            continue
        long = s.melt(id_vars=keys, value_vars=list(quantities(ev)), var_name="quantity",
                      value_name="value")
        long = long[np.isfinite(long["value"].to_numpy(float))]
        long = long.assign(sq=long["value"] ** 2, neg=(long["value"] < 0).astype(int))
        g = long.groupby(keys + ["quantity"], sort=True)
        parts.append(pd.DataFrame({"n": g.size(), "sum": g["value"].sum(), "sum_sq": g["sq"].sum(),
                                   "n_negative": g["neg"].sum()}).reset_index())
    if not parts:
        return pd.DataFrame(columns=PER_RUN_COLUMNS)
    out = pd.concat(parts, ignore_index=True)[PER_RUN_COLUMNS]
    return out.sort_values(["substrate", "run", "event", "quantity", "lag_min", "group"],
                           ignore_index=True)


def event_table(per_run: pd.DataFrame, n_boot: int, seed: int, runs=None) -> pd.DataFrame:
    """Per substrate, event type, lag, quantity and control set (``matched`` or random
    ``control``): the pooled event and control means, their difference and its 95 % interval from
    ``n_boot`` resamples of whole runs (as ``leadercells.stats.bootstrap_difference``; one set of
    resamples per substrate, from ``stats.bootstrap_rng(seed, substrate)``), the sample counts and
    the percentage of samples below 0 in each group. ``runs``: keep only these run names (None:
    all). Rows: ``EVENT_TABLE_COLUMNS``. Vectorised over the table's (event, lag, quantity)
    groups: the claims call it on many subsets of runs."""
    pr = per_run if runs is None else per_run[per_run["run"].isin(set(runs))]
    parts = []
    for sub in dict.fromkeys(pr["substrate"]):
        g = pr[pr["substrate"] == sub]
        names = sorted(g["run"].unique())
        R = len(names)
        r = pd.Categorical(g["run"], categories=names).codes
        keys = g[["event", "lag_min", "quantity"]].drop_duplicates().reset_index(drop=True)
        k = g[["event", "lag_min", "quantity"]].merge(keys.reset_index(), how="left")["index"].to_numpy()
        grp = pd.Categorical(g["group"], categories=list(GROUPS)).codes
        acc = np.zeros((3, len(keys), len(GROUPS), R))            # sum, n, n_negative
        for a, col in enumerate(("sum", "n", "n_negative")):
            np.add.at(acc[a], (k, grp, r), g[col].to_numpy(float))
        W = run_weights(R, n_boot, bootstrap_rng(seed, sub))       # (B, R)
        tot = acc.sum(axis=3)                                      # (3, K, G)
        with np.errstate(invalid="ignore", divide="ignore"):
            boot_mean = (acc[0] @ W.T) / (acc[1] @ W.T)            # (K, G, B)
            mean = tot[0] / tot[1]
            neg = 100 * tot[2] / tot[1]
        ev = GROUPS.index("event")
        for ctrl in CONTROL_GROUPS:
            c = GROUPS.index(ctrl)
            d = boot_mean[:, ev] - boot_mean[:, c]                 # (K, B)
            ok = np.isfinite(d)
            lo = np.full(len(keys), np.nan)
            hi = np.full(len(keys), np.nan)
            for i in np.flatnonzero(ok.any(axis=1)):
                lo[i], hi[i] = np.percentile(d[i, ok[i]], [2.5, 97.5])
            parts.append(keys.assign(
                substrate=sub, controls=ctrl, event_mean=mean[:, ev], control_mean=mean[:, c],
                difference=mean[:, ev] - mean[:, c], ci_low=lo, ci_high=hi,
                n_events=tot[1, :, ev].astype(int), n_controls=tot[1, :, c].astype(int),
                n_runs=(acc[1, :, ev] > 0).sum(axis=1), event_negative_pct=neg[:, ev],
                control_negative_pct=neg[:, c]))
    out = pd.concat(parts, ignore_index=True)[EVENT_TABLE_COLUMNS] if parts else \
        pd.DataFrame(columns=EVENT_TABLE_COLUMNS)
    rank = {"substrate": {s: i for i, s in enumerate(dict.fromkeys(pr["substrate"]))},
            "event": {e: i for i, e in enumerate(EVENTS)},
            "quantity": {q: i for i, q in enumerate(QUANTITY_COLUMNS)},
            "controls": {c: i for i, c in enumerate(CONTROL_GROUPS)}}
    return out.sort_values(["substrate", "event", "quantity", "lag_min", "controls"],
                           key=lambda c: c.map(rank[c.name]) if c.name in rank else c,
                           kind="stable", ignore_index=True)


def regions_table(results: list) -> pd.DataFrame:
    """The per-run order parameter by region (results/events/order_regions.csv)."""
    return pd.DataFrame([r["regions"] for r in results], columns=REGION_COLUMNS)


def representative(results: list, cfg: dict, ev: str, mean_map: np.ndarray, lags: list):
    """(run index, event index) of the representative event of type ``ev`` among ``results``
    (one substrate): of the events with a sample at the most lags, the one whose
    ``SELECT_FIELD`` maps, over those lags, have the smallest mean squared difference from the
    average event maps ``mean_map`` (L_ev, n, n) (pixels finite in both); ties to the first run,
    then the first event. None if there is no event."""
    best, best_key = None, None
    for r, res in enumerate(results):
        s = res["samples"]
        rows = s[(s["event"] == ev) & (s["group"] == "event")].reset_index(drop=True)
        maps = res["select"][ev]
        for e, idx in rows.groupby("index").indices.items():
            lag_i = [lags.index(float(lag)) for lag in rows["lag"].to_numpy()[idx]]
            d = maps[idx] - mean_map[lag_i]
            ok = np.isfinite(d)
            msd = float((d[ok] ** 2).mean()) if ok.any() else np.inf
            key = (-len(idx), msd, r, int(e))
            if best_key is None or key < best_key:
                best, best_key = (r, int(e)), key
    return best


def combine(results: list, cfg: dict, load) -> dict:
    """The experiment's output tables and maps from ``analyse_run`` of each of its runs.

    ``load(name) -> RunArrays`` re-reads a run (the representative events' maps are sampled again,
    all fields at every lag). Returns a dict of DataFrames ``leader_onsets``, ``divisions``
    (``ONSET_COLUMNS``, ``DIVISION_COLUMNS``), ``samples``, ``per_run``, ``events`` (the rows of
    results/figures/events.csv), ``regions``, and ``maps`` (xarray.Dataset, docs/events.md).
    """
    onsets = pd.concat([r["onsets"] for r in results], ignore_index=True)[ONSET_COLUMNS] \
        if results else pd.DataFrame(columns=ONSET_COLUMNS)
    divs = pd.concat([r["divisions"] for r in results], ignore_index=True)[DIVISION_COLUMNS] \
        if results else pd.DataFrame(columns=DIVISION_COLUMNS)
    substrates = list(dict.fromkeys(r["substrate"] for r in results))
    lag_ax, axis = lag_axis(cfg), map_axis(cfg)
    n, L, G = axis.size, lag_ax.size, len(GROUPS)
    lags = {"onset": cfg["onset_lags_min"], "division": cfg["division_lags_min"]}
    dims = ("event", "substrate", "lag", "group", "v", "u")
    mean = {f: np.full((2, len(substrates), L, G, n, n), np.nan) for f in MAP_FIELDS}
    n_events = np.zeros((2, len(substrates), L, G), dtype=np.int64)
    n_runs = np.zeros_like(n_events)
    example = {f: np.full((2, len(substrates), L, n, n), np.nan) for f in MAP_FIELDS}
    ex_run = np.full((2, len(substrates)), "", dtype=object)
    ex_cell = np.full((2, len(substrates)), -1, dtype=np.int64)
    ex_time = np.full((2, len(substrates)), np.nan)
    for si, sub in enumerate(substrates):
        res = [r for r in results if r["substrate"] == sub]
        for f in MAP_FIELDS:
            tot = sum(r["sums"][f] for r in res)
            cnt = sum(r["counts"][f] for r in res)
            with np.errstate(invalid="ignore", divide="ignore"):
                mean[f][:, si] = np.where(cnt > 0, tot / np.maximum(cnt, 1), np.nan)
        allsamples = pd.concat([r["samples"].assign(_run=i) for i, r in enumerate(res)], ignore_index=True)
        for (ev, lag, group), g in allsamples.groupby(["event", "lag", "group"]):
            key = (EVENTS.index(ev), si, int(np.searchsorted(lag_ax, lag)), GROUPS.index(group))
            n_events[key], n_runs[key] = len(g), g["_run"].nunique()
        for ei, ev in enumerate(EVENTS):
            li = [int(np.searchsorted(lag_ax, lag)) for lag in lags[ev]]
            pick = representative(res, cfg, ev, mean[SELECT_FIELD[ev]][ei, si, li, 0], lags[ev])
            if pick is None:
                continue
            r, e = pick
            table = res[r]["onsets" if ev == "onset" else "divisions"].iloc[e]
            ex_run[ei, si] = res[r]["name"]
            ex_cell[ei, si] = int(table["cell"] if ev == "onset" else table["mother"])
            ex_time[ei, si] = float(table["onset_time"] if ev == "onset" else table["time"])
            s = res[r]["samples"]
            mine = s[(s["event"] == ev) & (s["group"] == "event") & (s["index"] == e)]
            got = sample_maps(load(res[r]["name"]), mine, cfg)
            for f in MAP_FIELDS:
                for j, lag in enumerate(mine["lag"]):
                    example[f][ei, si, int(np.searchsorted(lag_ax, lag))] = got[f][j]
    coords = {"event": list(EVENTS), "substrate": substrates, "lag": lag_ax, "group": list(GROUPS),
              "v": axis, "u": axis}
    data = {f: (dims, mean[f].astype(np.float32), {"units": _UNITS[f]}) for f in MAP_FIELDS}
    data["n_events"] = (dims[:4], n_events, {"units": "1", "long_name": "samples averaged"})
    data["n_runs"] = (dims[:4], n_runs, {"units": "1", "long_name": "runs with a sample"})
    for f in MAP_FIELDS:
        data[f"example_{f}"] = (("event", "substrate", "lag", "v", "u"), example[f].astype(np.float32),
                                {"units": _UNITS[f]})
    data["example_run"] = (("event", "substrate"), ex_run.astype(str))
    data["example_cell"] = (("event", "substrate"), ex_cell)
    data["example_time"] = (("event", "substrate"), ex_time, {"units": "h"})
    maps = xr.Dataset(data, coords=coords, attrs={
        "description": "event-frame maps around leader onsets and divisions (docs/events.md)",
        "map_radius_um": cfg["map_radius"], "map_grid_um": cfg["map_grid"],
        "piv_interval_h": cfg["piv_interval"], "piv_grid_um": cfg["piv_grid"]})
    maps["lag"].attrs["units"] = "min"
    maps["u"].attrs.update(units="um", long_name="across the outward direction")
    maps["v"].attrs.update(units="um", long_name="along the outward direction (up)")
    maps["group"].attrs["long_name"] = ("event: the events; control: random controls; matched: "
                                        "controls matched on the confounders")
    for ei, ev in enumerate(EVENTS):  # lags that do not apply to an event type
        off = ~np.isin(lag_ax, lags[ev])
        for f in MAP_FIELDS:
            maps[f].values[ei, :, off] = np.nan
    samples = samples_table(results)
    per_run = per_run_table(samples)
    return {"leader_onsets": onsets, "divisions": divs, "samples": samples, "per_run": per_run,
            "events": event_table(per_run, cfg["bootstrap"], cfg["seed"]),
            "regions": regions_table(results), "maps": maps}
