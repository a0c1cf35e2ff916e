# The claims table (docs/claims.md): the paper's claims 1-11, each read as worded and by the
# project's stricter tests on the default pipeline's tables. Generated, never typed. Always
# planned: a claim whose experiment is not in the config is "not testable" and says why.
from leadercells.claims.inputs import claims_alpha, claims_bootstrap
from leadercells.studies.robustness.analysis import last_robustness
from leadercells.studies.robustness.study import CLAIM_EXPERIMENTS as CLAIM_ROLES

# The last robustness run's shares (results/reproduction/robustness.csv, `snakemake --cores 2
# robustness`), read when the workflow is planned: a parameter of the claims and docs_tables rules,
# not an input, so the default run never plans the robustness study, and a new robustness table
# reruns them (the params trigger).
LAST_ROBUSTNESS = last_robustness("results/reproduction/robustness.csv")
CLAIMS_INPUTS = {
    role: f"results/{exp}/summary.csv" for role, exp in CLAIM_ROLES.items() if exp in EXPERIMENTS
}
if "substrates" in EXPERIMENTS:
    CLAIMS_INPUTS.update(
        table1="results/figures/table1.csv",
        onsets="results/events/leader_onsets.csv",
        per_run="results/events/per_run.csv",
        regions="results/events/order_regions.csv",
    )
CLAIMS_MISSING = {
    role: f"the config has no {exp} experiment"
    for role, exp in CLAIM_ROLES.items()
    if exp not in EXPERIMENTS
}
CLAIMS_TARGETS = ["results/reproduction/claims.csv", "results/reproduction/evidence.csv"]


rule claims:
    """Claims 1-11 of the paper against our runs: each as worded and strict (and, for the event
    claims, against unmatched controls), with every tested part in evidence.csv, and how often six
    seeds of the last robustness run give each verdict."""
    input:
        **CLAIMS_INPUTS,
    output:
        claims=report("results/reproduction/claims.csv", caption="../report/claims.rst",
                      category="Reproduction"),
        evidence="results/reproduction/evidence.csv",
    params:
        alpha=claims_alpha(config),
        blocks={role: stats_block(config, exp) for role, exp in CLAIM_ROLES.items()
                if exp in EXPERIMENTS},
        missing=CLAIMS_MISSING,
        bootstrap=claims_bootstrap(config),
        robustness=LAST_ROBUSTNESS,
    log:
        "results/logs/reproduction/claims.log",
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/claims.py"


DOCS_TABLE_INPUTS = {"claims": "results/reproduction/claims.csv"}
if "substrates" in EXPERIMENTS:
    DOCS_TABLE_INPUTS.update(summary="results/substrates/summary.csv",
                             events="results/figures/events.csv")
CLAIMS_TARGETS.append("results/reproduction/tables.md")


rule docs_tables:
    """The result tables of README.md and the docs pages, generated from this run
    (leadercells.reporting; ``python -m leadercells.reporting README.md docs/*.md``
    copies them into the documents, tests/reporting/test_reporting.py checks them)."""
    input:
        **DOCS_TABLE_INPUTS,
    output:
        tables=report("results/reproduction/tables.md", caption="../report/claims.rst",
                      category="Reproduction"),
    params:
        robustness=LAST_ROBUSTNESS,  # its tables, when a robustness run has written robustness.csv
    log:
        "results/logs/reproduction/docs_tables.log",
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/docs_tables.py"
