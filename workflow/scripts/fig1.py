"""Rule fig1: Fig 1 (monolayer at 16 h, seeding statistics) from the substrate runs and Table 1."""
from wfutil import logged

from leadercells.figures import fig1

with logged(snakemake.log[0]):
    inp, out = snakemake.input, snakemake.output
    fig1.make(list(inp.runs), out.png, out.pdf, inp.table, inp.reference,  # atomic
              t=float(snakemake.params.t))
