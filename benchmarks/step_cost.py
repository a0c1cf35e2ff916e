"""Median cost of one time step, split by part, for monolayers of N cells.

    python benchmarks/step_cost.py [--sizes 400 1000 3000 10000] [--steps 30] [--repeats 5]

Each size is a Table 1 disc of the 33 kPa substrate scaled to N cells at the same density. A
repeat runs `steps` steps of the real loop (default settings of config/config.yaml) from a fresh
seeding; the loop's own per-part clocks (attrs cost_<part>_s) give ms per step. Printed: the
median over repeats of each part and of the total, on one core (set OMP/BLAS threads to 1).
"""

from __future__ import annotations

import argparse
import os

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import numpy as np  # noqa: E402

import leadercells as lc  # noqa: E402
from leadercells.simulate import _Clock  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def scaled(n: int, substrate: str = "33kPa", config=None, **over):
    cfg = lc.load_config(config or os.path.join(ROOT, "config", "config.yaml"))
    base = lc.resolve_params(cfg, substrate)
    diameter = base.diameter * np.sqrt(n / base.n_cells)
    return cfg, dict(over, n_cells=n, diameter=float(diameter))


def step_cost(n: int, steps: int, repeats: int, substrate: str = "33kPa", **over) -> dict:
    cfg, over = scaled(n, substrate, **over)
    p = lc.resolve_params(cfg, substrate, over)
    rows = []
    for r in range(repeats):
        ds = lc.simulate(substrate, seed=r, hours=steps * p.dt, params=p, record=[0.0])
        row = {k: 1e3 * ds.attrs[f"cost_{k}_s"] / steps for k in _Clock.PARTS}
        row["total"] = 1e3 * ds.attrs["wall_time_s"] / steps
        rows.append(row)
    return {k: float(np.median([row[k] for row in rows])) for k in rows[0]}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--sizes", type=int, nargs="+", default=[400, 1000, 3000, 10000])
    ap.add_argument("--steps", type=int, default=30)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--substrate", default="33kPa")
    ap.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    args = ap.parse_args(argv)
    over = lc.parse_set(args.overrides)
    parts = list(_Clock.PARTS) + ["total"]
    print(f"median ms per step over {args.repeats} repeats of {args.steps} steps "
          f"({args.substrate}, overrides {over or 'none'})")
    print(f"{'N':>7} " + " ".join(f"{k:>11}" for k in parts))
    for n in args.sizes:
        res = step_cost(n, args.steps, args.repeats, args.substrate, **over)
        print(f"{n:>7} " + " ".join(f"{res[k]:11.3f}" for k in parts), flush=True)


if __name__ == "__main__":
    main()
