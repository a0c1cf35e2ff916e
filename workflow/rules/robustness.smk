# The robustness study (docs/reproduction.md; leadercells.robustness): the experiments the claims
# read, copied from the experiments: blocks as robustness/<experiment> (their simulate and summary
# jobs are the experiments' own rules), on the held-out seeds of seed_ranges.verdict.robustness;
# the events of its substrate runs by the events rule's own script; every claim on all its seeds
# and on every six-seed set. Not part of the default run: `snakemake --cores 2 robustness`.
from leadercells.measure.events import event_config
from leadercells.robustness import (
    CLAIM_EXPERIMENTS,
    robustness_experiment,
    robustness_settings,
    study_notes,
)

ROBUSTNESS = robustness_settings(config)
ROBUSTNESS_SUBSTRATES = robustness_experiment(CLAIM_EXPERIMENTS["substrates"])
# role -> robustness experiment, for the claims' experiments the config has
ROBUSTNESS_ROLES = {
    role: robustness_experiment(exp)
    for role, exp in CLAIM_EXPERIMENTS.items()
    if robustness_experiment(exp) in ALL_EXPERIMENTS
}
ROBUSTNESS_EVENTS = {
    "onsets": "results/robustness/events/leader_onsets.csv",
    "divisions": "results/robustness/events/divisions.csv",
    "samples": "results/robustness/events/samples.csv.gz",
    "per_run": "results/robustness/events/per_run.csv",
    "regions": "results/robustness/events/order_regions.csv",
    "maps": "results/robustness/events/maps.nc",
    "table": "results/robustness/events/events.csv",
}
ROBUSTNESS_INPUTS = {role: f"results/{exp}/summary.csv" for role, exp in ROBUSTNESS_ROLES.items()}
if "substrates" in ROBUSTNESS_ROLES:
    ROBUSTNESS_INPUTS.update(
        onsets=ROBUSTNESS_EVENTS["onsets"],
        per_run=ROBUSTNESS_EVENTS["per_run"],
        regions=ROBUSTNESS_EVENTS["regions"],
        seeding="results/robustness/seeding.csv",
        reference=REFERENCE,
    )

if ROBUSTNESS and "substrates" in ROBUSTNESS_ROLES:

    use rule events as robustness_events with:
        input:
            runs=lambda wc: [run.path for run in experiment_runs(config, ROBUSTNESS_SUBSTRATES)],
        output:
            **ROBUSTNESS_EVENTS,
        params:
            analysis={k: config["analysis"].get(k) for k in ("piv_interval", "piv_grid", "events")},
            names=lambda wc: [run.name for run in experiment_runs(config, ROBUSTNESS_SUBSTRATES)],
        log:
            "results/logs/robustness/events.log",
        benchmark:
            "results/benchmarks/robustness/events.tsv"

    rule robustness_seeding:
        """Per run of the study's substrates, its seeding at 0 h as Table 1 sums it
        (measure.seeding_stats.seeding_runs): Table 1 of any set of its seeds, for claim 11."""
        input:
            runs=lambda wc: [run.path for run in experiment_runs(config, ROBUSTNESS_SUBSTRATES)],
        output:
            seeding="results/robustness/seeding.csv",
        log:
            "results/logs/robustness/seeding.log",
        conda:
            "../envs/leadercells.yaml"
        script:
            "../scripts/robustness_seeding.py"


if ROBUSTNESS and ROBUSTNESS_ROLES:

    rule robustness_claims:
        """Every claim on all the study's seeds, and on every set of set_size of them (disjoint and
        resampled): how often a set gives each verdict, whether each verdict is settled and the
        seeds per condition that would settle it (measure.robustness.run_study)."""
        input:
            **ROBUSTNESS_INPUTS,
        output:
            table=report("results/reproduction/robustness.csv", caption="../report/robustness.rst",
                         category="Reproduction"),
            sets="results/robustness/sets.csv",
            claims="results/robustness/claims.csv",
            evidence="results/robustness/evidence.csv",
            settling="results/robustness/settling.csv",
        params:
            alpha=0.05,
            study=ROBUSTNESS,
            blocks={role: stats_block(config, exp) for role, exp in ROBUSTNESS_ROLES.items()},
            missing={role: f"the config has no {exp} experiment"
                     for role, exp in CLAIM_EXPERIMENTS.items() if role not in ROBUSTNESS_ROLES},
            bootstrap={k: config["analysis"].get("events", {}).get(k) for k in ("bootstrap", "seed")},
            notes=study_notes(config),
        threads: ROBUSTNESS["processes"]
        log:
            "results/logs/robustness/claims.log",
        benchmark:
            "results/benchmarks/robustness/claims.tsv"
        conda:
            "../envs/leadercells.yaml"
        script:
            "../scripts/robustness.py"

    rule robustness:
        """Named target: the robustness study (results/reproduction/robustness.csv)."""
        input:
            "results/reproduction/robustness.csv",
