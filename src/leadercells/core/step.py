"""One time step of the monolayer, as a function: `step(state, caches, params, noise)`.

In the spirit of jax-md's step functions, everything a step reads is an argument and everything
it changes is returned; nothing is kept between calls. Order inside a step (docs/model.md
sections 2-5 and 8), all at the step's start time t = k dt unless said otherwise:

1. `refresh`: neighbours (Verlet list reused), the border loop (re-detected every
   border_interval steps) and its geometry, the density (every density_interval steps);
2. sigma(rho) (Eq 3), the OU update of eta (Eq 4), the forces of Eq 1 split into c and R: the
   sum of the terms of `model.forces.TERMS` in their order (`forces.total_force`);
3. one integrator step (x, v at t + dt), the rest re-evaluated with the end-of-step eta;
4. divisions (Eq 7) at t + dt, the caches kept valid for the daughters.

What persists between steps is the `Caches` (Verlet list, border loop, density, the step
counter that times their refreshes). Randomness enters only through `StepNoise`: the step's
standard normals for Eq 4 and the division generator, drawn from in a fixed order (Eq 7's
uniforms, then the division directions, then the daughters' sector angles). So a run, a
sequence of steps fed by the streams of `model.noise.rng_streams`, stays a pure function of
(params, substrate, seed, stream): same seed, same bytes.

The step does not judge its result: it returns the largest displacement and speed in its
`Diagnostics`, and the run loop (simulate.py) applies the guard. A step whose positions or
velocities came out non-finite returns them undivided, for the guard to report.
"""

from __future__ import annotations

import dataclasses
import time as _time
from dataclasses import dataclass

import numpy as np

from ..config.params import Params
from ..model import border as border_mod
from ..model import forces
from ..model.density import local_density
from ..model.division import divide, dividing_cells
from ..model.neighbours import (
    Neighbourhood,
    NeighbourList,
    extend_for_division,
    neighbour_search,
    sector_frame_vectors,
)
from ..model.noise import ou_update
from ..model.state import State
from . import integrators


class Clock:
    """Wall time per part of the step (s), accumulated over a run (attrs cost_<part>_s).

    A profiler only: it reads the time and changes no number. `lap(part)` adds the time since
    the previous lap (or `start`) to `total[part]`.
    """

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


def _no_lap(part):
    """The lap of a step run without a clock."""


@dataclass(frozen=True)
class Caches:
    """What persists from one step to the next (all optional at the first step).

    step:    the index k of the state they belong to (t = k dt); it times the refreshes
    verlet:  the Verlet list of candidate pairs (`model.neighbours.NeighbourList`), or None
    border:  the last detected `model.border.Border` (loop (L,), detached (N,) bool), or None
    density: (N,) 1/um^2, the last refreshed density (daughters inherit the mother's), or None
    frame:   (cos, sin) (N,) each of the cells' sector start angles under sector_frame random
             (`model.neighbours.sector_frame_vectors`), kept through divisions, or None

    A step never changes the arrays of the caches it is given, with one exception kept for speed:
    a division appends the daughters' pairs to the Verlet list's buffer past its used rows
    (`NeighbourList.append`), so of two steps taken from the same caches with different division
    draws only the later one's Verlet list is valid. A run never steps from old caches.
    """

    step: int = 0
    verlet: NeighbourList | None = None
    border: border_mod.Border | None = None
    density: np.ndarray | None = None
    frame: tuple[np.ndarray, np.ndarray] | None = None

    @property
    def neighbour_rebuilds(self) -> int:
        """Rebuilds of the Verlet list so far (0 without one)."""
        return 0 if self.verlet is None else self.verlet.rebuilds


@dataclass(frozen=True)
class Context:
    """What a state looks like at its step, as the forces and the recorder see it.

    neighbours: the `model.neighbours.Neighbourhood` (the relation as pairs), or None when not
        needed (`refresh`)
    border: the `Border` in force (loop (L,), detached (N,) bool)
    geometry: the loop's `BorderGeometry` at the current positions (H (L,) 1/um, d2H, normals)
    density: (N,) 1/um^2
    band_fallback: the border was re-detected at this step with the full triangulation although
        border_method band applies
    """

    neighbours: Neighbourhood | None
    border: border_mod.Border
    geometry: border_mod.BorderGeometry
    density: np.ndarray
    band_fallback: bool


@dataclass(frozen=True)
class StepNoise:
    """The random input of one step.

    xi: (N, 2) standard normals of the OU update (Eq 4), one pair per living cell
    division: the generator of Eq 7's clock and the division directions (advanced by the step)
    """

    xi: np.ndarray
    division: np.random.Generator


@dataclass(frozen=True)
class Diagnostics:
    """What a step reports besides the new state.

    context: the `Context` at the step's start (what the recorder stores for time t)
    displacement: um, the largest |x(t + dt) - x(t)| over cells (NaN if non-finite)
    max_speed: um/h, the largest |v(t + dt)| over cells (inf or NaN if non-finite)
    n_clipped: cells whose sigma(rho) was clipped at 0 in this step
    """

    context: Context
    displacement: float
    max_speed: float
    n_clipped: int


def refresh(state: State, caches: Caches, p: Params, neighbours: bool = True,
            clock: Clock | None = None) -> tuple[Caches, Context]:
    """The neighbours, border and density of `state` at step caches.step.

    The border is re-detected when there is none or every border_interval steps, the density
    when there is none or every density_interval steps. neighbours=False skips the neighbour
    search unless the border detection needs it (the last recorded state: no forces follow).
    Returns the updated caches (same step) and the `Context`.
    """
    lap = clock.lap if clock is not None else _no_lap
    k = caches.step
    verlet, brd, rho, frame = caches.verlet, caches.border, caches.density, caches.frame
    detect = brd is None or k % p.border_interval == 0
    nb = sectors = None
    if neighbours or detect:
        if frame is None or p.sector_frame != "random":
            frame = sector_frame_vectors(p, state.v, state.sector_angle)
        nb, verlet, sectors = neighbour_search(state.x, p, verlet, frame)
    lap("neighbours")
    fallback = False
    if detect:
        brd = border_mod.detect_border(state.x, p, sectors)
        fallback = brd.method != "band" and border_mod.band_applies(p)
    geo = border_mod.border_geometry(state.x, brd.loop, p)
    lap("border")
    if rho is None or k % p.density_interval == 0:
        rho = local_density(state.x, p)
    lap("density")
    return (Caches(k, verlet, brd, rho, frame if p.sector_frame == "random" else None),
            Context(nb, brd, geo, rho, bool(fallback)))


def step(state: State, caches: Caches, params: Params, noise: StepNoise,
         clock: Clock | None = None, search=None) -> tuple[State, Caches, Diagnostics]:
    """Advance `state` (at t = caches.step dt) by one step of params.dt (h).

    Returns the state at the next step (t = (k + 1) dt; daughters born in this step carry the
    birth time t + dt), the caches for it (step k + 1) and the step's `Diagnostics`. The caches
    are not returned inside the state because a run holds both: a step is a pure function of its
    four arguments, the division generator's position included. `clock` only times the parts.
    `search` replaces `refresh` (same signature): `numerics.reference.plain_refresh` finds the
    same neighbours and border the plain way, for the reference step.
    """
    p = params
    lap = clock.lap if clock is not None else _no_lap
    caches, ctx = (search or refresh)(state, caches, p, clock=clock)
    brd, geo, rho = ctx.border, ctx.geometry, ctx.density

    inputs = forces.Inputs.of(ctx.neighbours, rho, brd.loop, geo, p)   # sigma(rho) (Eq 3) too
    eta_next = ou_update(state.eta, p.dt, p.tau, noise.xi)
    c, R = forces.total_force(state.x, state.v, state.eta, inputs, p)   # walks forces.TERMS

    def rest_fn(x, v):
        return forces.total_force(x, v, eta_next, inputs, p)[1]

    lap("forces")
    x_new, v_new = integrators.SCHEMES[p.integrator](state.x, state.v, c, R, p.dt, rest_fn)
    dx = x_new - state.x
    disp = float(np.sqrt(np.max(dx[:, 0] ** 2 + dx[:, 1] ** 2, initial=0.0)))
    vmax = float(np.sqrt(np.max(v_new[:, 0] ** 2 + v_new[:, 1] ** 2, initial=0.0)))
    # the state at t + dt: births are stamped with this t, the next step runs at (k + 1) dt
    st = dataclasses.replace(state, x=x_new, v=v_new, eta=eta_next, t=state.t + p.dt)
    diag = Diagnostics(ctx, disp, vmax, int(inputs.n_clipped))
    lap("integrator")
    # NaN fails every comparison, an infinite v makes x infinite: nothing to divide
    if not (np.isfinite(disp) and vmax < np.inf):
        return st, caches, diag

    verlet, brd, frame = caches.verlet, caches.border, caches.frame
    mothers = dividing_cells(rho, p.dt, p, noise.division)
    if len(mothers):
        n_before = st.n
        st = divide(st, mothers, p, noise.division)
        verlet = extend_for_division(verlet, st.x, mothers, n_before,
                                     p.r_cut + p.neighbour_skin)
        rho = np.concatenate([rho, rho[mothers]])
        brd = border_mod.Border(brd.loop, np.concatenate([brd.detached, brd.detached[mothers]]))
        if frame is not None:                    # the daughters' new sector angles
            frame = tuple(_redrawn(f, fn, st.sector_angle, mothers, n_before)
                          for f, fn in zip(frame, (np.cos, np.sin)))
    st.t = (caches.step + 1) * p.dt
    lap("division")
    return st, Caches(caches.step + 1, verlet, brd, rho, frame), diag


def _redrawn(values: np.ndarray, fn, angle: np.ndarray, mothers: np.ndarray, n_before: int):
    """fn of the angles of cells redrawn at division (the mothers' indices and the cells from
    n_before on), the other cells' values kept: `values` (n_before,) -> (N,)."""
    out = np.concatenate([values, fn(angle[n_before:])])
    out[mothers] = fn(angle[mothers])
    return out
