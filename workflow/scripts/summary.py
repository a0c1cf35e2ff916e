"""Rule summary: measure each run of one experiment at analysis.measure_time, one row per run
(the section-9 observables, then the morphology: fingers, facets, lattice order, cohesion)."""
import pandas as pd
from wfutil import logged, write_csv

import leadercells as lc
from leadercells.measure.summary import measure_summary
from leadercells.planning.experiments import experiment_runs, run_meta

with logged(snakemake.log[0]):
    config, analysis = snakemake.config, snakemake.params.analysis
    runs = experiment_runs(config, snakemake.wildcards.experiment)
    rows = []
    for run, path in zip(runs, snakemake.input.runs, strict=True):
        ds = lc.io.read_dataset(path)  # a truncated or corrupt file: one line naming it (RunFileError)
        try:
            values = measure_summary(ds, analysis)
        except Exception as err:
            raise RuntimeError(f"{path}: measurement failed: {err}") from err
        meta = {**run_meta(run, config), "dt_min": 60.0 * float(ds.attrs["dt"])}  # the step it ran at
        clash = sorted(set(meta) & set(values))
        if clash:
            raise ValueError(f"{path}: measurement column(s) {clash} clash with the run "
                             f"labels {list(meta)}; rename the grid key")
        rows.append({**meta, **values})
        print(f"{run.name}: {values}", flush=True)
    write_csv(pd.DataFrame(rows), snakemake.output.summary)
