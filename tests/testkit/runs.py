"""Tiny run files per docs/netcdf.md for the tests that measure or draw runs."""

from __future__ import annotations

import json
import math

import numpy as np
import xarray as xr

from testkit import hex_disc


def _border(xy, shell):
    """border_rank for cells in the outer shell, counter-clockwise by polar angle."""
    r = np.hypot(xy[:, 0], xy[:, 1])
    on = np.flatnonzero(r > r.max() - shell)
    rank = np.full(len(xy), -1, dtype=np.int16)
    rank[on[np.argsort(np.arctan2(xy[on, 1], xy[on, 0]))]] = np.arange(len(on))
    return rank


def synthetic_run(substrate="21kPa", seed=0, spacing=18.0, radius=90.0, n_born=25):
    """A run file per docs/netcdf.md: frames at 0 and 16 h, a hexagonal disc of seeded cells
    (expanded by 1.3 at 16 h), some born cells, some leaders, border_rank set."""
    rng = np.random.default_rng(seed)
    xy0 = hex_disc(spacing, radius, 10.0)  # off the sector edges
    n0 = len(xy0)
    xy16 = 1.3 * xy0 + rng.normal(0, 0.5, xy0.shape)
    mothers = rng.choice(np.flatnonzero(np.hypot(*xy0.T) < radius - 2 * spacing), n_born,
                         replace=False)
    angle = np.radians(40.0)
    born = xy16[mothers] + 0.5 * 1.3 * spacing * np.array([math.cos(angle), math.sin(angle)])
    n = n0 + n_born
    x = np.full((2, n), np.nan, np.float32)
    y = np.full((2, n), np.nan, np.float32)
    x[0, :n0], y[0, :n0] = xy0.T
    x[1, :n0], y[1, :n0] = xy16.T
    x[1, n0:], y[1, n0:] = born.T
    rank = np.full((2, n), -1, np.int16)
    rank[0, :n0] = _border(xy0, 0.6 * spacing)
    rank[1] = _border(np.column_stack([x[1], y[1]]), 0.6 * 1.3 * spacing)
    border = (rank >= 0).astype(np.int8)
    leader = np.zeros((2, n), np.int8)
    leader[1, np.flatnonzero(rank[1] % 5 == 0)] = 1
    leader[1, rank[1] < 0] = 0
    zeros = np.zeros((2, n), np.int8)
    vel = np.where(np.isfinite(x), 1.0, np.nan).astype(np.float32)
    H = np.where(rank >= 0, -0.01, np.nan).astype(np.float32)
    params = {"diameter": 2 * radius + 10.0, "n_cells": n0, "r_cut": 25.0}
    return xr.Dataset(
        {"x": (("time", "cell"), x), "y": (("time", "cell"), y),
         "vx": (("time", "cell"), vel), "vy": (("time", "cell"), vel),
         "border": (("time", "cell"), border), "border_rank": (("time", "cell"), rank),
         "leader": (("time", "cell"), leader), "detached": (("time", "cell"), zeros),
         "H": (("time", "cell"), H),
         "density": (("time", "cell"), np.where(np.isfinite(x), 0.004, np.nan)),
         "parent": ("cell", np.r_[np.full(n0, -1), mothers].astype(np.int64)),
         "birth_time": ("cell", np.r_[np.zeros(n0), np.full(n_born, 8.0)])},
        coords={"time": [0.0, 16.0], "cell": np.arange(n)},
        attrs={"params": json.dumps(params), "substrate": substrate, "seed": seed},
    )
