"""Rules numerics_speed_accuracy, numerics_stability: leadercells.figures.numerics.<figure>."""
from wfutil import logged

from leadercells.figures import numerics

with logged(snakemake.log[0]):
    draw = getattr(numerics, snakemake.params.figure)
    draw(dict(snakemake.input.items()), snakemake.output.png, snakemake.output.pdf,
         **dict(snakemake.params.kwargs))  # atomic
