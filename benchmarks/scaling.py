"""Step cost and peak memory against the number of cells, and the fitted exponent.

    python benchmarks/scaling.py [--sizes 400 1000 3000 10000 30000 100000] [--steps 20]

Each N runs in its own process (so its peak resident memory, ru_maxrss, is its own): a 33 kPa disc
scaled to N cells at the Table 1 density, `steps` steps of the real loop with default settings,
median ms per step over `--repeats` windows. Printed per N: ms per step, ms per step per 1000
cells, peak MB; then the least-squares exponent b of cost ~ N^b (N log N has b slightly above 1).
For N >= 30000 the seeding uses seed_min_distance 0.7 (RSA at 0.75 nears jamming on a large
disc); that changes the local order of the initial packing, not the density.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import numpy as np  # noqa: E402

import leadercells as lc  # noqa: E402
from leadercells.studies.numerics.cost import step_cost  # noqa: E402

CONFIG = lc.load_config(os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                     "config", "config.yaml"))


def one(n: int, steps: int, repeats: int) -> dict:
    over = {"seed_min_distance": 0.7} if n >= 30000 else {}
    res = step_cost(n, steps, repeats, config=CONFIG, **over)
    res["peak_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    return res


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--sizes", type=int, nargs="+", default=[400, 1000, 3000, 10000, 30000, 100000])
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--one", type=int, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.one:
        print(json.dumps(one(args.one, args.steps, args.repeats)))
        return
    print(f"{'N':>7} {'ms/step':>10} {'ms/step/1k':>11} {'peak MB':>9}   parts (ms/step)")
    ns, costs = [], []
    for n in args.sizes:
        out = subprocess.run([sys.executable, __file__, "--one", str(n), "--steps", str(args.steps),
                              "--repeats", str(args.repeats)], capture_output=True, text=True,
                             check=True)
        r = json.loads(out.stdout.strip().splitlines()[-1])
        parts = " ".join(f"{k}={v:.2f}" for k, v in r.items() if k not in ("total", "peak_mb"))
        print(f"{n:>7} {r['total']:10.2f} {1000 * r['total'] / n:11.3f} {r['peak_mb']:9.0f}   "
              f"{parts}", flush=True)
        ns.append(n)
        costs.append(r["total"])
    if len(ns) >= 2:
        b = np.polyfit(np.log(ns), np.log(costs), 1)[0]
        big = [i for i, n in enumerate(ns) if n >= 1000]
        line = f"fitted exponent: cost ~ N^{b:.2f} over N = {ns[0]}..{ns[-1]}"
        if len(big) >= 2:
            b2 = np.polyfit(np.log(np.array(ns)[big]), np.log(np.array(costs)[big]), 1)[0]
            line += f"; N^{b2:.2f} over N >= 1000"
        print(line)


if __name__ == "__main__":
    main()
