"""Small synthetic files of the event contract (results/events/*), shared by the figure and video
tests: the event maps Dataset, the leader-onset table and tiny run Datasets."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import xarray as xr

SUBSTRATES = ("9.4kPa", "21kPa", "33kPa")
LAGS = (-120.0, -60.0, -30.0, -15.0, 0.0, 5.0)
ONSET_LAGS = (-120.0, -60.0, -30.0, -15.0, 0.0)
DIVISION_LAGS = (-60.0, -30.0, -15.0, 5.0)
AXIS = np.arange(-100.0, 101.0, 10.0)  # um
FIELDS = ("order", "divergence", "vorticity", "density_rel", "vx", "vy")


def maps(n_events: dict | None = None, n_runs: int = 3, seed: int = 0,
         substrates=SUBSTRATES) -> xr.Dataset:
    """Event maps with the contract's dims. n_events: {(event, substrate): count} (default 7 onsets
    and 11 divisions everywhere); a zero count leaves that substrate's maps and example all NaN.
    Controls count 4 per event; substrates: the substrate coordinate. Event means are the base
    value + v/100 (a gradient along the outward v), control means the base value."""
    rng = np.random.default_rng(seed)
    V, U = np.meshgrid(AXIS, AXIS, indexing="ij")
    disc = np.hypot(U, V) <= 100.0
    events, groups = ("onset", "division"), ("event", "control")
    shape = (2, len(substrates), len(LAGS), 2, AXIS.size, AXIS.size)
    base = {"order": 0.4, "divergence": 0.05, "vorticity": 0.0, "density_rel": 1.0, "vx": 0.0,
            "vy": 10.0}
    data = {name: np.full(shape, np.nan) for name in FIELDS}
    example = {name: np.full(shape[:3] + shape[4:], np.nan) for name in FIELDS}
    counts = np.zeros(shape[:4], dtype=np.int64)
    runs = np.zeros(shape[:4], dtype=np.int64)
    ex_run = np.full((2, len(substrates)), "", dtype=object)
    ex_cell = np.full((2, len(substrates)), -1, dtype=np.int64)
    ex_time = np.full((2, len(substrates)), np.nan)
    for e, event in enumerate(events):
        lags = ONSET_LAGS if event == "onset" else DIVISION_LAGS
        for s, sub in enumerate(substrates):
            n = (n_events or {}).get((event, sub), 7 if event == "onset" else 11)
            if n == 0:
                continue
            ex_run[e, s], ex_cell[e, s], ex_time[e, s] = f"{sub}_seed0", 10 + s, 5.0 + s
            for k, lag in enumerate(LAGS):
                if lag not in lags:
                    continue
                for g, group in enumerate(groups):
                    counts[e, s, k, g] = n if group == "event" else 4 * n
                    runs[e, s, k, g] = n_runs
                    for name in FIELDS:
                        grad = V / 100.0 if group == "event" else 0.0
                        data[name][e, s, k, g] = np.where(disc, base[name] + grad, np.nan)
                for name in FIELDS:
                    example[name][e, s, k] = np.where(disc, base[name] + rng.normal(0, 0.3, V.shape),
                                                      np.nan)
    cube = ("event", "substrate", "lag", "group", "v", "u")
    ds = xr.Dataset(
        {**{name: (cube, data[name]) for name in FIELDS},
         **{f"example_{name}": (("event", "substrate", "lag", "v", "u"), example[name])
            for name in FIELDS},
         "n_events": (cube[:4], counts), "n_runs": (cube[:4], runs),
         "example_run": (("event", "substrate"), ex_run.astype(str)),
         "example_cell": (("event", "substrate"), ex_cell),
         "example_time": (("event", "substrate"), ex_time)},
        coords={"event": list(events), "substrate": list(substrates), "lag": list(LAGS),
                "group": list(groups), "v": AXIS, "u": AXIS},
    )
    return ds


def run(substrate: str = "21kPa", seed: int = 0, n_frames: int = 13, n_cells: int = 30,
        dt: float = 1 / 12) -> xr.Dataset:
    """A tiny run Dataset (docs/netcdf.md): cells on a ring moving outward at 12 um/h; cell 0 a
    leader from frame 4 on; cell 1 divides at frame 6 into cells n_cells, n_cells + 1."""
    times = np.arange(n_frames) * dt
    n = n_cells + 2
    ang = np.linspace(0, 2 * np.pi, n_cells, endpoint=False)
    r = 80.0 + 12.0 * times[:, None]
    x = np.full((n_frames, n), np.nan)
    y = np.full((n_frames, n), np.nan)
    x[:, :n_cells], y[:, :n_cells] = r * np.cos(ang), r * np.sin(ang)
    x[6:, 1] = y[6:, 1] = np.nan
    for k, d in enumerate((-3.0, 3.0)):
        x[6:, n_cells + k] = r[6:, 0] * np.cos(ang[1]) + d
        y[6:, n_cells + k] = r[6:, 0] * np.sin(ang[1])
    alive = np.isfinite(x)
    vx = np.where(alive, 12.0 * np.cos(np.arctan2(y, x)), np.nan)
    vy = np.where(alive, 12.0 * np.sin(np.arctan2(y, x)), np.nan)
    leader = np.zeros((n_frames, n), np.int8)
    leader[4:, 0] = 1
    flags = alive.astype(np.int8)
    rank = np.where(alive, np.arange(n)[None, :], -1).astype(np.int16)
    parent = np.full(n, -1)
    parent[n_cells:] = 1
    birth = np.zeros(n)
    birth[n_cells:] = times[6]
    tc = ("time", "cell")
    return xr.Dataset(
        {"x": (tc, x.astype(np.float32)), "y": (tc, y.astype(np.float32)),
         "vx": (tc, vx.astype(np.float32)), "vy": (tc, vy.astype(np.float32)),
         "border": (tc, flags), "border_rank": (tc, rank), "leader": (tc, leader),
         "detached": (tc, np.zeros_like(flags)), "H": (tc, np.full(x.shape, np.nan, np.float32)),
         "density": (tc, np.where(alive, 0.004, np.nan).astype(np.float32)),
         "parent": ("cell", parent), "birth_time": ("cell", birth)},
        coords={"time": times, "cell": np.arange(n)},
        attrs={"substrate": substrate, "seed": seed, "params": json.dumps({"rho0": 0.004})},
    )


def onsets(rows: list[dict] | None = None) -> pd.DataFrame:
    """A leader-onset table with the contract's columns (default: the leader of :func:`run`)."""
    cols = ["run", "substrate", "seed", "cell", "onset_time", "x", "y", "duration", "origin",
            "path_length", "net_displacement", "tortuosity", "alive_start", "alive_end"]
    if rows is None:
        rows = [dict(run="21kPa_seed0", substrate="21kPa", seed=0, cell=0, onset_time=4 / 12,
                     x=84.0, y=0.0, duration=8 / 12, origin="border", path_length=12.0,
                     net_displacement=12.0, tortuosity=1.0, alive_start=0.0, alive_end=1.0)]
    return pd.DataFrame(rows, columns=cols)
