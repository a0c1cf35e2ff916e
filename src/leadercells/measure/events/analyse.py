"""One run's events, their controls and every sample's maps and numbers (``analyse_run``)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..observables import border_polygon, points_in_polygon
from .config import lag_axis, map_axis
from .controls import CONTROL_GROUPS, COVARIATES, controls
from .detect import children, find_events
from .frame import SAMPLED, frame_data, sample_frame
from .quantities import (
    CELL_QUANTITIES,
    MAP_QUANTITIES,
    follower_density_behind,
    local_divergence,
    map_quantities,
    quantities,
    region_order,
)
from .runfile import RunArrays

EVENTS = ("onset", "division")
GROUPS = ("event",) + CONTROL_GROUPS
MAP_FIELDS = ("order", "divergence", "vorticity", "density_rel", "vx", "vy")
SELECT_FIELD = {"onset": "order", "division": "divergence"}  # picks the representative event
#: every per-sample number, in the column order of results/events/samples.csv
QUANTITY_COLUMNS = tuple(dict.fromkeys(q for ev in EVENTS for q in quantities(ev)))
SAMPLE_COLUMNS = (["event", "index", "group", "col", "cell", "lag", "frame", "event_frame",
                   "match_frame", *COVARIATES] + list(QUANTITY_COLUMNS))
REGION_COLUMNS = ["run", "substrate", "seed", "order_edge", "order_deep", "order_sheet", "n_frames"]


def lag_frames(lags_min, spacing: float) -> np.ndarray:
    """Whole frames of each lag (min) at a frame spacing of ``spacing`` h."""
    return np.array([int(round(lag / 60.0 / spacing)) for lag in lags_min], dtype=int)


def _expand(run: RunArrays, base: pd.DataFrame, cfg: dict) -> pd.DataFrame:
    """One row per base sample and lag whose frame lies in the record."""
    lags = {"onset": cfg["onset_lags_min"], "division": cfg["division_lags_min"]}
    T = run.times.size
    parts = []
    for ev in EVENTS:
        b = base[base["event"] == ev]
        for lag, sh in zip(lags[ev], lag_frames(lags[ev], run.spacing)):
            frame = b["frame"].to_numpy() + sh
            keep = (frame >= 0) & (frame < T)
            parts.append(b[keep].assign(lag=float(lag), event_frame=b["frame"][keep],
                                        frame=frame[keep]))
    s = pd.concat(parts, ignore_index=True) if parts else base.assign(lag=[], event_frame=[])
    s["cell"] = run.ids[s["col"].to_numpy(int)] if len(s) else []
    return s


def _derived(samples: pd.DataFrame, cfg: dict) -> None:
    """The per-event numbers over lags (``quantities.DERIVED``), in place: the change of
    ``follower_density_behind`` from the earliest to the latest onset lag, on the latest lag's row;
    ``dip_site`` / ``dip_cells``: 1 if ``divergence_site`` / ``divergence_cells`` is negative at
    every division lag before 0 (0 if not; NaN if a lag is missing), on the last such lag's row."""
    key = ["event", "index", "group", "col"]
    for name in ("follower_density_change", "dip_site", "dip_cells"):
        samples[name] = np.nan
    on = samples[samples["event"] == "onset"]
    if len(on):
        first, last = min(cfg["onset_lags_min"]), max(cfg["onset_lags_min"])
        wide = on.pivot_table(index=key, columns="lag", values="follower_density_behind",
                              aggfunc="first", dropna=False)
        if first in wide and last in wide:
            change = (wide[last] - wide[first]).rename("v")
            rows = on[on["lag"] == last]
            val = rows[key].merge(change.reset_index(), on=key, how="left")["v"].to_numpy()
            samples.loc[rows.index, "follower_density_change"] = val
    div = samples[samples["event"] == "division"]
    before = sorted(lag for lag in cfg["division_lags_min"] if lag < 0)
    if len(div) and before:
        for src, name in (("divergence_site", "dip_site"), ("divergence_cells", "dip_cells")):
            wide = div[div["lag"] < 0].pivot_table(index=key, columns="lag", values=src,
                                                   aggfunc="first", dropna=False)
            wide = wide.reindex(columns=before)
            vals = wide.to_numpy(float)
            dip = np.where(np.isfinite(vals).all(axis=1), (vals < 0).all(axis=1).astype(float),
                           np.nan)
            dip = pd.Series(dip, index=wide.index, name="v").reset_index()
            rows = div[div["lag"] == before[-1]]
            val = rows[key].merge(dip, on=key, how="left")["v"].to_numpy()
            samples.loc[rows.index, name] = val


def _regions(fd: dict, cfg: dict) -> dict:
    f, fields = fd["frame"], fd["fields"]
    loop = border_polygon(f["xy"], f["border_rank"])
    X, Y = np.meshgrid(fields["x"], fields["y"])
    if loop.shape[0] >= 3:
        inside = points_in_polygon(np.column_stack([X.ravel(), Y.ravel()]), loop).reshape(X.shape)
    else:
        inside = np.zeros(X.shape, bool)
    return region_order(fields["order"], fields["border_distance"], inside, cfg["edge_width"],
                        cfg["deep_interior"])


def analyse_run(run: RunArrays, cfg: dict) -> dict:
    """Events of one run, the maps and numbers of every event and control sample at every lag,
    and the run's order parameter by region.

    Each event and each of its controls (``controls.controls``: random and matched) is a sample,
    taken at every lag of its event type whose frame lies in the record. Fields are computed only
    at the frames some sample needs (``frame.frame_data``) and at the region frames (every
    ``region_interval`` h from t = 0).

    Returns a dict: ``name``, ``substrate``, ``seed``; ``onsets``, ``divisions`` (DataFrames, see
    ``detect.find_events``); ``samples`` (DataFrame, the columns ``SAMPLE_COLUMNS``: one row per
    sample and lag, ``lag`` in min, ``frame`` the sample's frame, ``event_frame`` the event's);
    ``sums``, ``counts``: field -> (2, L, 3, n, n) sum and number of the finite map values per
    (event type, lag of ``lag_axis``, group, v, u); ``select``: event type -> (S_e, n, n) float32
    maps of ``SELECT_FIELD`` of the event-group rows of ``samples`` (in order); ``regions``: the
    run's row of results/events/order_regions.csv (``REGION_COLUMNS``).
    """
    onsets, divs = find_events(run, cfg)
    samples = _expand(run, controls(run, onsets, divs, cfg), cfg)
    axis = map_axis(cfg)
    n = axis.size
    maps = np.full((len(SAMPLED), len(samples), n, n), np.nan, dtype=np.float32)
    cell_q = {q: np.full(len(samples), np.nan) for ev in EVENTS for q in CELL_QUANTITIES[ev]}
    kids = children(run.parent)
    step = max(1, int(round(cfg["region_interval"] / run.spacing)))
    region_frames = set(range(0, run.times.size, step))
    by_frame = samples.groupby("frame").indices if len(samples) else {}
    cols = samples["col"].to_numpy(int)
    onset = (samples["event"] == "onset").to_numpy()
    regions = []
    for k in sorted(set(by_frame) | region_frames):
        idx = by_frame.get(k, np.empty(0, dtype=np.int64))
        fd = frame_data(run, int(k), cfg, bool(onset[idx].any()) or k in region_frames)
        if k in region_frames:
            regions.append(_regions(fd, cfg))
        if not idx.size:
            continue
        got, centre, e_v = sample_frame(run, fd, int(k), cols[idx], cfg, kids)
        maps[:, idx] = got
        f = fd["frame"]
        mid, vel = fd["flow"]
        for r, i in enumerate(idx):
            if onset[i]:
                cell_q["follower_density_behind"][i] = follower_density_behind(
                    f["xy"], fd["density_rel"], fd["follower"], centre[r], e_v[r],
                    cfg["behind_width"], cfg["behind_depth"])
            else:
                cell_q["divergence_cells"][i] = local_divergence(mid, vel, centre[r],
                                                                 cfg["flow_radius"])
    maps = dict(zip(SAMPLED, maps))
    mq = map_quantities(maps, axis, cfg)
    for q in QUANTITY_COLUMNS:
        samples[q] = np.nan
    for ev in EVENTS:
        rows = (samples["event"] == ev).to_numpy()
        for q in MAP_QUANTITIES[ev]:
            samples.loc[rows, q] = mq[q][rows]
    for q, v in cell_q.items():
        samples[q] = v
    _derived(samples, cfg)
    samples = samples[SAMPLE_COLUMNS]

    lag_ax = lag_axis(cfg)
    shape = (len(EVENTS), lag_ax.size, len(GROUPS), n, n)
    sums = {f: np.zeros(shape) for f in MAP_FIELDS}
    counts = {f: np.zeros(shape, dtype=np.int64) for f in MAP_FIELDS}
    if len(samples):
        for (ev, lag, group), idx in samples.groupby(["event", "lag", "group"]).indices.items():
            key = (EVENTS.index(ev), int(np.searchsorted(lag_ax, lag)), GROUPS.index(group))
            for f in MAP_FIELDS:
                m = maps[f][idx]
                sums[f][key] = np.nansum(m, axis=0, dtype=np.float64)
                counts[f][key] = np.isfinite(m).sum(axis=0)
    select = {ev: maps[SELECT_FIELD[ev]][((samples["event"] == ev) & (samples["group"] == "event")).to_numpy()]
              for ev in EVENTS}
    reg = pd.DataFrame(regions)
    region_row = {"run": run.name, "substrate": run.substrate, "seed": run.seed,
                  **{c: float(reg[c].mean()) if len(reg) and reg[c].notna().any() else float("nan")
                     for c in ("order_edge", "order_deep", "order_sheet")},
                  "n_frames": len(reg)}
    return {"name": run.name, "substrate": run.substrate, "seed": run.seed, "onsets": onsets,
            "divisions": divs, "samples": samples, "sums": sums, "counts": counts,
            "select": select, "regions": region_row}
