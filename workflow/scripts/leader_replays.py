"""Rule leader_replays: K replicas from frames of every run, p_hat per border cell
(leadercells.studies.leaders.replays)."""
from wfutil import logged, write_csv

from leadercells.studies.leaders.replays import replay_files

with logged(snakemake.log[0]):
    cfg = dict(snakemake.params.replays)
    table, info = replay_files(list(snakemake.input.runs), list(snakemake.params.names), cfg,
                               processes=snakemake.threads)
    print(f"{len(table)} cell rows, {info['replicas']} replicas in {info['wall_s']:.1f} s of the "
          f"workers: {info['replicas_per_s']:.2f} replicas/s per worker", flush=True)
    write_csv(table, snakemake.output.replays)
