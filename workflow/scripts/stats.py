"""Rule stats: ANOVA and Bonferroni pairwise tests of each tested measurement over the groups,
blocked by seed when the experiment uses common random numbers, with the smallest detectable
difference of every test that is not significant."""
import pandas as pd
from wfutil import logged, write_csv

from leadercells.measure.morphology import TESTED
from leadercells.measure.observables import MEASUREMENTS
from leadercells.stats import stats_table

with logged(snakemake.log[0]):
    summary = pd.read_csv(snakemake.input.summary)
    measurements = [c for c in MEASUREMENTS + TESTED if c in summary.columns]
    group, block = snakemake.params.group, snakemake.params.block
    print(f"grouping by {group!r}, blocked by {block!r}; measurements {measurements}")
    write_csv(stats_table(summary, group, measurements, block=block), snakemake.output.stats)
