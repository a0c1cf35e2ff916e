rule summary:
    """Measure every run of an experiment at analysis.measure_time: one row per run, its labels
    (experiment, substrate, seed, run, grid keys) then every measurement."""
    input:
        runs=lambda wc: [run.path for run in experiment_runs(config, wc.experiment)],
    output:
        summary="results/{experiment}/summary.csv",
    params:
        analysis=config["analysis"],
    log:
        "results/logs/summary/{experiment}.log",
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/summary.py"


rule stats:
    """ANOVA and Bonferroni pairwise tests across the experiment's levels (repeated-measures and
    paired, blocked by seed, under common_random_numbers), with detectable differences."""
    input:
        summary="results/{experiment}/summary.csv",
    output:
        stats="results/{experiment}/stats.csv",
    params:
        group=lambda wc: group_column(config, wc.experiment),
        block=lambda wc: stats_block(config, wc.experiment),
    log:
        "results/logs/stats/{experiment}.log",
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/stats.py"


rule boxplot:
    """Box plots of the experiment's measurements across its levels."""
    input:
        summary="results/{experiment}/summary.csv",
        stats="results/{experiment}/stats.csv",
    output:
        png=report(
            "results/{experiment}/boxplot.png",
            caption="../report/boxplot.rst",
            category="Experiments",
            subcategory="{experiment}",
        ),
    params:
        group=lambda wc: group_column(config, wc.experiment),
    log:
        "results/logs/boxplot/{experiment}.log",
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/boxplot.py"


rule table1:
    """Table 1: per substrate, the seeding at 0 h (sector-neighbour distance and angle fits, disc
    diameter, cell count) of the substrates runs beside the paper's Table 1 (measure.table1)."""
    input:
        runs=lambda wc: [run.path for run in experiment_runs(config, "substrates")],
        reference=REFERENCE,
    output:
        table=report("results/figures/table1.csv", caption="../report/table1.rst", category="Figures"),
    log:
        "results/logs/analysis/table1.log",
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/table1.py"
