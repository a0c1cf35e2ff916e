"""What a restart costs beyond the steps it runs (issue 30: "no more than a few steps").

    python benchmarks/restart_overhead.py [--substrate 33kPa] [--seed 0] [--at 16] [--repeats 7]

A default 20 h run (record full, hourly checkpoints) is simulated once and written to a temporary
run file. Then, from its checkpoint at --at h, restarts of m1 and m2 steps are timed (median over
repeats), in three ways: from the Checkpoint in memory (`core.restart.continue_run`, what the
replay ensembles do), from the Dataset in memory (`lc.restart(ds, ...)`: the checkpoint read from
the Dataset) and from the run file (`lc.restart(path, ...)`: opening the file, reading only the
checkpoint and lineage, hashing the file). The cost per step of those steps is the slope
(t(m2) - t(m1)) / (m2 - m1); the overhead is the intercept t(m1) - m1 x slope, printed in ms and
in steps. One core (OMP/BLAS threads 1). Wall times depend on the machine's load: quote medians.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import leadercells as lc  # noqa: E402
from leadercells.core import io  # noqa: E402
from leadercells.core.checkpoint import read_checkpoint  # noqa: E402
from leadercells.core.command import run_file  # noqa: E402
from leadercells.core.restart import continue_run, run_params_of  # noqa: E402


def _median_time(fn, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--substrate", default="33kPa")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--at", type=float, default=16.0)
    ap.add_argument("--steps", type=int, nargs=2, default=[5, 65], metavar=("M1", "M2"))
    ap.add_argument("--repeats", type=int, default=7)
    args = ap.parse_args(argv)
    ds = run_file(lc.simulate(args.substrate, seed=args.seed, hours=20.0))
    p = run_params_of(ds)
    ck = read_checkpoint(ds, args.at)
    parent, birth = ds["parent"].values, ds["birth_time"].values
    print(f"{args.substrate} seed {args.seed}: checkpoint at {args.at} h, {ck.state.n} cells; "
          f"median of {args.repeats} repeats (wall time, machine load as it is)")
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "run.nc")
        io.write_dataset(ds, path)
        ways = {
            "checkpoint in memory": lambda h: continue_run(ck, p, args.substrate, args.seed, 0, h,
                                                           parent, birth),
            "Dataset in memory": lambda h: lc.restart(ds, at=args.at, hours=h),
            "run file": lambda h: lc.restart(path, at=args.at, hours=h),
        }
        m1, m2 = args.steps
        for name, fn in ways.items():
            t1 = _median_time(lambda fn=fn: fn(m1 * p.dt), args.repeats)
            t2 = _median_time(lambda fn=fn: fn(m2 * p.dt), args.repeats)
            per_step = (t2 - t1) / (m2 - m1)
            over = t1 - m1 * per_step
            print(f"  {name:22s} {m1} steps {1e3 * t1:7.1f} ms, {m2} steps {1e3 * t2:7.1f} ms: "
                  f"{1e3 * per_step:.2f} ms per step, overhead {1e3 * over:6.1f} ms = "
                  f"{over / per_step:5.1f} steps")


if __name__ == "__main__":
    main()
