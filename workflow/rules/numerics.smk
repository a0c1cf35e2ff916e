# The numerics study (docs/numerics.md), declared by the config's `numerics:` block and planned by
# leadercells.studies.numerics.study_plan: pathwise groups (one job per substrate x seed: every scheme x dt
# of the ladder and every shortcut variant on one shared noise path), statistical jobs (one per
# setting x group of seeds), the step-cost benchmark, then the tables and the two figures.
import re

from leadercells.studies.numerics import job_fingerprint, study_plan
from leadercells.studies.numerics.timestep import timestep_fingerprint, timestep_plan

NUMERICS = "numerics" in config
NUMERICS_PLAN = study_plan(config) if NUMERICS else None
NUMERICS_PATHWISE = (
    [f"results/numerics/pathwise/{s}_seed{seed}" for s, seed in NUMERICS_PLAN.pathwise_groups()]
    if NUMERICS
    else []
)
NUMERICS_STATISTICAL = (
    [f"results/numerics/statistical/{job.name}" for job in NUMERICS_PLAN.stat_jobs]
    if NUMERICS
    else []
)
NUMERICS_TARGETS = (
    [
        "results/numerics/table.csv",
        "results/numerics/step_cost.txt",
        "results/figures/speed_accuracy.png",
        "results/figures/speed_accuracy.pdf",
        "results/figures/stability.png",
        "results/figures/stability.pdf",
    ]
    if NUMERICS
    else []
)


wildcard_constraints:
    nsub="|".join(re.escape(s) for s in config["substrates"]),
    nseed=r"\d+",
    njob=r"[A-Za-z0-9_.+-]+",


rule numerics_pathwise:
    """One pathwise group: every scheme x dt and shortcut variant on substrate {nsub}, seed
    {nseed}, over the window, from one seeding and one noise path (division off)."""
    output:
        rows="results/numerics/pathwise/{nsub}_seed{nseed}.csv",
        traces="results/numerics/pathwise/{nsub}_seed{nseed}.traces.json",
    params:
        spec=lambda wc: job_fingerprint(config, NUMERICS_PLAN, f"pathwise:{wc.nsub}:{wc.nseed}"),
    log:
        "results/logs/numerics/pathwise/{nsub}_seed{nseed}.log",
    benchmark:
        "results/benchmarks/numerics/pathwise/{nsub}_seed{nseed}.tsv"
    threads: 1
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/numerics_pathwise.py"


rule numerics_statistical:
    """One statistical job: the seeds of one setting for numerics.statistical.hours h, measured."""
    output:
        rows="results/numerics/statistical/{njob}.csv",
        traces="results/numerics/statistical/{njob}.traces.json",
    params:
        spec=lambda wc: job_fingerprint(config, NUMERICS_PLAN, f"statistical:{wc.njob}"),
    log:
        "results/logs/numerics/statistical/{njob}.log",
    benchmark:
        "results/benchmarks/numerics/statistical/{njob}.tsv"
    threads: 1
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/numerics_statistical.py"


rule numerics_step_cost:
    """numerics.cost (as benchmarks/step_cost.py): median ms per step by part for the configured sizes."""
    output:
        txt="results/numerics/step_cost.txt",
    params:
        options=lambda wc: config["numerics"].get("step_cost", {}),
    log:
        "results/logs/numerics/step_cost.log",
    benchmark:
        "results/benchmarks/numerics/step_cost.tsv"
    threads: 1
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/numerics_step_cost.py"


rule numerics_table:
    """Every run's row (table.csv), per setting (settings.csv), observed orders, stability."""
    input:
        pathwise=[f"{p}.csv" for p in NUMERICS_PATHWISE],
        statistical=[f"{p}.csv" for p in NUMERICS_STATISTICAL],
        traces=[f"{p}.traces.json" for p in NUMERICS_PATHWISE + NUMERICS_STATISTICAL],
    output:
        table=report("results/numerics/table.csv", caption="../report/numerics_table.rst",
                     category="Numerics"),
        settings="results/numerics/settings.csv",
        orders="results/numerics/orders.csv",
        stability="results/numerics/stability.csv",
        traces="results/numerics/traces.json",
    log:
        "results/logs/numerics/table.log",
    benchmark:
        "results/benchmarks/numerics/table.tsv"
    threads: 1
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/numerics_table.py"


rule numerics_speed_accuracy:
    """Cost against error of every scheme, dt and shortcut; error against dt per scheme."""
    input:
        settings="results/numerics/settings.csv",
        orders="results/numerics/orders.csv",
        table="results/numerics/table.csv",
    output:
        png=report("results/figures/speed_accuracy.png",
                   caption="../report/speed_accuracy.rst", category="Numerics"),
        pdf="results/figures/speed_accuracy.pdf",
    params:
        figure="speed_accuracy",
        # the resolution band of the ensemble, at the study's own level
        kwargs={"significance": config.get("numerics", {}).get("statistical", {}).get("significance", 0.05)},
    log:
        "results/logs/numerics/speed_accuracy.log",
    threads: 1
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/numerics_figure.py"


rule numerics_stability:
    """Largest stable dt against the analytic bound; the largest speed before each failure."""
    input:
        settings="results/numerics/settings.csv",
        orders="results/numerics/orders.csv",
        table="results/numerics/table.csv",
        stability="results/numerics/stability.csv",
        traces="results/numerics/traces.json",
    output:
        png=report("results/figures/stability.png", caption="../report/stability.rst",
                   category="Numerics"),
        pdf="results/figures/stability.pdf",
    params:
        figure="stability",
        kwargs={},
    log:
        "results/logs/numerics/stability.log",
    threads: 1
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/numerics_figure.py"


# The time-step check (leadercells.studies.numerics.timestep, docs/numerics.md "Each scene run no finer than its statistics need: the time-step check"):
# not part of the default run: snakemake --cores 2 timestep.
TIMESTEP = timestep_plan(config) if NUMERICS else None
TIMESTEP_JOBS = (
    [f"results/numerics/timestep/{s}_{sub}_{c}.csv" for s, sub, c in TIMESTEP.jobs()]
    if TIMESTEP
    else []
)


rule timestep_runs:
    """One job of the time-step check: seeds of chunk {tchunk} of setting {tset} on {nsub}."""
    output:
        rows="results/numerics/timestep/{tset}_{nsub}_{tchunk}.csv",
    params:
        spec=lambda wc: timestep_fingerprint(config, wc.nsub),
    wildcard_constraints:
        tset=r"[A-Za-z0-9.+-]+",
        tchunk=r"\d+",
    log:
        "results/logs/numerics/timestep/{tset}_{nsub}_{tchunk}.log",
    benchmark:
        "results/benchmarks/numerics/timestep/{tset}_{nsub}_{tchunk}.tsv"
    threads: 1
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/timestep_runs.py"


rule timestep_check:
    """The time-step check's verdict per candidate: every observable against the reference."""
    input:
        rows=TIMESTEP_JOBS,
    output:
        runs="results/numerics/timestep_runs.csv",
        verdicts=report("results/numerics/timestep.csv", caption="../report/timestep.rst",
                        category="Numerics"),
        png=report("results/figures/timestep.png", caption="../report/timestep.rst",
                   category="Numerics"),
    log:
        "results/logs/numerics/timestep_check.log",
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/timestep_check.py"


rule timestep:
    """Named target: the time-step check."""
    input:
        "results/numerics/timestep.csv",
        "results/figures/timestep.png",


rule numerics:
    """Named target: the numerics study (speed against accuracy, stability, the step cost). Not
    part of the default run: snakemake --cores 2 numerics."""
    input:
        NUMERICS_TARGETS,
