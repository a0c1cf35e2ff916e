rule simulate:
    """One simulation: the run of experiment {experiment} named {name} -> its netCDF run file."""
    output:
        run="results/{experiment}/runs/{name}.nc",
    params:
        # What decides the file: a config change reruns exactly the runs it touches.
        spec=lambda wc: run_fingerprint(find_run(config, wc.experiment, wc.name), config),
    log:
        "results/logs/simulate/{experiment}/{name}.log",
    benchmark:
        "results/benchmarks/simulate/{experiment}/{name}.tsv"
    threads: 1
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/simulate.py"
