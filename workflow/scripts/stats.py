"""Rule stats: one-way ANOVA and Bonferroni pairwise tests of every measurement over the groups."""
import pandas as pd

from leadercells.experiments import meta_columns
from leadercells.measure.stats import stats_table
from wfutil import logged, write_csv

with logged(snakemake.log[0]):
    summary = pd.read_csv(snakemake.input.summary)
    labels = set(meta_columns(snakemake.config, snakemake.wildcards.experiment))
    measurements = [c for c in summary.columns if c not in labels]
    group = snakemake.params.group
    print(f"grouping by {group!r}; measurements {measurements}")
    write_csv(stats_table(summary, group, measurements), snakemake.output.stats)
