"""The time loop: seeding, neighbours, density, border, forces, one integrator step, the guard,
noise, division, recording. Returns an `xarray.Dataset` following docs/netcdf.md.
"""

from __future__ import annotations

import copy
import sys
import time as _time
import warnings
import zlib
from dataclasses import dataclass, field
from typing import Any, Mapping, Sequence

import numpy as np
import xarray as xr

from . import __version__, integrators
from .model import border as border_mod
from .model import forces
from .model.density import local_density
from .model.division import divide, dividing_cells
from .model.neighbours import extend_for_division, find_neighbours
from .model.seeding import seed_monolayer
from .params import ConfigError, Params, resolve_params
from .state import State


class NumericalInstability(RuntimeError):
    """A run went unstable: the message names the step, time, dt, displacement and a dt to try.

    Attributes: step, t (h), dt (h), max_displacement (um), suggested_dt (h), and speed_trace, a
    (steps, 2) array of (time h, largest |v| um/h) for every step up to the failure.
    """

    def __init__(self, message, **info):
        super().__init__(message)
        self.__dict__.update(info)


def rng_streams(seed: int, substrate: str, stream: int = 0) -> dict[str, np.random.Generator]:
    """Independent generators for seeding, noise and division, keyed by (seed, substrate, stream)."""
    ss = np.random.SeedSequence(entropy=int(seed),
                                spawn_key=(zlib.crc32(substrate.encode()), int(stream)))
    seeding, noise, division = ss.spawn(3)
    return {"seeding": np.random.default_rng(seeding), "noise": np.random.default_rng(noise),
            "division": np.random.default_rng(division)}


def ou_update(eta: np.ndarray, dt: float, tau: float, xi: np.ndarray) -> np.ndarray:
    """Exact step of tau d eta = -eta dt + dW (Eq 4): stationary variance 1/(2 tau) per component.

    eta <- eta exp(-dt/tau) + sqrt((1 - exp(-2 dt/tau)) / (2 tau)) xi, xi ~ N(0, 1).
    """
    decay = np.exp(-dt / tau)
    return eta * decay + np.sqrt(-np.expm1(-2.0 * dt / tau) / (2.0 * tau)) * xi


def coarse_noise(xi_fine: np.ndarray, m: int, dt_fine: float, tau: float) -> np.ndarray:
    """OU increments of a run with step m dt_fine that reproduce the fine run's eta path.

    xi_fine: (K m, N, 2) standard normals of the fine steps. The exact OU update over m fine steps
    is eta d^m + sum_k d^(m-1-k) k_f xi_k (d = exp(-dt_fine/tau)); dividing the sum by the coarse
    kick k_c gives a standard normal xi_c, so both runs see eta at the same times identically.
    Returns (K, N, 2).
    """
    K = xi_fine.shape[0] // m
    d = np.exp(-dt_fine / tau)
    k_f = np.sqrt(-np.expm1(-2.0 * dt_fine / tau) / (2.0 * tau))
    k_c = np.sqrt(-np.expm1(-2.0 * m * dt_fine / tau) / (2.0 * tau))
    w = d ** (m - 1 - np.arange(m)) * k_f / k_c
    blocks = xi_fine[:K * m].reshape(K, m, *xi_fine.shape[1:])
    return np.tensordot(w, blocks, axes=([0], [1]))


def stiffest_rate(p: Params) -> float:
    """alpha + 2 beta (1/h): the largest eigenvalue of friction + alignment (docs/model.md
    section 8)."""
    return p.alpha + 2.0 * p.beta


def check_time_step(p: Params) -> None:
    """Warn when dt exceeds the known linear stability bound of the scheme."""
    bound = integrators.stability_bound(p.integrator, stiffest_rate(p))
    if bound is not None and p.dt > bound:
        warnings.warn(f"dt = {p.dt:.4g} h exceeds the {p.integrator} stability bound "
                      f"2/(alpha + 2 beta) = {bound:.4g} h; expect a blow-up. Use dt <= "
                      f"{0.9 * bound:.4g} h or integrator: exponential", RuntimeWarning,
                      stacklevel=3)


class _Clock:
    """Wall time per part of the step (s), accumulated over the run (attrs cost_<part>_s)."""

    PARTS = ("neighbours", "density", "border", "forces", "integrator", "division", "recording")

    def __init__(self):
        self.total = dict.fromkeys(self.PARTS, 0.0)
        self._t = 0.0

    def start(self):
        self._t = _time.perf_counter()

    def lap(self, part):
        now = _time.perf_counter()
        self.total[part] += now - self._t
        self._t = now


@dataclass
class _Recorder:
    """Frames (per-cell fields), per-time summaries and the lineage, gathered during the run."""

    params: Params
    frames: list = field(default_factory=list)
    summary: list = field(default_factory=list)
    lineage_parent: list = field(default_factory=list)  # in id order: parents of ids
    lineage_birth: list = field(default_factory=list)

    def frame(self, t, st, rho, loop, H, detached):
        n = st.n
        border = np.zeros(n, dtype=np.int8)
        border[loop] = 1
        rank = np.full(n, -1, dtype=np.int16)
        rank[loop[::-1]] = np.arange(len(loop))[::-1]  # first visit wins for a pinch cell
        Hc = np.full(n, np.nan, dtype=np.float32)
        Hc[loop] = H
        lead = np.zeros(n, dtype=np.int8)
        lead[loop] = border_mod.leaders(H, self.params)
        self.frames.append(dict(t=t, ids=st.ids.copy(), x=st.x.astype(np.float32),
                                v=st.v.astype(np.float32), border=border, rank=rank,
                                leader=lead, detached=detached.astype(np.int8), H=Hc,
                                density=rho.astype(np.float32)))


def simulate(substrate: str = "33kPa", seed: int = 0, hours: float = 20.0,
             config: Mapping | str | None = None, overrides: Mapping[str, Any] | None = None,
             record: str | Sequence[float] = "full", stream: int = 0, progress: bool = False,
             params: Params | None = None, initial: State | None = None,
             noise_xi: np.ndarray | None = None) -> xr.Dataset:
    """Simulate one monolayer and return its Dataset (docs/netcdf.md).

    substrate: a key of the config's `substrates:`; seed, stream: the random streams; hours: the
    simulated time (h); config: a path or dict (default: the packaged defaults,
    `params.default_config`); overrides: parameter values that win over the config; record: "full"
    (frames every record_interval) or "snapshots" is not accepted here - pass the frame times (h)
    as a list; params: a resolved Params that replaces config/overrides; initial: a State to start
    from instead of the Table 1 seeding (its t must be 0); noise_xi: (n_steps, N, 2)
    standard-normal OU increments to use instead of the noise stream (pathwise comparisons across
    dt, see `coarse_noise`; needs a fixed cell count, so no division). Raises ConfigError before
    any work on bad input, and NumericalInstability if the run goes unstable.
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
    if isinstance(record, str):
        if record != "full":
            raise ConfigError(f"record: expected 'full' or a list of frame times (h), got {record!r}")
        frame_steps = set(range(0, n_steps + 1, every))
    else:
        times = [float(t) for t in record]
        bad = [t for t in times if t < 0 or t > hours + 1e-9 or
               abs(round(t / p.dt) * p.dt - t) > 1e-6]
        if bad:
            raise ConfigError(f"record: expected frame times on the dt grid within [0, {hours}] h, "
                              f"got {bad[0]!r}")
        frame_steps = {int(round(t / p.dt)) for t in times}
    if noise_xi is not None and (noise_xi.ndim != 3 or noise_xi.shape[0] < n_steps
                                 or noise_xi.shape[2] != 2):
        raise ConfigError(f"noise_xi: expected an array of shape (>= {n_steps}, N, 2), got "
                          f"{getattr(noise_xi, 'shape', noise_xi)!r}")
    check_time_step(p)
    return _run(p, substrate, int(seed), int(stream), n_steps, every, frame_steps,
                "full" if isinstance(record, str) else "snapshots", progress, initial, noise_xi)


def _run(p: Params, substrate, seed, stream, n_steps, every, frame_steps, record_mode, progress,
         initial=None, noise_xi=None):
    rngs = rng_streams(seed, substrate, stream)
    st = seed_monolayer(p, rngs["seeding"]) if initial is None else copy.deepcopy(initial)
    spacing = forces.equilibrium_distance(p)
    max_disp_allowed = p.max_step_fraction * spacing
    step_fn = integrators.SCHEMES[p.integrator]

    rec = _Recorder(p)
    rec.lineage_parent.append(st.parent.copy())
    rec.lineage_birth.append(st.birth.copy())
    cache = None
    brd = None
    rho = None
    max_disp = 0.0
    clipped = 0
    band_fallbacks = 0
    clock = _Clock()
    speed_trace = []
    t0 = _time.perf_counter()
    last_print = t0
    for step in range(n_steps + 1):
        t = step * p.dt
        st.t = t
        clock.start()
        detect = brd is None or step % p.border_interval == 0
        if step < n_steps or detect:        # the forces need them, and the band border
            nb, cache = find_neighbours(st.x, p, cache)
        clock.lap("neighbours")
        if detect:
            brd = border_mod.detect_border(st.x, p, nb)
            band_fallbacks += brd.method != "band" and border_mod.band_applies(p)
        geo = border_mod.border_geometry(st.x, brd.loop, p)
        clock.lap("border")
        if rho is None or step % p.density_interval == 0:
            rho = local_density(st.x, p)
        clock.lap("density")
        if step in frame_steps:
            rec.frame(t, st, rho, brd.loop, geo.H, brd.detached)
        if step % every == 0:
            lead = int(border_mod.leaders(geo.H, p).sum())
            rec.summary.append((t, st.n, len(brd.loop), lead, int(brd.detached.sum()), max_disp,
                                float(np.hypot(*st.v.T).mean()), clipped))
            max_disp, clipped = 0.0, 0
        clock.lap("recording")
        if step == n_steps:
            break

        sigma, n_clip = forces.noise_amplitude(rho, p)
        clipped += n_clip
        if noise_xi is None:
            xi = rngs["noise"].standard_normal(st.eta.shape)
        elif noise_xi.shape[1] != st.n:
            raise ConfigError(f"noise_xi: holds increments for {noise_xi.shape[1]} cells, but "
                              f"{st.n} are alive at step {step}; switch division off (T0 large)")
        else:
            xi = noise_xi[step]
        eta_next = ou_update(st.eta, p.dt, p.tau, xi)
        nh = forces.neighbourhood(nb)
        c, R = forces.total_force(st.x, st.v, st.eta, nh, sigma, brd.loop, geo.normals, geo.H,
                                  geo.d2H, p)

        def rest_fn(x, v, nh=nh, sigma=sigma, eta=eta_next, geo=geo, loop=brd.loop):
            return forces.total_force(x, v, eta, nh, sigma, loop, geo.normals, geo.H, geo.d2H,
                                      p)[1]

        clock.lap("forces")
        x_new, v_new = step_fn(st.x, st.v, c, R, p.dt, rest_fn)
        dx = x_new - st.x
        disp = float(np.sqrt(np.max(dx[:, 0] ** 2 + dx[:, 1] ** 2, initial=0.0)))
        vmax = float(np.sqrt(np.max(v_new[:, 0] ** 2 + v_new[:, 1] ** 2, initial=0.0)))
        # NaN propagates through max and fails both comparisons; an infinite v makes x infinite
        if not (disp <= max_disp_allowed and vmax < np.inf):
            _raise_instability(p, step, t, disp, max_disp_allowed, spacing, v_new, speed_trace)
        max_disp = max(max_disp, disp)
        speed_trace.append((t + p.dt, vmax))
        st.x, st.v, st.eta = x_new, v_new, eta_next
        st.t = t + p.dt
        clock.lap("integrator")

        mothers = dividing_cells(rho, p.dt, p, rngs["division"])
        if len(mothers):
            n_before = st.n
            mother_ids = st.ids[mothers]
            st = divide(st, mothers, p, rngs["division"])
            rec.lineage_parent.append(np.concatenate([mother_ids, mother_ids]))
            rec.lineage_birth.append(np.full(2 * len(mothers), st.t))
            cache = extend_for_division(cache, st.x, mothers, n_before,
                                        p.r_cut + p.neighbour_skin)
            rho = np.concatenate([rho, rho[mothers]])
            brd = border_mod.Border(brd.loop, np.concatenate([brd.detached,
                                                              brd.detached[mothers]]))
        clock.lap("division")
        if progress and (_time.perf_counter() - last_print > 0.5 or step == n_steps - 1):
            last_print = _time.perf_counter()
            rate = (step + 1) / (last_print - t0)
            sys.stderr.write(f"\r  t = {st.t:6.2f} / {n_steps * p.dt:.2f} h  cells {st.n:5d}  "
                             f"{rate:7.1f} steps/s")
            sys.stderr.flush()
    wall = _time.perf_counter() - t0
    if progress:
        sys.stderr.write("\n")
    ds = _to_dataset(rec, st, p, substrate, seed, stream, record_mode, n_steps, wall)
    ds.attrs.update({f"cost_{k}_s": v for k, v in clock.total.items()})
    ds.attrs["neighbour_rebuilds"] = 0 if cache is None else cache.rebuilds
    ds.attrs["border_band_fallbacks"] = int(band_fallbacks)
    return ds


def _raise_instability(p, step, t, disp, allowed, spacing, v_new, speed_trace):
    finite = np.isfinite(v_new)
    vmax = float(np.nanmax(np.abs(np.where(finite, v_new, np.nan)))) if finite.any() else np.nan
    bound = integrators.stability_bound(p.integrator, stiffest_rate(p))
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
        f"step {step + 1} (t = {t + p.dt:.4f} h), integrator {p.integrator}, dt = {p.dt:.4g} h: "
        f"{what} (largest |v| {vmax:.3g} um/h); {why}. Try dt <= {suggest:.3g} h"
        + ("" if p.integrator == "exponential" else " or integrator: exponential"),
        step=step + 1, t=t + p.dt, dt=p.dt, max_displacement=float(disp), suggested_dt=suggest,
        speed_trace=np.array(speed_trace + [(t + p.dt, vmax)], dtype=float).reshape(-1, 2))


def _to_dataset(rec, st, p, substrate, seed, stream, record_mode, n_steps, wall) -> xr.Dataset:
    n_ids = st.next_id
    nf = len(rec.frames)
    times = np.array([f["t"] for f in rec.frames])

    def grid(name, dtype, fill, col=None):
        a = np.full((nf, n_ids), fill, dtype=dtype)
        for k, f in enumerate(rec.frames):
            a[k, f["ids"]] = f[name] if col is None else f[name][:, col]
        return a

    parent = np.concatenate(rec.lineage_parent).astype(np.int64)
    birth = np.concatenate(rec.lineage_birth).astype(float)
    assert len(parent) == n_ids
    summ = np.array(rec.summary, dtype=float)
    fld = lambda a, units, long: (("time", "cell"), a, {"units": units, "long_name": long})  # noqa
    cnt = lambda k, long: (("summary_time",), summ[:, k].astype(np.int32),  # noqa: E731
                           {"units": "1", "long_name": long})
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
            "detached": fld(grid("detached", np.int8, 0), "1", "not connected to the main sheet"),
            "H": fld(grid("H", np.float32, np.nan), "1/um", "signed border curvature"),
            "density": fld(grid("density", np.float32, np.nan), "1/um^2", "Gaussian density"),
            "parent": (("cell",), parent, {"units": "1", "long_name": "mother id, -1 if seeded"}),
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
                                {"units": "1", "long_name":
                                 "cell-steps with sigma(rho) clipped at 0 since the last summary"}),
        },
        coords={"time": ("time", times, {"units": "h", "long_name": "time"}),
                "summary_time": ("summary_time", summ[:, 0], {"units": "h", "long_name": "time"}),
                "cell": ("cell", np.arange(n_ids, dtype=np.int64), {"long_name": "cell id"})},
        attrs={"params": p.to_json(), "substrate": substrate, "seed": seed, "stream": stream,
               "integrator": p.integrator, "dt": p.dt, "record": record_mode,
               "leadercells_version": __version__, "Conventions": "CF-1.8",
               "wall_time_s": wall, "steps": n_steps,
               "steps_per_s": n_steps / wall if wall > 0 else np.nan,
               "title": f"leadercells monolayer, {substrate}, seed {seed}"},
    )
    return ds
