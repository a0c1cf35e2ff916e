"""Rule numerics_statistical: the seeds of one statistical setting, simulated and measured."""
import json

from wfutil import atomic, logged, write_csv

from leadercells.studies.numerics import study_plan
from leadercells.studies.numerics.runners import run_statistical_job

with logged(snakemake.log[0]):
    plan = study_plan(snakemake.config)
    job = plan.stat_job(snakemake.wildcards.njob)
    rows, traces = run_statistical_job(snakemake.config, job, plan,
                                       log=lambda msg: print(msg, flush=True))
    write_csv(rows, snakemake.output.rows)
    with atomic(snakemake.output.traces) as tmp, open(tmp, "w") as fh:
        json.dump(traces, fh)
