"""A run continued from a recorded checkpoint: `restart` (a run file or Dataset at a checkpoint
time, for `hours` more) and `continue_run`, the engine it shares with the replay ensembles
(`studies.leaders.replays`), which starts from a `core.checkpoint.Checkpoint` in memory with no
re-seeding, no re-validation of the parameters (they are the parent run's) and no file read.

A restart continues the straight run exactly: its frames, summaries and lineage equal the parent
run's from the checkpoint on, bit for bit, divisions included (tests/core/test_restart.py). What it
counts of its own: the attributes ``steps`` (its steps), ``neighbour_rebuilds`` (it rebuilds the
Verlet list at its first step) and ``border_band_fallbacks``. Units: h.
"""

from __future__ import annotations

import hashlib
import json
import os
import shlex
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..config.levels import format_level
from ..config.params import Params
from ..errors import ConfigError
from .checkpoint import Checkpoint, read_checkpoint
from .record import Recorder

if TYPE_CHECKING:
    import xarray as xr


def file_sha256(path: str | os.PathLike) -> str:
    """The sha256 (hex) of a file's bytes."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def run_params_of(ds) -> Params:
    """The Params of a run Dataset (its ``params`` attribute, as the run resolved them)."""
    return Params(**json.loads(ds.attrs["params"]))


def continue_run(ck: Checkpoint, p: Params, substrate: str, seed: int, stream: int, hours: float,
                 parent: np.ndarray, birth: np.ndarray, record: str | Sequence[float] = "full",
                 noise=None, progress: bool = False, checkpoints: bool = True) -> xr.Dataset:
    """The run from checkpoint ``ck`` for ``hours`` h more (a whole number of dt): a run Dataset
    (docs/netcdf.md) of the frames from ck's time on. parent, birth: the lineage (mother id, birth
    time h) of ids 0 .. ck.state.next_id - 1 from the parent run; noise: a
    `model.streams.ReplayStreams` for fresh streams (a replica), None to continue the parent's;
    checkpoints: keep the run's own checkpoints (every checkpoint_interval) in the Dataset."""
    from .simulate import checkpoint_steps, loop, record_steps

    n = int(round(hours / p.dt))
    if not hours > 0 or abs(n * p.dt - hours) > 1e-6 * max(1.0, hours):
        raise ConfigError(f"hours: expected a whole multiple of dt = {p.dt:.6g} h, > 0, got "
                          f"{hours!r}")
    k0 = ck.step
    k1 = k0 + n
    every = int(round(p.record_interval / p.dt))
    frames = record_steps(p, k0, k1, record)
    rec = Recorder.continuing(np.asarray(parent)[:ck.state.next_id],
                              np.asarray(birth)[:ck.state.next_id])
    ck_steps = checkpoint_steps(p, k0, k1) & frozenset(frames) if checkpoints and noise is None \
        else frozenset()
    return loop(p, substrate, seed, stream, k1, every, frames,
                "full" if isinstance(record, str) else "snapshots", progress,
                start=(ck, rec, False), checkpoint_steps=ck_steps, noise=noise)


def restart_command(path: str, at: float, hours: float, record, sha256: str,
                    replica: int | None = None) -> str:
    """The ``leadercells simulate --from`` command of a restart (less ``--out``)."""
    parts = ["leadercells", "simulate", "--from", str(path), "--at", format_level(float(at)),
             "--hours", format_level(float(hours)), "--record",
             record if isinstance(record, str) else ",".join(format_level(float(t))
                                                             for t in record)]
    if replica is not None:
        parts += ["--replica", str(int(replica))]
    return shlex.join(parts + ["--sha256", sha256])


def restart(source, at: float, hours: float, record: str | Sequence[float] = "full",
            progress: bool = False, replica: int | None = None,
            sha256: str | None = None) -> xr.Dataset:
    """The run of ``source`` (a run file path or its Dataset) continued from its checkpoint at
    ``at`` h for ``hours`` h more (docs/api.md, "Restart"). replica: None continues the parent's
    own streams (the straight run, bit for bit); an integer R runs replica R of the replay
    ensemble from that frame (fresh streams keyed by (run, frame, replica),
    `model.streams.replay_keys`). sha256: when given, the file's hash must equal it. The
    Dataset's ``command`` names the parent file, its sha256 and the frame (empty for a Dataset
    that does not know its file); attributes ``restart_parent``, ``restart_parent_sha256``,
    ``restart_time``, ``replica``."""
    import netCDF4

    from ..model import streams
    from .checkpoint import FileView

    path = None
    if isinstance(source, (str, os.PathLike)):
        path = os.fspath(source)
        if not os.path.isfile(path):
            raise ConfigError(f"--from: expected a run file, got {path!r} (no such file)")
        try:
            nc = netCDF4.Dataset(path)
        except OSError as err:
            raise ConfigError(f"--from: {path!r} is not a readable run file: {err}") from None
        ds = FileView(nc)
    else:
        ds = source
        path = ds.encoding.get("source")
    try:
        digest = file_sha256(path) if path and os.path.isfile(path) else ""
        if sha256 is not None and digest != sha256:
            raise ConfigError(f"--sha256: the run file {path!r} has sha256 {digest or '?'}, "
                              f"expected {sha256}")
        ck = read_checkpoint(ds, at)
        p = run_params_of(ds)
        substrate, seed = str(ds.attrs["substrate"]), int(ds.attrs["seed"])
        stream = int(ds.attrs.get("stream", 0))
        parent = np.asarray(ds["parent"][:ck.state.next_id].values)
        birth = np.asarray(ds["birth_time"][:ck.state.next_id].values)
    finally:
        if ds is not source:
            nc.close()
    noise = None if replica is None else streams.ReplayStreams(
        streams.replay_keys(seed, substrate, stream, ck.step, replica))
    out = continue_run(ck, p, substrate, seed, stream, hours, parent, birth, record, noise,
                       progress)
    out.attrs.update(restart_parent=os.path.basename(path) if path else "",
                     restart_parent_sha256=digest, restart_time=float(ck.step * p.dt),
                     replica=-1 if replica is None else int(replica))
    out.attrs["command"] = restart_command(path, at, hours, record, digest, replica) \
        if digest else ""
    return out
