"""The cost of one time step, split by part, for monolayers of N cells (ms per step).

Each size is a Table 1 disc of one substrate scaled to N cells at the same density. A repeat runs
`steps` steps of the real loop from a fresh seeding (seed = repeat); the loop's own per-part
clocks (attrs cost_<part>_s, docs/netcdf.md) give ms per step, and `step_cost` returns the median
over repeats of each part and of the total. `reference_cost` times the plain vectorised
reference step (`numerics.reference`) the same way, from the same seedings, with the shipped
refresh intervals or as the model is written (every quantity every step). Called by
benchmarks/step_cost.py, benchmarks/scaling.py and the workflow rule numerics_step_cost
(results/numerics/step_cost.txt). Run layer: it calls the simulator. Units: ms per step, um.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence

import numpy as np

from ...config.params import resolve_params
from ...core.simulate import simulate
from ...core.step import Caches, Clock, StepNoise
from ...model.noise import rng_streams
from ...model.seeding import seed_monolayer
from .reference import plain_params, reference_step


def scaled(n: int, substrate: str = "33kPa", config: Mapping | str | None = None,
           **over) -> dict:
    """Overrides that scale the substrate's disc to n cells at its Table 1 density: n_cells and
    diameter (um) = diameter sqrt(n / n_cells), plus `over`."""
    base = resolve_params(config, substrate)
    diameter = base.diameter * np.sqrt(n / base.n_cells)
    return dict(over, n_cells=n, diameter=float(diameter))


def step_cost(n: int, steps: int, repeats: int, substrate: str = "33kPa",
              config: Mapping | str | None = None, **over) -> dict:
    """Median over `repeats` runs of `steps` steps of ms per step: one key per part of the loop
    (in the loop's order) and 'total' (the loop's wall time)."""
    p = resolve_params(config, substrate, scaled(n, substrate, config, **over))
    rows = []
    for r in range(repeats):
        ds = simulate(substrate, seed=r, hours=steps * p.dt, params=p, record=[0.0])
        row = {k[5:-2]: 1e3 * v / steps for k, v in ds.attrs.items()
               if k.startswith("cost_") and k.endswith("_s")}
        row["total"] = 1e3 * ds.attrs["wall_time_s"] / steps
        rows.append(row)
    return {k: float(np.median([row[k] for row in rows])) for k in rows[0]}


def reference_cost(n: int, steps: int, repeats: int, substrate: str = "33kPa",
                   config: Mapping | str | None = None, as_written: bool = False, **over) -> dict:
    """`step_cost` of the plain reference step (same seedings): ms per step by part and total.

    as_written: every refresh interval 1 and the exact pair-sum density (`reference.AS_WRITTEN`)
    instead of the shipped settings."""
    p = plain_params(resolve_params(config, substrate, scaled(n, substrate, config, **over)),
                     as_written)
    rows = []
    for r in range(repeats):
        rngs = rng_streams(r, substrate)
        st = seed_monolayer(p, rngs["seeding"])
        if p.sector_frame != "random":
            st.sector_angle = None
        caches, clock = Caches(), Clock()
        t0 = time.perf_counter()
        for _ in range(steps):
            clock.start()
            xi = rngs["noise"].standard_normal((st.n, 2))
            clock.lap("forces")
            st, caches, _ = reference_step(st, caches, p, StepNoise(xi, rngs["division"]), clock)
        wall = time.perf_counter() - t0
        row = {k: 1e3 * v / steps for k, v in clock.total.items()}
        row["total"] = 1e3 * wall / steps
        rows.append(row)
    return {k: float(np.median([row[k] for row in rows])) for k in rows[0]}


def step_cost_report(sizes: Sequence[int], steps: int, repeats: int, substrate: str = "33kPa",
                     config: Mapping | str | None = None, overrides: Mapping | None = None,
                     out: Callable[[str], object] = print) -> list[dict]:
    """`step_cost` for each size, printed through `out` as a table (a header line, then one line
    per N: N, ms per step of each part and the total). Returns the rows."""
    over = dict(overrides or {})
    out(f"median ms per step over {repeats} repeats of {steps} steps "
        f"({substrate}, overrides {over or 'none'}); reference: the plain vectorised step "
        f"(numerics.reference) with the shipped refresh intervals ('plain') and with every "
        f"quantity every step ('as written')")
    rows = []
    for i, n in enumerate(sizes):
        res = step_cost(n, steps, repeats, substrate, config, **over)
        plain = reference_cost(n, steps, repeats, substrate, config, False, **over)["total"]
        written = reference_cost(n, steps, repeats, substrate, config, True, **over)["total"]
        if i == 0:
            out(f"{'N':>7} " + " ".join(f"{k:>11}" for k in res)
                + f" {'plain':>9} {'ratio':>6} {'as written':>10} {'ratio':>6}")
        out(f"{n:>7} " + " ".join(f"{v:11.3f}" for v in res.values())
            + f" {plain:9.3f} {plain / res['total']:6.1f} {written:10.3f} "
              f"{written / res['total']:6.1f}")
        rows.append({"n": n, **res, "reference_plain": plain, "reference_as_written": written})
    return rows
