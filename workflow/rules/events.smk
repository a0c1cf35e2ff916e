# Leader onsets, divisions and the fields around them (docs/events.md), over every run of the
# `substrates` experiment (full records): planned only if the config has that experiment.
from leadercells.measure.events import event_config

EVENTS_TARGETS = []
if "substrates" in EXPERIMENTS:
    try:  # a bad analysis.events block stops here, before any job, naming the key
        event_config(config["analysis"])
    except ValueError as err:
        raise WorkflowError(f"config: {err}") from None
    EVENTS_TARGETS = [
        "results/events/leader_onsets.csv",
        "results/events/divisions.csv",
        "results/events/samples.csv.gz",
        "results/events/per_run.csv",
        "results/events/order_regions.csv",
        "results/events/maps.nc",
        "results/figures/events.csv",
    ]


rule events:
    """Every leader onset and division of the substrate runs, their random and matched controls,
    every sample's numbers (samples.csv.gz), their per-run sums (per_run.csv, what the claims read
    for any subset of runs), the order parameter by region per run, the event-frame maps (mean over
    events and over each control set, per substrate and lag) and the event-minus-control table."""
    input:
        runs=lambda wc: [run.path for run in experiment_runs(config, "substrates")],
    output:
        onsets="results/events/leader_onsets.csv",
        divisions="results/events/divisions.csv",
        samples="results/events/samples.csv.gz",
        per_run="results/events/per_run.csv",
        regions="results/events/order_regions.csv",
        maps="results/events/maps.nc",
        table=report("results/figures/events.csv", caption="../report/events.rst", category="Figures"),
    params:
        # only what the analysis reads: a new measure_time or band does not rerun it
        analysis={k: config["analysis"].get(k) for k in ("piv_interval", "piv_grid", "events")},
        names=lambda wc: [run.name for run in experiment_runs(config, "substrates")],
    log:
        "results/logs/events/events.log",
    benchmark:
        "results/benchmarks/events/events.tsv"
    threads: 2
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/events.py"
