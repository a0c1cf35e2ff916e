"""The run: the public `simulate` and its input checks, then the loop that sequences the steps
(`step.step`), the recording (`record.Recorder`) and the guard. Returns an `xarray.Dataset`
following docs/netcdf.md.
"""

from __future__ import annotations

import copy
import os
import sys
import time as _time
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..config.params import Params, resolve_params
from ..errors import ConfigError, NumericalInstability
from ..model.state import State
from .command import simulate_command
from .integrators import check_time_step, stability_bound, stiffest_rate

if TYPE_CHECKING:
    import xarray as xr


def simulate(substrate: str = "33kPa", seed: int = 0, hours: float = 20.0,
             config: Mapping | str | None = None, overrides: Mapping[str, Any] | None = None,
             record: str | Sequence[float] = "full", stream: int = 0, progress: bool = False,
             params: Params | None = None, initial: State | None = None,
             noise_xi: np.ndarray | None = None, checkpoint_file: str | None = None,
             checkpoint_every_s: float = 60.0) -> xr.Dataset:
    """Simulate one monolayer and return its Dataset (docs/netcdf.md).

    substrate: a key of the config's `substrates:`; seed, stream: the random streams; hours: the
    simulated time (h); config: a path or dict (default: the packaged defaults,
    `params.default_config`); overrides: parameter values that win over the config; record: "full"
    (frames every record_interval) or "snapshots" is not accepted here - pass the frame times (h)
    as a list; params: a resolved Params that replaces config/overrides; initial: a State to start
    from instead of the Table 1 seeding (its t must be 0); noise_xi: (n_steps, N, 2)
    standard-normal OU increments to use instead of the noise stream (pathwise comparisons across
    dt, see `model.noise.coarse_noise`; needs a fixed cell count, so no division). Raises
    ConfigError before any work on bad input, and NumericalInstability if the run goes unstable.
    The Dataset's attribute ``command`` is the shell command that reproduces it
    (`leadercells.core.command.simulate_command`; empty with `initial` or `noise_xi`).

    The run file keeps a checkpoint every checkpoint_interval h (`core.checkpoint`; restart from
    one with `leadercells.restart`). checkpoint_file: a side file (outside any workflow output,
    e.g. `core.checkpoint.side_file_path(out)`) where the run writes its latest checkpoint and
    the run so far, atomically, at a checkpoint step at most every checkpoint_every_s s of wall
    time; a run whose side file exists and belongs to the same command resumes from it (the same
    bytes as a run never stopped) and removes it when done.
    """
    p = params if params is not None else resolve_params(config, substrate, overrides)
    if not isinstance(hours, (int, float)) or isinstance(hours, bool) or not hours > 0:
        raise ConfigError(f"hours: expected a number > 0, got {hours!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ConfigError(f"seed: expected an integer >= 0, got {seed!r}")
    n_steps = int(round(hours / p.dt))
    if abs(n_steps * p.dt - hours) > 1e-6 * max(1.0, hours):
        raise ConfigError(f"hours: expected a whole multiple of dt = {p.dt:.6g} h, got {hours!r}")
    every = int(round(p.record_interval / p.dt))
    frame_steps = record_steps(p, 0, n_steps, record)
    if noise_xi is not None and (noise_xi.ndim != 3 or noise_xi.shape[0] < n_steps
                                 or noise_xi.shape[2] != 2):
        raise ConfigError(f"noise_xi: expected an array of shape (>= {n_steps}, N, 2), got "
                          f"{getattr(noise_xi, 'shape', noise_xi)!r}")
    check_time_step(p)
    # the one command line that makes this run again (none for a given start or noise path)
    command = "" if initial is not None or noise_xi is not None else simulate_command(
        substrate, seed, hours, record, p, stream, config if isinstance(config, str) else None)
    mode = "full" if isinstance(record, str) else "snapshots"
    ck_steps = checkpoint_steps(p, 0, n_steps) & frozenset(frame_steps)
    start, side = None, None
    if checkpoint_file is not None and command:
        from .checkpoint import resume_from_side_file
        from .record import Recorder

        side = (str(checkpoint_file), command, float(checkpoint_every_s))
        got = resume_from_side_file(side[0], command)
        if got is not None:
            start = (got[1], Recorder.from_dataset(got[0]), True)
    ds = loop(p, substrate, int(seed), int(stream), n_steps, every, frame_steps, mode, progress,
              initial, noise_xi, start=start, checkpoint_steps=ck_steps, side=side)
    ds.attrs["command"] = command
    if side is not None and os.path.exists(side[0]):
        os.remove(side[0])
    return ds


def record_steps(p: Params, first: int, last: int, record) -> set:
    """The steps in [first, last] whose state the run records: every record_interval under
    record "full" (on the whole-run grid), else the given frame times (h), each on the dt grid
    within [first dt, last dt]; ConfigError naming the first time that is not."""
    every = int(round(p.record_interval / p.dt))
    if isinstance(record, str):
        if record != "full":
            raise ConfigError(f"record: expected 'full' or a list of frame times (h), got {record!r}")
        return set(range(-(-first // every) * every, last + 1, every))
    steps = set()
    for t in (float(t) for t in record):
        k = int(round(t / p.dt))
        if not first <= k <= last or abs(k * p.dt - t) > 1e-6:
            raise ConfigError(f"record: expected frame times on the dt grid within "
                              f"[{first * p.dt:g}, {last * p.dt:g}] h, got {t!r}")
        steps.add(k)
    return steps


def checkpoint_steps(p: Params, first: int, last: int) -> frozenset:
    """The steps in [first, last] on the checkpoint grid: the summary steps (every
    record_interval) whose time is a whole multiple of checkpoint_interval (none if it is 0). A
    run file keeps the checkpoints of those that are recorded frames (every one under record
    full; of the snapshots, those on it)."""
    if not p.checkpoint_interval > 0:
        return frozenset()
    every = int(round(p.record_interval / p.dt))
    out = set()
    for k in range(-(-first // every) * every, last + 1, every):
        q = k * p.dt / p.checkpoint_interval
        if abs(q - round(q)) <= 1e-9 * max(1.0, q):
            out.add(k)
    return frozenset(out)


def loop(p: Params, substrate, seed, stream, n_steps, every, frame_steps, record_mode, progress,
         initial=None, noise_xi=None, start=None, checkpoint_steps=frozenset(), side=None,
         noise=None):
    """The loop: step k = k0 .. n_steps - 1, recording the state at t = k dt (from what its step
    saw) before the guard judges the step; the final state is seen by `refresh` alone.

    start: None (a fresh run from the seeding or `initial`), or (checkpoint, recorder, resumed):
    continue from `core.checkpoint.Checkpoint` at its step into `recorder`; resumed: the recorder
    already holds that step's frame, summary and checkpoint (a side file's run so far).
    checkpoint_steps: the steps whose checkpoint the run file keeps; side: (path, key, every_s),
    the side file written at a checkpoint step at most every every_s s of wall time; noise: a
    `model.streams.ReplayStreams` that replaces the noise and division generators.
    """
    # the simulator proper (scipy) is imported at the first run, not with this module:
    # `import leadercells` imports `simulate` and stays light
    from ..model import border as border_mod
    from ..model import forces
    from ..model.noise import rng_streams
    from ..model.seeding import seed_monolayer
    from .checkpoint import capture
    from .record import Recorder
    from .step import Caches, Clock, StepNoise, refresh, step

    max_disp, clipped, band_fallbacks, k0, resumed = 0.0, 0, 0, 0, False
    if start is None:
        rngs = rng_streams(seed, substrate, stream)
        st = seed_monolayer(p, rngs["seeding"]) if initial is None else copy.deepcopy(initial)
        st.t = 0.0
        if p.sector_frame != "random":
            st.sector_angle = None
        elif st.sector_angle is None:                        # an initial State without them
            st.sector_angle = rngs["seeding"].uniform(0.0, 2.0 * np.pi, st.n)
        rec = Recorder()
        rec.seeded(st)
        caches = Caches()
    else:
        ck, rec, resumed = start
        rngs, st, caches, k0 = ck.generators(), ck.state, ck.caches(), ck.step
        max_disp, clipped, band_fallbacks = ck.max_step, ck.clipped, ck.band_fallbacks
    spacing = forces.equilibrium_distance(p)
    allowed = p.max_step_fraction * spacing

    clock = Clock()
    speed_trace = []
    t0 = last_print = last_side = _time.perf_counter()
    for k in range(k0, n_steps + 1):
        clock.start()
        again = resumed and k == k0          # this step's records are in the side file already
        ck = capture(k, st, caches, rngs, side is not None) \
            if k in checkpoint_steps and not again else None
        if ck is not None:
            ck.band_fallbacks = band_fallbacks
        if k < n_steps:
            if noise is None:
                xi, div = _normals(rngs["noise"], noise_xi, k, st.n), rngs["division"]
            else:
                xi, div = noise.normals(k, st.ids), noise.division(k, st.ids)
            clock.lap("forces")
            new, caches, diag = step(st, caches, p, StepNoise(xi, div), clock)
            ctx = diag.context
        else:
            caches, ctx = refresh(st, caches, p, neighbours=False, clock=clock)
        band_fallbacks += ctx.band_fallback
        t = k * p.dt
        brd, H = ctx.border, ctx.geometry.H
        lead = border_mod.leaders(H, p)
        if k in frame_steps and not again:
            rec.frame(t, st, ctx.density, brd.loop, H, brd.detached, lead)
        if k % every == 0:
            if not again:
                rec.summarise(t, st, brd.loop, lead, brd.detached, max_disp, clipped)
            if ck is not None:
                ck.max_step, ck.clipped = max_disp, clipped
            max_disp, clipped = 0.0, 0
        if ck is not None:
            rec.checkpoints.append(ck)
            if side is not None and _time.perf_counter() - last_side >= side[2]:
                _write_side(side, rec, st, p, substrate, seed, stream, record_mode, n_steps, ck)
                last_side = _time.perf_counter()
        clock.lap("recording")
        if k == n_steps:
            break
        # the guard: NaN fails both comparisons; an infinite v makes x infinite
        if not (diag.displacement <= allowed and diag.max_speed < np.inf):
            _raise_instability(p, k, t, diag.displacement, allowed, spacing, new.v, speed_trace)
        max_disp = max(max_disp, diag.displacement)
        clipped += diag.n_clipped
        speed_trace.append((t + p.dt, diag.max_speed))
        if new.next_id > st.next_id:
            rec.born(new, st.next_id)
        st = new
        if progress and (_time.perf_counter() - last_print > 0.5 or k == n_steps - 1):
            last_print = _time.perf_counter()
            rate = (k + 1 - k0) / (last_print - t0)
            sys.stderr.write(f"\r  t = {st.t:6.2f} / {n_steps * p.dt:.2f} h  cells {st.n:5d}  "
                             f"{rate:7.1f} steps/s")
            sys.stderr.flush()
    wall = _time.perf_counter() - t0
    if progress:
        sys.stderr.write("\n")
    first = 0 if start is None or resumed else k0
    ds = rec.to_dataset(st, p, substrate, seed, stream, record_mode, n_steps - first, wall)
    ds.attrs.update({f"cost_{k}_s": v for k, v in clock.total.items()})
    ds.attrs["neighbour_rebuilds"] = caches.neighbour_rebuilds
    ds.attrs["border_band_fallbacks"] = int(band_fallbacks)
    return ds


def _write_side(side, rec, st, p, substrate, seed, stream, record_mode, n_steps, ck):
    """The side file of a running job: the run so far with its checkpoints, atomically."""
    from .checkpoint import side_file_dataset
    from .io import write_dataset

    path, key, _ = side
    partial = rec.to_dataset(st, p, substrate, seed, stream, record_mode, n_steps, 0.0)
    write_dataset(side_file_dataset(partial, ck, key), path)


def _normals(noise: np.random.Generator, noise_xi, k: int, n: int) -> np.ndarray:
    """The (n, 2) standard normals of step k: from the noise stream, or row k of noise_xi."""
    if noise_xi is None:
        return noise.standard_normal((n, 2))
    if noise_xi.shape[1] != n:
        raise ConfigError(f"noise_xi: holds increments for {noise_xi.shape[1]} cells, but {n} "
                          f"are alive at step {k}; switch division off (T0 large)")
    return noise_xi[k]


def _raise_instability(p, k, t, disp, allowed, spacing, v_new, speed_trace):
    """The guard's verdict on step k (from t = k dt, h): NumericalInstability with a dt to try."""
    finite = np.isfinite(v_new)
    vmax = float(np.nanmax(np.abs(np.where(finite, v_new, np.nan)))) if finite.any() else np.nan
    bound = stability_bound(p.integrator, stiffest_rate(p))
    if bound is not None and p.dt > 0.9 * bound:
        suggest = 0.9 * bound
        why = (f"dt exceeds the {p.integrator} stability bound 2/(alpha + 2 beta) = {bound:.4g} h")
    else:
        suggest = p.dt * 0.5 * (allowed / disp if np.isfinite(disp) and disp > 0 else 1.0)
        why = "cells move too far per step to resolve the pair force"
    what = "non-finite positions or velocities" if not np.isfinite(disp) or not finite.all() \
        else f"largest per-step displacement {disp:.3g} um > {p.max_step_fraction} x spacing " \
             f"{spacing:.3g} um = {allowed:.3g} um"
    raise NumericalInstability(
        f"step {k + 1} (t = {t + p.dt:.4f} h), integrator {p.integrator}, dt = {p.dt:.4g} h: "
        f"{what} (largest |v| {vmax:.3g} um/h); {why}. Try dt <= {suggest:.3g} h"
        + ("" if p.integrator == "exponential" else " or integrator: exponential"),
        step=k + 1, t=t + p.dt, dt=p.dt, max_displacement=float(disp), suggested_dt=suggest,
        speed_trace=np.array(speed_trace + [(t + p.dt, vmax)], dtype=float).reshape(-1, 2))
