"""Rule stats: one-way ANOVA and Bonferroni pairwise tests of each section-9 measurement over the groups."""
import pandas as pd

from leadercells.measure.observables import MEASUREMENTS
from leadercells.measure.stats import stats_table
from wfutil import logged, write_csv

with logged(snakemake.log[0]):
    summary = pd.read_csv(snakemake.input.summary)
    measurements = [c for c in MEASUREMENTS if c in summary.columns]
    group = snakemake.params.group
    print(f"grouping by {group!r}; measurements {measurements}")
    write_csv(stats_table(summary, group, measurements), snakemake.output.stats)
