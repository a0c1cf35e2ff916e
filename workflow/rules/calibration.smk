# The calibration (docs/calibration.md, "The calibration"): an optuna study over the parameters the
# paper says it tuned. Not part of the default run: `snakemake --cores 2 calibrate`. Each worker
# job runs trials into the shared storage (calibration.storage, not a Snakemake output: it outlives
# a killed job, and a rerun resumes it) until the study holds calibration.trials complete trials;
# each trial's runs are evaluated in process on the worker's threads.
CALIBRATION = config.get("calibration") or {}
CALIBRATION_WORKERS = range(int(CALIBRATION.get("workers", 1)))
CALIBRATION_SUBSTRATES = calibration_substrates(config) if CALIBRATION else []


rule calibration_worker:
    """Optuna worker {worker}: trials into the study until it holds calibration.trials."""
    output:
        done="results/calibration/workers/worker{worker}.txt",
    params:
        # what decides the trials (a change the storage refuses), and the target count
        fingerprint=lambda wc: calibration_fingerprint(config),
        trials=CALIBRATION.get("trials"),
    log:
        "results/logs/calibration/worker{worker}.log",
    benchmark:
        "results/benchmarks/calibration/worker{worker}.tsv"
    threads: int(CALIBRATION.get("threads", 1))
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/calibration_worker.py"


rule calibration_race:
    """The search's best trials and Table 2 re-run on new seeds, level by level (calibration.race);
    resumes from its run journal (results/calibration/race.jsonl)."""
    input:
        workers=expand("results/calibration/workers/worker{worker}.txt", worker=CALIBRATION_WORKERS),
    output:
        race="results/calibration/race.csv",
    params:
        fingerprint=lambda wc: calibration_fingerprint(config),
        race=CALIBRATION.get("race"),
    log:
        "results/logs/calibration/race.log",
    benchmark:
        "results/benchmarks/calibration/race.tsv"
    threads: int(CALIBRATION.get("threads", 1))
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/calibration_race.py"


rule calibration_tables:
    """trials.csv (every trial, with the race's re-runs), best.yaml (the best trial as a config
    overlay: the race's winner where a race ran), calibrated.yaml (best.yaml under a generated
    header: what config/calibrated.yaml ships), moves.csv."""
    input:
        unpack(lambda wc: {"race": "results/calibration/race.csv"} if CALIBRATION.get("race") else {}),
        workers=expand("results/calibration/workers/worker{worker}.txt", worker=CALIBRATION_WORKERS),
    output:
        trials="results/calibration/trials.csv",
        best="results/calibration/best.yaml",
        shipped="results/calibration/calibrated.yaml",
        moves="results/calibration/moves.csv",
        conflicts="results/calibration/conflicts.csv",
        curse="results/calibration/curse.csv",
        means="results/calibration/race_means.csv",
    log:
        "results/logs/calibration/tables.log",
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/calibration_tables.py"


rule calibration_figure:
    """Loss history, the front of claims loss against distance, each parameter's move."""
    input:
        unpack(lambda wc: {"race": "results/calibration/race.csv"} if CALIBRATION.get("race") else {}),
        trials="results/calibration/trials.csv",
        moves="results/calibration/moves.csv",
        curse="results/calibration/curse.csv",
    output:
        png=report("results/figures/calibration.png", caption="../report/calibration.rst",
                   category="Sensitivity and calibration"),
        pdf="results/figures/calibration.pdf",
    log:
        "results/logs/calibration/figure.log",
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/calibration_figure.py"


rule calibration_frames:
    """16 h frames of Table 2 against the calibrated set on every substrate (the calibration's
    first seed and set:)."""
    input:
        best="results/calibration/best.yaml",
    output:
        runs=expand("results/calibration/frames/{which}_{substrate}.nc",
                    which=["table2", "calibrated"], substrate=CALIBRATION_SUBSTRATES),
        png=report("results/figures/calibration_frames.png", caption="../report/calibration.rst",
                   category="Sensitivity and calibration"),
        pdf="results/figures/calibration_frames.pdf",
    log:
        "results/logs/calibration/frames.log",
    benchmark:
        "results/benchmarks/calibration/frames.tsv"
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/calibration_frames.py"


rule calibrate:
    """Named target: the whole calibration."""
    input:
        "results/calibration/trials.csv",
        "results/calibration/best.yaml",
        "results/calibration/calibrated.yaml",
        "results/figures/calibration.png",
        "results/figures/calibration_frames.png",
