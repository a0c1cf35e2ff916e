"""Rules numerics_speed_accuracy, numerics_stability: leadercells.figures.numerics.<figure>."""
from leadercells.figures import numerics
from wfutil import atomic, logged

with logged(snakemake.log[0]):
    draw = getattr(numerics, snakemake.params.figure)
    with atomic(snakemake.output.png, snakemake.output.pdf) as (png, pdf):
        draw(dict(snakemake.input.items()), png, pdf)
