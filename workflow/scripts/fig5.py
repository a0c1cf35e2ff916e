"""Rule fig5: leader trajectories and tortuosity per substrate, from the onset table and runs."""
from wfutil import atomic, logged

from leadercells.figures import fig5

with logged(snakemake.log[0]):
    with atomic(snakemake.output.png, snakemake.output.pdf) as (png, pdf):
        fig5.make(snakemake.input.onsets, list(snakemake.input.runs), png, pdf)
