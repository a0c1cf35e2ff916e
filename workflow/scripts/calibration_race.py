"""Rule calibration_race: the search's best trials and Table 2 re-run on new seeds of the search
range, level by level (leadercells.studies.calibration.racing.race); resumes from its run journal."""
from wfutil import logged, write_csv

from leadercells.studies.calibration.racing import race
from leadercells.studies.calibration.study import stage_studies
from leadercells.studies.calibration.tables import trials_table
from leadercells.studies.search.evaluate import make_pool

with logged(snakemake.log[0]):
    config = snakemake.config
    trials = trials_table(stage_studies(config))
    threads = int(snakemake.threads)
    pool = make_pool(threads) if threads > 1 else None
    try:
        races = race(config, trials, processes=threads, pool=pool)
    finally:
        if pool is not None:
            pool.shutdown(cancel_futures=True)
    write_csv(races, snakemake.output.race)
