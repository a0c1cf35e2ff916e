"""Median cost of one time step, split by part, for monolayers of N cells.

    python benchmarks/step_cost.py [--sizes 400 1000 3000 10000] [--steps 30] [--repeats 5]

Each size is a Table 1 disc of the 33 kPa substrate scaled to N cells at the same density. A
repeat runs `steps` steps of the real loop (default settings of config/config.yaml) from a fresh
seeding; the loop's own per-part clocks (attrs cost_<part>_s) give ms per step. Printed: the
median over repeats of each part and of the total, on one core (set OMP/BLAS threads to 1).
The measurement is leadercells.studies.numerics.cost (the workflow's rule numerics_step_cost calls it too).
"""

from __future__ import annotations

import argparse
import os

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import leadercells as lc  # noqa: E402
from leadercells.studies.numerics.cost import step_cost_report  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--sizes", type=int, nargs="+", default=[400, 1000, 3000, 10000])
    ap.add_argument("--steps", type=int, default=30)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--substrate", default="33kPa")
    ap.add_argument("--config", default=os.path.join(ROOT, "config", "config.yaml"))
    ap.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    args = ap.parse_args(argv)
    step_cost_report(args.sizes, args.steps, args.repeats, args.substrate,
                     lc.load_config(args.config), lc.parse_set(args.overrides),
                     out=lambda line: print(line, flush=True))


if __name__ == "__main__":
    main()
