"""Rule sensitivity_indices: Morris indices per parameter, observable and substrate."""
import pandas as pd
from wfutil import logged, write_csv

from leadercells.studies.sensitivity import indices

with logged(snakemake.log[0]):
    design = pd.read_csv(snakemake.input.design)
    runs = pd.concat([pd.read_csv(p) for p in snakemake.input.chunks], ignore_index=True)
    runs = runs.sort_values(["point", "substrate", "seed"], kind="stable").reset_index(drop=True)
    table = indices(snakemake.config, design, runs)
    print(f"{len(runs)} runs, {int((runs['status'] != 'ok').sum())} unstable", flush=True)
    print(table.to_string(), flush=True)
    write_csv(runs, snakemake.output.runs)
    write_csv(table, snakemake.output.indices)
