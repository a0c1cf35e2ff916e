"""Rule fig1: Fig 1 (monolayer at 16 h, seeding statistics) and Table 1, from the substrate runs."""
from leadercells.figures import fig1
from wfutil import atomic, logged

with logged(snakemake.log[0]):
    out = snakemake.output
    with atomic(out.png, out.pdf, out.table) as (png, pdf, table):
        fig1.make(list(snakemake.input.runs), png, pdf, table, snakemake.input.reference,
                  t=float(snakemake.params.t))
