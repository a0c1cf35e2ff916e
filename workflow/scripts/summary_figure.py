"""Rules fig2, fig3, fig4: a figure drawn from experiment summaries and statistics.

Calls leadercells.figures.<params.figure>.make(summaries, stats, out_png, out_pdf, reference): one
path each for a figure of one experiment, lists (in FIGURE_EXPERIMENTS order) for several.
"""
import importlib

from wfutil import logged


def paths(value):
    return value if isinstance(value, str) else list(value)


with logged(snakemake.log[0]):
    figure = importlib.import_module(f"leadercells.figures.{snakemake.params.figure}")
    figure.make(paths(snakemake.input.summaries), paths(snakemake.input.stats),  # atomic
                snakemake.output.png, snakemake.output.pdf, snakemake.input.reference)
