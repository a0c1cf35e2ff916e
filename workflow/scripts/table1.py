"""Rule table1: Table 1 (the model's seeding at 0 h beside the paper's) from the substrate runs."""
from wfutil import logged, write_csv

from leadercells.measure import table1
from leadercells.measure.reference import as_reference

with logged(snakemake.log[0]):
    paper = as_reference(snakemake.input.reference)["seeding"]
    table = table1(list(snakemake.input.runs), paper)
    write_csv(table, snakemake.output.table)
    print(table.to_string(), flush=True)
