"""Rule calibration_worker: one optuna worker, trials into the shared storage until every stage's
study holds its trials complete (leadercells.studies.calibration.study.run_worker)."""
from wfutil import atomic, logged

from leadercells.studies.calibration.study import run_worker, stage_studies

with logged(snakemake.log[0]):
    config = snakemake.config
    worker = int(snakemake.wildcards.worker)
    done = run_worker(config, worker=worker, processes=int(snakemake.threads))
    n = sum(t.state.name == "COMPLETE" for s in stage_studies(config) for t in s.get_trials(deepcopy=False))
    with atomic(snakemake.output.done) as tmp, open(tmp, "w") as f:
        f.write(f"worker {worker}: {done} trials this run; the studies hold {n} complete trials\n")
