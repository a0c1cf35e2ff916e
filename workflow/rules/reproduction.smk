# The claims table (docs/reproduction.md): the paper's claims 1-11, each read as worded and by the
# project's stricter tests on the default pipeline's tables. Generated, never typed. Always
# planned: a claim whose experiment is not in the config is "not testable" and says why.
CLAIM_ROLES = {"substrates": "substrates", "fmax": "fmax_sweep", "fcable": "fcable_sweep"}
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
    claims, against unmatched controls), with every tested part in evidence.csv."""
    input:
        **CLAIMS_INPUTS,
    output:
        claims=report("results/reproduction/claims.csv", caption="../report/claims.rst",
                      category="Reproduction"),
        evidence="results/reproduction/evidence.csv",
    params:
        alpha=0.05,
        blocks={role: stats_block(config, exp) for role, exp in CLAIM_ROLES.items()
                if exp in EXPERIMENTS},
        missing=CLAIMS_MISSING,
        bootstrap={k: config["analysis"].get("events", {}).get(k) for k in ("bootstrap", "seed")},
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
    """The result tables of README.md and docs/reproduction.md, generated from this run
    (leadercells.reporting; `python -m leadercells.reporting README.md docs/reproduction.md`
    copies them into the documents, tests/test_reporting.py checks them)."""
    input:
        **DOCS_TABLE_INPUTS,
    output:
        tables=report("results/reproduction/tables.md", caption="../report/claims.rst",
                      category="Reproduction"),
    log:
        "results/logs/reproduction/docs_tables.log",
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/docs_tables.py"
