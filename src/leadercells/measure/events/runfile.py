"""The plain (time, cell) arrays of one run file (docs/netcdf.md) that the event analysis reads."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..fields import run_params
from ..observables import frame_times


@dataclass
class RunArrays:
    """The (T, N) arrays of one run: T frames (``times`` (T,) h, evenly spaced ``spacing`` h) and
    N cells (``ids`` (N,), ``parent`` (N,) column index of the mother or -1, ``birth_time`` (N,) h).
    ``x``, ``y`` um (NaN where not alive), ``border``, ``leader``, ``detached`` bool, ``border_rank``
    int (-1 off the loop), ``H`` 1/um (the border curvature, NaN off the loop), ``density``
    1/um^2 (the model's Gaussian density, the rho of Eqs 3 and 7). ``rho0`` (1/um^2), ``r_cut``
    (um) from the run's parameters."""
    name: str
    substrate: str
    seed: int
    times: np.ndarray
    spacing: float
    ids: np.ndarray
    parent: np.ndarray
    birth_time: np.ndarray
    x: np.ndarray
    y: np.ndarray
    border: np.ndarray
    border_rank: np.ndarray
    leader: np.ndarray
    detached: np.ndarray
    H: np.ndarray
    density: np.ndarray
    rho0: float
    r_cut: float

    @property
    def alive(self) -> np.ndarray:
        return np.isfinite(self.x) & np.isfinite(self.y)

    def frame(self, k: int) -> dict:
        """Frame ``k`` as ``observables.frame`` returns it (alive cells only), plus ``cols`` (M,),
        the column index of each alive cell."""
        cols = np.flatnonzero(np.isfinite(self.x[k]) & np.isfinite(self.y[k]))
        return {"time": float(self.times[k]), "cols": cols, "ids": self.ids[cols],
                "xy": np.column_stack([self.x[k, cols], self.y[k, cols]]),
                "border": self.border[k, cols], "border_rank": self.border_rank[k, cols],
                "detached": self.detached[k, cols]}


def even_spacing(times: np.ndarray) -> float:
    """The frame spacing (h) of evenly spaced ``times`` (T,); ValueError otherwise."""
    if times.size < 2:
        raise ValueError(f"event analysis needs at least 2 frames, got {times.size}")
    d = np.diff(times)
    if not np.allclose(d, d[0], rtol=1e-6, atol=1e-9) or not d[0] > 0:
        raise ValueError("event analysis needs evenly spaced frames (record: full); got spacings "
                         f"from {d.min():.6g} to {d.max():.6g} h")
    return float(d[0])


def run_arrays(ds, name: str = "") -> RunArrays:
    """The plain arrays of a run Dataset (docs/netcdf.md)."""
    need = ("x", "y", "border", "border_rank", "leader", "detached", "H", "density", "parent",
            "birth_time")
    missing = [v for v in need if v not in ds.variables]
    if missing:
        raise KeyError(f"{name or 'run'}: dataset lacks variable(s) {missing} (see docs/netcdf.md)")
    times = frame_times(ds)
    ids = np.asarray(ds["cell"].values).astype(np.int64)
    col_of = {int(c): i for i, c in enumerate(ids)}
    parent_id = np.asarray(ds["parent"].values).astype(np.int64)
    parent = np.array([col_of.get(int(p), -1) if p >= 0 else -1 for p in parent_id], dtype=np.int64)
    params = run_params(ds)

    def get(v, dtype):
        return np.asarray(ds[v].values).astype(dtype)

    return RunArrays(
        name=name, substrate=str(ds.attrs.get("substrate", "")), seed=int(ds.attrs.get("seed", -1)),
        times=times, spacing=even_spacing(times), ids=ids, parent=parent,
        birth_time=get("birth_time", np.float64), x=get("x", np.float64), y=get("y", np.float64),
        border=get("border", np.int64) != 0, border_rank=get("border_rank", np.int64),
        leader=get("leader", np.int64) != 0, detached=get("detached", np.int64) != 0,
        H=get("H", np.float64), density=get("density", np.float64),
        rho0=float(params["rho0"]), r_cut=float(params["r_cut"]))
