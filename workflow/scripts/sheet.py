"""Rule sheet_figure: one simulated sheet at 16 h (the README's picture) from one run file."""
from wfutil import logged

from leadercells.figures import fig1

with logged(snakemake.log[0]):
    fig1.sheet(snakemake.input.run, snakemake.output.png, t=float(snakemake.params.t))  # atomic
