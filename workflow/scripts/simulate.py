"""Rule simulate_*: run every seed of one grid point of an experiment in this process and write
each run file (docs/netcdf.md), whole or not at all."""
import time

import leadercells as lc
from leadercells.experiments import point_runs, record_frames
from wfutil import logged

with logged(snakemake.log[0]):
    config = snakemake.config
    runs = point_runs(config, snakemake.wildcards.experiment, snakemake.wildcards.point)
    paths = {run.path: run for run in runs}
    for path in snakemake.output.runs:
        run = paths[path]
        t0 = time.perf_counter()
        ds = lc.simulate(substrate=run.substrate, seed=run.seed, hours=run.hours, config=config,
                         overrides=run.overrides, record=record_frames(run, config),
                         stream=run.stream, progress=False)
        lc.io.write_dataset(ds, path)  # atomic: temporary file, then rename
        print(f"{path}: substrate {run.substrate}, seed {run.seed}, {run.hours} h, record "
              f"{run.record}, overrides {run.overrides}, stream {run.stream}: "
              f"{time.perf_counter() - t0:.2f} s", flush=True)
