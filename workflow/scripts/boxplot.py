"""Rule boxplot: box plots of one experiment's measurements (section 9 and morphology) over its
groups."""
import pandas as pd
from wfutil import logged

from leadercells.figures.boxplot import DEFAULT_MEASUREMENTS, experiment_boxplot
from leadercells.measure.morphology import TESTED

with logged(snakemake.log[0]):
    summary = pd.read_csv(snakemake.input.summary)
    stats = pd.read_csv(snakemake.input.stats)
    experiment_boxplot(summary, stats, snakemake.params.group, snakemake.output.png,  # atomic
                       measurements=DEFAULT_MEASUREMENTS + TESTED)
