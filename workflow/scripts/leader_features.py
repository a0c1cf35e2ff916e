"""Rule leader_features: the precursors of every border cell at every frame (studies.leaders.precursors)."""
from wfutil import logged, write_csv

from leadercells.studies.leaders.precursors import precursors_files

with logged(snakemake.log[0]):
    table = precursors_files(list(snakemake.input.runs), list(snakemake.params.names),
                             dict(snakemake.params.precursors), processes=snakemake.threads)
    print(f"{len(table)} samples of {table['run'].nunique()} runs", flush=True)
    write_csv(table, snakemake.output.features)  # gzip from the suffix
