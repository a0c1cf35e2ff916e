"""Rule sensitivity_figure: the screen's heat map (leadercells.figures.sensitivity)."""
import pandas as pd
from wfutil import logged

from leadercells.figures.sensitivity import heatmap

with logged(snakemake.log[0]):
    heatmap(pd.read_csv(snakemake.input.indices), pd.read_csv(snakemake.input.runs),
            snakemake.config["sensitivity"], snakemake.output.png, snakemake.output.pdf,
            float(snakemake.config["analysis"]["measure_time"]))
