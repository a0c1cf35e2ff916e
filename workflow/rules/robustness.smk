# The robustness study (docs/robustness.md; leadercells.studies.robustness.study): the experiments the claims
# read, copied from the experiments: blocks as robustness/<experiment> (their simulate and summary
# jobs are the experiments' own rules), on the held-out seeds of seed_ranges.verdict.robustness;
# the events of its substrate runs by the events rule's own script; every claim on all its seeds
# and on every six-seed set. Not part of the default run: `snakemake --cores 2 robustness`.
from leadercells.measure.events import event_config
from leadercells.claims.inputs import claims_alpha, claims_bootstrap
from leadercells.studies.robustness.study import robustness_settings, robustness_studies, study_notes

ROBUSTNESS = robustness_settings(config)
# robustness (Table 2's values) and robustness_<overlay> (robustness.overlays): the same rules,
# {study} the folder under results/ (robustness_roles, robustness_inputs: common.smk)
ROBUSTNESS_STUDIES = robustness_studies(config)
ROBUSTNESS_ROLES = robustness_roles("robustness")
if ROBUSTNESS:
    # the held-out ledger (leadercells.planning.ledger), before any job: no look at seeds that gave
    # their final look; a final look (robustness.final) only at seeds no look has seen
    from leadercells.planning.ledger import check_closed, check_final
    from leadercells.planning.seeds import study_seeds

    try:
        (check_final if ROBUSTNESS.get("final") else check_closed)(
            "robustness", list(study_seeds(config, "robustness")))
    except leadercells.ConfigError as err:
        raise WorkflowError(f"config: {err}") from None


if ROBUSTNESS_STUDIES:

    wildcard_constraints:
        study="|".join(re.escape(s) for s in ROBUSTNESS_STUDIES),


if ROBUSTNESS and "substrates" in ROBUSTNESS_ROLES:

    use rule events as robustness_events with:
        input:
            runs=lambda wc: [run.path for run in robustness_substrate_runs(wc)],
        output:
            **ROBUSTNESS_EVENTS,
        params:
            analysis={k: config["analysis"].get(k) for k in ("piv_interval", "piv_grid", "events")},
            names=lambda wc: [run.name for run in robustness_substrate_runs(wc)],
        log:
            "results/logs/{study}/events.log",
        benchmark:
            "results/benchmarks/{study}/events.tsv"

    rule robustness_seeding:
        """Per run of the study's substrates, its seeding at 0 h as Table 1 sums it
        (measure.seeding_stats.seeding_runs): Table 1 of any set of its seeds, for claim 11."""
        input:
            runs=lambda wc: [run.path for run in robustness_substrate_runs(wc)],
        output:
            seeding="results/{study}/seeding.csv",
        log:
            "results/logs/{study}/seeding.log",
        conda:
            "../envs/leadercells.yaml"
        script:
            "../scripts/robustness_seeding.py"


if ROBUSTNESS and ROBUSTNESS_ROLES:

    rule robustness_claims:
        """Every claim on all the study's seeds, and on every set of set_size of them (disjoint and
        resampled): how often a set gives each verdict, whether each verdict is settled and the
        seeds per condition that would settle it (studies.robustness.analysis.run_study)."""
        input:
            unpack(robustness_inputs),
        output:
            table=report("results/reproduction/{study}.csv", caption="../report/robustness.rst",
                         category="Reproduction"),
            sets="results/{study}/sets.csv",
            claims="results/{study}/claims.csv",
            evidence="results/{study}/evidence.csv",
            settling="results/{study}/settling.csv",
        params:
            alpha=claims_alpha(config),
            study=ROBUSTNESS,
            blocks=lambda wc: {role: stats_block(config, exp)
                               for role, exp in robustness_roles(wc.study).items()},
            missing={role: f"the config has no {exp} experiment"
                     for role, exp in CLAIM_EXPERIMENTS.items() if role not in ROBUSTNESS_ROLES},
            bootstrap=claims_bootstrap(config),
            notes=study_notes(config),
        threads: ROBUSTNESS["processes"]
        log:
            "results/logs/{study}/claims.log",
        benchmark:
            "results/benchmarks/{study}/claims.tsv"
        conda:
            "../envs/leadercells.yaml"
        script:
            "../scripts/robustness.py"

    rule robustness:
        """Named target: the robustness study (results/reproduction/robustness.csv)."""
        input:
            "results/reproduction/robustness.csv",

    for _study in ROBUSTNESS_STUDIES[1:]:

        rule:
            name:
                _study
            input:
                f"results/reproduction/{_study}.csv",
