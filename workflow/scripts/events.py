"""Rule events: leader onsets, divisions and their maps over the substrate runs (docs/events.md)."""
from wfutil import logged, write_csv

from leadercells.core.io import write_dataset
from leadercells.measure.events import analyse_files, event_config

with logged(snakemake.log[0]):
    cfg = event_config(snakemake.params.analysis)
    out = analyse_files(list(snakemake.input.runs), list(snakemake.params.names), cfg,
                        processes=snakemake.threads)
    print(f"{len(out['leader_onsets'])} onsets, {len(out['divisions'])} divisions", flush=True)
    write_csv(out["leader_onsets"], snakemake.output.onsets)
    write_csv(out["divisions"], snakemake.output.divisions)
    write_csv(out["samples"], snakemake.output.samples)  # gzip from the suffix
    write_csv(out["per_run"], snakemake.output.per_run)
    write_csv(out["regions"], snakemake.output.regions)
    write_csv(out["events"], snakemake.output.table)
    write_dataset(out["maps"], snakemake.output.maps)
