"""Rule timestep_runs: the runs of one job of the time-step check, measured (one row each)."""
from wfutil import logged, write_csv

from leadercells.studies.numerics.timestep import run_timestep_job, timestep_plan

with logged(snakemake.log[0]):
    plan = timestep_plan(snakemake.config)
    wc = snakemake.wildcards
    rows = run_timestep_job(snakemake.config, plan, wc.tset, wc.nsub, int(wc.tchunk))
    print(rows.to_string(), flush=True)
    write_csv(rows, snakemake.output.rows)
