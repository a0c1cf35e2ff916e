"""The run file's contract (docs/netcdf.md): what a run records and the Dataset it becomes.

`Recorder` gathers per-cell frames, per-time summaries and the lineage while a run goes;
`Recorder.to_dataset` builds the `xarray.Dataset` with every variable's dims, dtype, units and
long name and the run's attrs. `io.write_dataset` writes it, `io.read_dataset` reads it back.
Anyone who produces this Dataset can use the measurements. Units: um, h.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..config.params import Params
from ..model.state import State
from ..version import __version__

if TYPE_CHECKING:
    import xarray as xr


@dataclass
class Recorder:
    """Frames (per-cell fields), per-time summaries and the lineage, gathered during a run.

    frames: one dict of per-cell arrays per frame time; summary: one tuple per summary time
    (t, n_cells, n_border, n_leaders, n_detached, max_step_displacement, mean_speed,
    n_sigma_clipped); lineage_parent / lineage_birth: arrays that concatenate, in id order, to
    the mother id and birth time (h) of every id.
    """

    frames: list = field(default_factory=list)
    summary: list = field(default_factory=list)
    lineage_parent: list = field(default_factory=list)
    lineage_birth: list = field(default_factory=list)
    checkpoints: list = field(default_factory=list)

    @classmethod
    def continuing(cls, parent: np.ndarray, birth: np.ndarray) -> Recorder:
        """An empty recorder whose lineage starts with that of ids 0 .. len(parent) - 1 (a run
        restarted from a checkpoint: parent (N,) mother ids, birth (N,) h, in id order)."""
        return cls(lineage_parent=[np.asarray(parent, dtype=np.int64)],
                   lineage_birth=[np.asarray(birth, dtype=float)])

    @classmethod
    def from_dataset(cls, ds) -> Recorder:
        """The recorder that made the run Dataset ``ds`` (its frames, summaries, lineage and
        checkpoints), to go on recording into: `to_dataset` of it gives ``ds``'s variables."""
        from .checkpoint import checkpoint_times, read_checkpoint

        rec = cls.continuing(ds["parent"].values, ds["birth_time"].values)
        ids_all = np.asarray(ds["cell"].values, dtype=np.int64)
        get = {v: np.asarray(ds[v].values) for v in ("x", "y", "vx", "vy", "border", "border_rank",
                                                    "leader", "detached", "H", "density")}
        for k, t in enumerate(np.asarray(ds["time"].values, dtype=float)):
            alive = np.isfinite(get["x"][k])
            rec.frames.append(dict(
                t=float(t), ids=ids_all[alive],
                x=np.column_stack([get["x"][k, alive], get["y"][k, alive]]),
                v=np.column_stack([get["vx"][k, alive], get["vy"][k, alive]]),
                border=get["border"][k, alive], rank=get["border_rank"][k, alive],
                leader=get["leader"][k, alive], detached=get["detached"][k, alive],
                H=get["H"][k, alive], density=get["density"][k, alive]))
        cols = ("n_cells", "n_border", "n_leaders", "n_detached", "max_step_displacement",
                "mean_speed", "n_sigma_clipped")
        summ = [np.asarray(ds["summary_time"].values, dtype=float)] + \
            [np.asarray(ds[c].values, dtype=float) for c in cols]
        rec.summary = [tuple(float(a[i]) for a in summ) for i in range(len(summ[0]))]
        rec.checkpoints = [read_checkpoint(ds, t) for t in checkpoint_times(ds)]
        return rec

    def seeded(self, st: State) -> None:
        """The lineage of the initial cells (ids 0 .. N-1 in index order)."""
        self.lineage_parent.append(st.parent.copy())
        self.lineage_birth.append(st.birth.copy())

    def born(self, st: State, first_id: int) -> None:
        """The lineage of the cells of `st` with ids >= first_id (born since), in id order."""
        new = np.flatnonzero(st.ids >= first_id)
        new = new[np.argsort(st.ids[new])]
        self.lineage_parent.append(st.parent[new])
        self.lineage_birth.append(st.birth[new])

    def frame(self, t: float, st: State, rho: np.ndarray, loop: np.ndarray, H: np.ndarray,
              detached: np.ndarray, leader: np.ndarray) -> None:
        """Every cell at time t (h): st's positions and velocities, density rho (N,) 1/um^2, the
        border loop (L,) with its H (L,) 1/um and leader mask (L,) bool, detached (N,) bool."""
        n = st.n
        border = np.zeros(n, dtype=np.int8)
        border[loop] = 1
        rank = np.full(n, -1, dtype=np.int16)
        rank[loop[::-1]] = np.arange(len(loop))[::-1]  # first visit wins for a pinch cell
        Hc = np.full(n, np.nan, dtype=np.float32)
        Hc[loop] = H
        lead = np.zeros(n, dtype=np.int8)
        lead[loop] = leader
        self.frames.append(dict(t=t, ids=st.ids.copy(), x=st.x.astype(np.float32),
                                v=st.v.astype(np.float32), border=border, rank=rank,
                                leader=lead, detached=detached.astype(np.int8), H=Hc,
                                density=rho.astype(np.float32)))

    def summarise(self, t: float, st: State, loop: np.ndarray, leader: np.ndarray,
                  detached: np.ndarray, max_step: float, n_clipped: int) -> None:
        """The summary at time t (h): counts of st's cells, of the border loop (L,), of its
        leaders (L,) bool and of detached (N,) bool cells; max_step (um) and n_clipped since the
        previous summary; the mean speed (um/h) of st."""
        self.summary.append((t, st.n, len(loop), int(leader.sum()), int(detached.sum()),
                             max_step, float(np.hypot(*st.v.T).mean()), n_clipped))

    def to_dataset(self, st: State, p: Params, substrate: str, seed: int, stream: int,
                   record_mode: str, n_steps: int, wall: float) -> xr.Dataset:
        """The run's Dataset (docs/netcdf.md); st: the final state (its next_id = cell count)."""
        n_ids = st.next_id
        nf = len(self.frames)
        times = np.array([f["t"] for f in self.frames])

        def grid(name, dtype, fill, col=None):
            a = np.full((nf, n_ids), fill, dtype=dtype)
            for k, f in enumerate(self.frames):
                a[k, f["ids"]] = f[name] if col is None else f[name][:, col]
            return a

        parent = np.concatenate(self.lineage_parent).astype(np.int64)
        birth = np.concatenate(self.lineage_birth).astype(float)
        assert len(parent) == n_ids
        summ = np.array(self.summary, dtype=float)
        fld = lambda a, units, long: (("time", "cell"), a,  # noqa: E731
                                      {"units": units, "long_name": long})
        cnt = lambda k, long: (("summary_time",), summ[:, k].astype(np.int32),  # noqa: E731
                               {"units": "1", "long_name": long})
        import xarray as xr  # here, not at import: `import leadercells` stays light

        ds = xr.Dataset(
            {
                "x": fld(grid("x", np.float32, np.nan, 0), "um", "position x"),
                "y": fld(grid("x", np.float32, np.nan, 1), "um", "position y"),
                "vx": fld(grid("v", np.float32, np.nan, 0), "um/h", "velocity x"),
                "vy": fld(grid("v", np.float32, np.nan, 1), "um/h", "velocity y"),
                "border": fld(grid("border", np.int8, 0), "1", "on the outer border loop"),
                "border_rank": fld(grid("rank", np.int16, -1), "1",
                                   "position on the counter-clockwise border loop (-1 off it)"),
                "leader": fld(grid("leader", np.int8, 0), "1", "leader cell (H < -Hmax)"),
                "detached": fld(grid("detached", np.int8, 0), "1",
                                "not connected to the main sheet"),
                "H": fld(grid("H", np.float32, np.nan), "1/um", "signed border curvature"),
                "density": fld(grid("density", np.float32, np.nan), "1/um^2", "Gaussian density"),
                "parent": (("cell",), parent, {"units": "1",
                                               "long_name": "mother id, -1 if seeded"}),
                "birth_time": (("cell",), birth, {"units": "h", "long_name": "birth time"}),
                "n_cells": cnt(1, "cells alive"),
                "n_border": cnt(2, "border cells"),
                "n_leaders": cnt(3, "leader cells"),
                "n_detached": cnt(4, "detached cells"),
                "max_step_displacement": (("summary_time",), summ[:, 5].astype(np.float32),
                                          {"units": "um", "long_name":
                                           "largest per-step displacement since the last summary"}),
                "mean_speed": (("summary_time",), summ[:, 6].astype(np.float32),
                               {"units": "um/h", "long_name": "mean cell speed"}),
                "n_sigma_clipped": (("summary_time",), summ[:, 7].astype(np.int32),
                                    {"units": "1", "long_name": "cell-steps with sigma(rho) "
                                     "clipped at 0 since the last summary"}),
            },
            coords={"time": ("time", times, {"units": "h", "long_name": "time"}),
                    "summary_time": ("summary_time", summ[:, 0],
                                     {"units": "h", "long_name": "time"}),
                    "cell": ("cell", np.arange(n_ids, dtype=np.int64), {"long_name": "cell id"})},
            attrs={"params": p.to_json(), "substrate": substrate, "seed": seed, "stream": stream,
                   "integrator": p.integrator, "dt": p.dt, "record": record_mode,
                   "leadercells_version": __version__, "Conventions": "CF-1.8",
                   "wall_time_s": wall, "steps": n_steps,
                   "steps_per_s": n_steps / wall if wall > 0 else np.nan,
                   "title": f"leadercells monolayer, {substrate}, seed {seed}"},
        )
        if self.checkpoints:
            from .checkpoint import checkpoint_variables

            variables, coords = checkpoint_variables(self.checkpoints, p.dt)
            ds = ds.assign_coords(coords).assign(variables)
        return ds
