"""Rule numerics_pathwise: every pathwise setting on one (substrate, seed); rows and failure traces."""
import json

from wfutil import atomic, logged, write_csv

from leadercells.studies.numerics.runners import run_pathwise_group

with logged(snakemake.log[0]):
    wc = snakemake.wildcards
    rows, traces = run_pathwise_group(snakemake.config, wc.nsub, int(wc.nseed),
                                      log=lambda msg: print(msg, flush=True))
    write_csv(rows, snakemake.output.rows)
    with atomic(snakemake.output.traces) as tmp, open(tmp, "w") as fh:
        json.dump(traces, fh)
