"""Rule leader_figure: results/figures/<folder>.png (figures.leaders)."""
from wfutil import logged

from leadercells.figures.leaders import leaders_figure

with logged(snakemake.log[0]):
    leaders_figure(snakemake.input.scores, snakemake.input.added, snakemake.input.reliability,
                   snakemake.output.figure, horizon=float(snakemake.params.horizon),
                   title=snakemake.params.title)
