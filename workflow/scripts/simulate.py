"""Rule simulate_*: run every seed of one grid point of an experiment in this process and write
each run file (docs/netcdf.md), whole or not at all."""
from wfutil import logged

import leadercells as lc
from leadercells.core.checkpoint import side_file_path
from leadercells.core.command import is_machine_attr, run_file
from leadercells.planning.experiments import point_runs, record_frames

with logged(snakemake.log[0]):
    config = snakemake.config
    runs = {run.path: run for run in
            point_runs(config, snakemake.wildcards.experiment, snakemake.wildcards.point)}
    for path in snakemake.output.runs:
        run = runs[path]
        print(f"{run.path}: substrate {run.substrate}, seed {run.seed}, {run.hours} h, "
              f"record {run.record}, overrides {run.overrides}, stream {run.stream}", flush=True)
        ds = lc.simulate(substrate=run.substrate, seed=run.seed, hours=run.hours, config=config,
                         overrides=run.overrides, record=record_frames(run, config),
                         stream=run.stream, progress=False,
                         checkpoint_file=side_file_path(path))   # a killed job resumes from it
        # the machine's timings go to this log, not into the file (a rerun gives the same bytes)
        print("timing: " + ", ".join(f"{k} {v:.4g}" for k, v in ds.attrs.items()
                                     if is_machine_attr(k)))
        print(f"reproduce: {ds.attrs['command']} --out {run.path}", flush=True)
        lc.io.write_dataset(run_file(ds), path)  # atomic: temporary file, then rename
