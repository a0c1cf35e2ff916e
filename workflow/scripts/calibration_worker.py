"""Rule calibration_worker: one optuna worker, trials into the shared storage until the study
holds calibration.trials complete trials (leadercells.search.calibration.run_worker)."""
from leadercells.search.calibration import open_study, run_worker
from wfutil import atomic, logged

with logged(snakemake.log[0]):
    config = snakemake.config
    worker = int(snakemake.wildcards.worker)
    done = run_worker(config, worker=worker, processes=int(snakemake.threads))
    n = sum(t.state.name == "COMPLETE" for t in open_study(config).get_trials(deepcopy=False))
    with atomic(snakemake.output.done) as tmp, open(tmp, "w") as f:
        f.write(f"worker {worker}: {done} trials this run; the study holds {n} complete trials\n")
