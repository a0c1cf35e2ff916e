"""Checkpoints: what a run needs to continue exactly from a step, in a run file and in the side file
of a running job (docs/netcdf.md, "Checkpoints").

A `Checkpoint` holds what the next step reads, in row order (after a division rows and ids
differ): the `State` (x, v, eta in float64, ids, parent, birth, next_id, the sector angles), the
position of the noise and division generators (`model.streams.generator_words`), the caches a
step does not recompute at its start (the step counter, the density between its refreshes, the
border loop with its pinch repeats and the detached mask) and the summary's values at that step
(the largest displacement and the clipped count since the previous summary). The Verlet list is
not in a run file's checkpoints: it only proposes candidate pairs, and the neighbour relation a
step uses is the same from any valid list (tests/core/test_restart.py shows the continuation bit for
bit without it); a restarted run rebuilds it at its first step. The side file of a running job
(`write_side_file`) keeps it too, so that a killed run resumed from it counts the same rebuilds.

Run-file layout (dims ``checkpoint``, ``row``, ``loop_slot``, ``generator``, ``word``; float64
unless said): ``checkpoint_time`` (h), ``checkpoint_step``, ``checkpoint_rows``,
``checkpoint_next_id``, ``checkpoint_loop_length`` (int64), ``checkpoint_x``/``_y``/``_vx``/
``_vy``/``_eta_x``/``_eta_y``/``_birth``/``_density``/``_sector_angle`` (checkpoint, row),
``checkpoint_id``/``_parent`` (int64), ``checkpoint_detached`` (int8), ``checkpoint_loop``
(checkpoint, loop_slot) int64, ``checkpoint_rng`` (checkpoint, generator, word) uint64,
``checkpoint_max_step`` and ``checkpoint_clipped``. Rows past ``checkpoint_rows`` are padding.
"""

from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError, RunFileError
from ..model import streams
from ..model.border import Border
from ..model.neighbours import NeighbourList
from ..model.state import State

GENERATORS = ("noise", "division")
_ROW_FLOATS = {"x": ("x", 0), "y": ("x", 1), "vx": ("v", 0), "vy": ("v", 1),
               "eta_x": ("eta", 0), "eta_y": ("eta", 1)}


@dataclass
class Checkpoint:
    """The run at step ``step`` (t = step dt, h), before that step is taken.

    state: the `State`; density (N,) 1/um^2, loop (L,), detached (N,) bool: the caches in force
    (None before the first step); rng: generator name -> (6,) uint64 words; max_step (um),
    clipped: the summary's values at this step; verlet: the Verlet list (side file only);
    band_fallbacks: the run's count so far (side file only).
    """

    step: int
    state: State
    density: np.ndarray | None
    loop: np.ndarray | None
    detached: np.ndarray | None
    rng: dict
    max_step: float = 0.0
    clipped: int = 0
    verlet: NeighbourList | None = None
    band_fallbacks: int = 0

    def caches(self):
        """The `core.step.Caches` of this step (no Verlet list unless the side file kept one)."""
        from .step import Caches

        brd = None if self.loop is None else Border(self.loop, self.detached)
        return Caches(self.step, self.verlet, brd, self.density, None)

    def generators(self) -> dict:
        """Fresh generators at the recorded positions, by name."""
        return {name: streams.generator_from_words(w) for name, w in self.rng.items()}


def capture(step: int, st: State, caches, rngs: dict, keep_verlet: bool = False) -> Checkpoint:
    """The checkpoint of step ``step`` from the state, caches and generators about to be used
    (nothing is copied that a step could change: states and caches are not mutated by steps)."""
    brd = caches.border
    return Checkpoint(step, st, caches.density, None if brd is None else brd.loop,
                      None if brd is None else brd.detached,
                      {name: streams.generator_words(rngs[name]) for name in GENERATORS},
                      verlet=caches.verlet if keep_verlet else None)


def checkpoint_variables(cks: list, dt: float) -> tuple[dict, dict]:
    """The run file's checkpoint variables and coordinates (module docstring) of ``cks``."""
    K = len(cks)
    rows = max(c.state.n for c in cks)
    slots = max([1] + [0 if c.loop is None else len(c.loop) for c in cks])
    f64 = {k: np.full((K, rows), np.nan) for k in list(_ROW_FLOATS) +
           ["birth", "density", "sector_angle"]}
    i64 = {k: np.full((K, rows), -1, dtype=np.int64) for k in ("id", "parent")}
    detached = np.zeros((K, rows), dtype=np.int8)
    loop = np.full((K, slots), -1, dtype=np.int64)
    loop_len = np.full(K, -1, dtype=np.int64)
    rng = np.zeros((K, len(GENERATORS), len(streams.STATE_WORDS)), dtype=np.uint64)
    for i, c in enumerate(cks):
        st, n = c.state, c.state.n
        for k, (attr, col) in _ROW_FLOATS.items():
            f64[k][i, :n] = getattr(st, attr)[:, col]
        f64["birth"][i, :n] = st.birth
        if st.sector_angle is not None:
            f64["sector_angle"][i, :n] = st.sector_angle
        i64["id"][i, :n], i64["parent"][i, :n] = st.ids, st.parent
        if c.loop is not None:
            f64["density"][i, :n] = c.density
            detached[i, :n] = c.detached
            loop[i, :len(c.loop)] = c.loop
            loop_len[i] = len(c.loop)
        rng[i] = [c.rng[g] for g in GENERATORS]
    ck = ("checkpoint",)
    cr = ("checkpoint", "row")

    def var(dims, a, units, long):
        return (dims, a, {"units": units, "long_name": long})

    out = {
        "checkpoint_step": var(ck, np.array([c.step for c in cks], dtype=np.int64), "1",
                               "step index k of the checkpoint (t = k dt)"),
        "checkpoint_rows": var(ck, np.array([c.state.n for c in cks], dtype=np.int64), "1",
                               "cells alive (rows) at the checkpoint"),
        "checkpoint_next_id": var(ck, np.array([c.state.next_id for c in cks], dtype=np.int64),
                                  "1", "the id the next born cell receives"),
        "checkpoint_loop_length": var(ck, loop_len, "1",
                                      "length of the border loop in force (-1: none yet)"),
        "checkpoint_max_step": var(ck, np.array([c.max_step for c in cks]), "um",
                                   "the summary's largest per-step displacement at this time"),
        "checkpoint_clipped": var(ck, np.array([c.clipped for c in cks], dtype=np.int64), "1",
                                  "the summary's clipped cell-steps at this time"),
        "checkpoint_loop": var(("checkpoint", "loop_slot"), loop, "1",
                               "row indices of the border loop in force, pinch repeats kept"),
        "checkpoint_rng": var(("checkpoint", "generator", "word"), rng, "1",
                              "PCG64 positions of the noise and division generators"),
        "checkpoint_id": var(cr, i64["id"], "1", "cell id of each row"),
        "checkpoint_parent": var(cr, i64["parent"], "1", "mother id of each row (-1 seeded)"),
        "checkpoint_detached": var(cr, detached, "1", "detached mask in force"),
    }
    units = {"x": "um", "y": "um", "vx": "um/h", "vy": "um/h", "eta_x": "h^-1/2",
             "eta_y": "h^-1/2", "birth": "h", "density": "1/um^2", "sector_angle": "rad"}
    for k, a in f64.items():
        if k == "sector_angle" and all(c.state.sector_angle is None for c in cks):
            continue
        out[f"checkpoint_{k}"] = var(cr, a, units[k], f"{k} of each row, float64"
                                     + (" (the density in force)" if k == "density" else ""))
    coords = {"checkpoint_time": ("checkpoint", np.array([c.step * dt for c in cks]),
                                  {"units": "h", "long_name": "checkpoint time"}),
              "generator": ("generator", list(GENERATORS)),
              "word": ("word", list(streams.STATE_WORDS))}
    return out, coords


def checkpoint_times(ds) -> np.ndarray:
    """(K,) h: the times of the checkpoints of a run Dataset (empty if it has none)."""
    if "checkpoint_time" not in ds.variables:
        return np.empty(0)
    return np.asarray(ds["checkpoint_time"].values, dtype=float)


def checkpoint_index(ds, at: float) -> int:
    """The index of the checkpoint at ``at`` h; ConfigError naming the times there are."""
    times = checkpoint_times(ds)
    hit = np.flatnonzero(np.abs(times - float(at)) <= 1e-9 * max(1.0, abs(at)))
    if not hit.size:
        shown = ", ".join(f"{t:g}" for t in times[:12]) + (" ..." if times.size > 12 else "")
        shown = shown or ("no time (recorded with checkpoint_interval 0, or before checkpoints "
                          "existed)")
        raise ConfigError(f"--at: expected the time of a checkpoint of the run file (h), got "
                          f"{at!r}; it holds checkpoints at {shown}")
    return int(hit[0])


def read_checkpoint(ds, at: float) -> Checkpoint:
    """The `Checkpoint` at ``at`` h of a run Dataset (only its checkpoint variables are read)."""
    i = checkpoint_index(ds, at)

    def row(name, n):
        return np.asarray(ds[f"checkpoint_{name}"][i, :n].values)

    n = int(ds["checkpoint_rows"].values[i])
    xy = lambda a, b: np.column_stack([row(a, n), row(b, n)]).astype(np.float64)  # noqa: E731
    angle = row("sector_angle", n).astype(np.float64) if "checkpoint_sector_angle" in ds else None
    st = State(x=xy("x", "y"), v=xy("vx", "vy"), eta=xy("eta_x", "eta_y"),
               ids=row("id", n).astype(np.int64), parent=row("parent", n).astype(np.int64),
               birth=row("birth", n).astype(np.float64),
               t=float(ds["checkpoint_time"].values[i]),
               next_id=int(ds["checkpoint_next_id"].values[i]), sector_angle=angle)
    L = int(ds["checkpoint_loop_length"].values[i])
    density = loop = detached = None
    if L >= 0:
        density = row("density", n).astype(np.float64)
        loop = np.asarray(ds["checkpoint_loop"][i, :L].values).astype(np.intp)
        detached = row("detached", n).astype(bool)
    rng = {g: np.asarray(ds["checkpoint_rng"][i, j].values, dtype=np.uint64)
           for j, g in enumerate(GENERATORS)}
    return Checkpoint(int(ds["checkpoint_step"].values[i]), st, density, loop, detached, rng,
                      float(ds["checkpoint_max_step"].values[i]),
                      int(ds["checkpoint_clipped"].values[i]))


# ---- the side file of a running job --------------------------------------------------------------

_VERLET = ("pairs", "x_built", "order", "rank", "stale", "tree_data")


def verlet_variables(v: NeighbourList | None) -> tuple[dict, dict]:
    """The Verlet list as variables (side file only) and its counters as attributes."""
    if v is None:
        return {}, {}
    arrays = {"pairs": v.local_pairs, "x_built": v.x_built, "order": v.order, "rank": v.rank,
              "stale": v.stale, "tree_data": v.tree.data}
    out = {f"verlet_{k}": ((f"verlet_{k}_0",) + tuple(f"verlet_{k}_{d}" for d in
                           range(1, a.ndim)), np.asarray(a)) for k, a in arrays.items()}
    return out, {"verlet_rebuilds": int(v.rebuilds), "verlet_built_size": int(v.built_size)}


def read_verlet(ds) -> NeighbourList | None:
    """The Verlet list `verlet_variables` wrote (its k-d tree rebuilt from the same positions,
    which gives the same tree), or None."""
    if "verlet_pairs" not in ds.variables:
        return None
    from scipy.spatial import cKDTree

    a = {k: np.asarray(ds[f"verlet_{k}"].values) for k in _VERLET}
    pairs = a["pairs"].astype(np.intp).reshape(-1, 2)
    buffer = np.empty((len(pairs) + len(pairs) // 8 + 64, 2), dtype=np.intp, order="F")
    buffer[:len(pairs)] = pairs
    return NeighbourList(buffer, len(pairs), a["x_built"].astype(np.float64).reshape(-1, 2),
                         a["order"].astype(np.intp), a["rank"].astype(np.intp),
                         int(ds.attrs["verlet_rebuilds"]),
                         cKDTree(a["tree_data"].astype(np.float64).reshape(-1, 2)),
                         a["stale"].astype(np.intp), int(ds.attrs["verlet_built_size"]))


def side_file_dataset(partial, ck: Checkpoint, key: str):
    """The side file: the run recorded so far (``partial``, a run Dataset up to the checkpoint
    ``ck``, the last of its checkpoints) with ck's Verlet list and the resume ``key`` (the run's
    command)."""
    vv, vattrs = verlet_variables(ck.verlet)
    ds = partial.assign(vv)
    ds.attrs.update(vattrs, resume_key=key, resume_band_fallbacks=int(ck.band_fallbacks))
    return ds


def resume_from_side_file(path, key: str):
    """(partial run Dataset, Checkpoint) of the side file at ``path`` if it belongs to the run
    ``key``, else None (a missing, unreadable or foreign side file is ignored: it is rewritten)."""
    from .io import read_dataset

    if not os.path.exists(path):
        return None
    try:
        ds = read_dataset(path)
    except RunFileError:
        return None
    if ds.attrs.get("resume_key") != key:
        return None
    ck = read_checkpoint(ds, float(ds["checkpoint_time"].values[-1]))
    ck = dataclasses.replace(ck, verlet=read_verlet(ds),
                             band_fallbacks=int(ds.attrs.get("resume_band_fallbacks", 0)))
    return ds, ck


def side_file_path(out: str | os.PathLike) -> str:
    """The side file of the run written to ``out``: the hidden sibling '.<name>.checkpoint.nc'
    (no workflow rule names it, and no ``*.nc`` pattern matches a hidden file)."""
    head, tail = os.path.split(os.fspath(out))
    return os.path.join(head, f".{tail}.checkpoint.nc")


class _Values:
    def __init__(self, a):
        self.values = a


class _Variable:
    def __init__(self, var):
        self._var = var

    def __getitem__(self, index):
        return _Values(self._var[index])

    @property
    def values(self):
        return self._var[...]


class FileView:
    """A run file opened with netCDF4 alone, read as `read_checkpoint` and `core.restart` read a
    Dataset (``view[name][index].values``, ``view[name].values``, ``name in view``, ``attrs``):
    only the slices asked for are read, which makes a restart from a file cost milliseconds,
    not the tens that opening it with xarray takes. Raw values (no masking or scaling: the run
    file has none but NaN fill values, which stay NaN)."""

    def __init__(self, nc):
        nc.set_auto_mask(False)
        self._nc = nc
        self.variables = nc.variables
        self.attrs = {k: nc.getncattr(k) for k in nc.ncattrs()}
        self.encoding = {"source": nc.filepath()}

    def __contains__(self, name):
        return name in self._nc.variables

    def __getitem__(self, name):
        return _Variable(self._nc.variables[name])
