"""Rules fig6, fig7, fig8 (rule event_map_figure): leadercells.figures.<figure>.make(maps, ...)."""
import importlib

from wfutil import atomic, logged

with logged(snakemake.log[0]):
    figure = importlib.import_module(f"leadercells.figures.{snakemake.wildcards.figure}")
    with atomic(snakemake.output.png, snakemake.output.pdf) as (png, pdf):
        figure.make(snakemake.input.maps, png, pdf, events_csv=snakemake.input.table)
