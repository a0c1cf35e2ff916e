# The sensitivity screen (docs/sensitivity.md, "The sensitivity screen"): Morris elementary effects of every
# 16 h observable on each substrate over the config's sensitivity.ranges. Not part of the default
# run: `snakemake --cores 2 sensitivity`. The runs are evaluated in process, a chunk of them per
# job (leadercells.studies.sensitivity.run_chunk), never written as run files.
SENSITIVITY = config.get("sensitivity") or {}
SENSITIVITY_CHUNKS = range(int(SENSITIVITY.get("chunks", 1)))


rule sensitivity_design:
    """The Morris design (SALib): one row per point, its trajectory and coordinates."""
    output:
        design="results/sensitivity/design.csv",
    params:
        block=SENSITIVITY,
    log:
        "results/logs/sensitivity/design.log",
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/sensitivity_design.py"


rule sensitivity_chunk:
    """Every chunks-th run of the screen from run {chunk}: simulated and measured in process."""
    input:
        design="results/sensitivity/design.csv",
    output:
        runs="results/sensitivity/chunks/chunk{chunk}.csv",
    params:
        block=SENSITIVITY,
        model=config.get("model"),
        substrates=config["substrates"],
        analysis=config["analysis"],
    log:
        "results/logs/sensitivity/chunk{chunk}.log",
    benchmark:
        "results/benchmarks/sensitivity/chunk{chunk}.tsv"
    threads: 1
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/sensitivity_chunk.py"


rule sensitivity_indices:
    """mu_star, sigma and a bootstrap interval per parameter, observable and substrate."""
    input:
        design="results/sensitivity/design.csv",
        chunks=expand("results/sensitivity/chunks/chunk{chunk}.csv", chunk=SENSITIVITY_CHUNKS),
    output:
        indices="results/sensitivity/indices.csv",
        runs="results/sensitivity/runs.csv",
    log:
        "results/logs/sensitivity/indices.log",
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/sensitivity_indices.py"


rule sensitivity_figure:
    """Heat map of mu_star (in units of each observable's sd over the screen)."""
    input:
        indices="results/sensitivity/indices.csv",
        runs="results/sensitivity/runs.csv",
    output:
        png=report("results/figures/sensitivity.png", caption="../report/sensitivity.rst",
                   category="Sensitivity and calibration"),
        pdf="results/figures/sensitivity.pdf",
    log:
        "results/logs/sensitivity/figure.log",
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/sensitivity_figure.py"


rule sensitivity:
    """Named target: the whole screen."""
    input:
        "results/sensitivity/indices.csv",
        "results/figures/sensitivity.png",
