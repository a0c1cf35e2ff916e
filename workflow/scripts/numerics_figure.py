"""Rules numerics_speed_accuracy, numerics_stability: leadercells.figures.numerics.<figure>."""
from leadercells.figures import numerics
from wfutil import logged

with logged(snakemake.log[0]):
    draw = getattr(numerics, snakemake.params.figure)
    draw(dict(snakemake.input.items()), snakemake.output.png, snakemake.output.pdf,
         **dict(snakemake.params.kwargs))  # atomic
