"""Rule timestep_check: every candidate against the reference (leadercells.studies.numerics.timestep)."""
import pandas as pd
from wfutil import logged, write_csv

from leadercells.figures.numerics import timestep_figure
from leadercells.studies.numerics.timestep import cheapest_passing, timestep_plan, timestep_verdicts

with logged(snakemake.log[0]):
    plan = timestep_plan(snakemake.config)
    runs = pd.concat([pd.read_csv(f) for f in snakemake.input.rows], ignore_index=True)
    verdicts = timestep_verdicts(runs, plan)
    write_csv(runs, snakemake.output.runs)
    write_csv(verdicts, snakemake.output.verdicts)
    timestep_figure(verdicts, plan, snakemake.output.png)
    print(verdicts.groupby("setting")[["verdict", "cost_ratio"]].first().to_string())
    print("cheapest passing:", cheapest_passing(verdicts), flush=True)
