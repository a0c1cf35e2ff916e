"""Rule robustness_seeding: each substrate run's seeding at 0 h as Table 1 sums it."""
from wfutil import logged, write_csv

from leadercells.measure.seeding_stats import seeding_runs

with logged(snakemake.log[0]):
    table = seeding_runs(list(snakemake.input.runs))
    write_csv(table, snakemake.output.seeding)
    print(table.to_string(), flush=True)
