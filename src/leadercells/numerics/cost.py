"""The cost of one time step, split by part, for monolayers of N cells (ms per step).

Each size is a Table 1 disc of one substrate scaled to N cells at the same density. A repeat runs
`steps` steps of the real loop from a fresh seeding (seed = repeat); the loop's own per-part
clocks (attrs cost_<part>_s, docs/netcdf.md) give ms per step, and `step_cost` returns the median
over repeats of each part and of the total. Called by benchmarks/step_cost.py, benchmarks/scaling.py
and the workflow rule numerics_step_cost (results/numerics/step_cost.txt). Run layer: it calls the
simulator. Units: ms per step, um.
"""

from __future__ import annotations

from typing import Callable, Mapping, Sequence

import numpy as np

from ..params import resolve_params
from ..simulate import simulate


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


def step_cost_report(sizes: Sequence[int], steps: int, repeats: int, substrate: str = "33kPa",
                     config: Mapping | str | None = None, overrides: Mapping | None = None,
                     out: Callable[[str], object] = print) -> list[dict]:
    """`step_cost` for each size, printed through `out` as a table (a header line, then one line
    per N: N, ms per step of each part and the total). Returns the rows."""
    over = dict(overrides or {})
    out(f"median ms per step over {repeats} repeats of {steps} steps "
        f"({substrate}, overrides {over or 'none'})")
    rows = []
    for i, n in enumerate(sizes):
        res = step_cost(n, steps, repeats, substrate, config, **over)
        if i == 0:
            out(f"{'N':>7} " + " ".join(f"{k:>11}" for k in res))
        out(f"{n:>7} " + " ".join(f"{v:11.3f}" for v in res.values()))
        rows.append({"n": n, **res})
    return rows
