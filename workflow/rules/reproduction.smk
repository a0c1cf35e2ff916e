# The claims table (docs/reproduction.md): the paper's claims 1-11, each decided by its stated test
# on the default pipeline's tables. Generated, never typed.
CLAIMS_INPUTS = {
    "substrates": "results/substrates/summary.csv",
    "fmax": "results/fmax_sweep/summary.csv",
    "fcable": "results/fcable_sweep/summary.csv",
    "table1": "results/figures/table1.csv",
    "events": "results/figures/events.csv",
    "onsets": "results/events/leader_onsets.csv",
}
CLAIMS_TARGETS = (
    ["results/reproduction/claims.csv"]
    if all(e in EXPERIMENTS for e in ("substrates", "fmax_sweep", "fcable_sweep"))
    else []
)


rule claims:
    """Claims 1-11 of the paper against our runs: paper, ours (mean, sd, n), test, p, verdict."""
    input:
        **CLAIMS_INPUTS,
    output:
        claims=report("results/reproduction/claims.csv", caption="../report/claims.rst",
                      category="Reproduction"),
    params:
        alpha=0.05,
    log:
        "results/logs/reproduction/claims.log",
    conda:
        "../envs/leadercells.yaml"
    script:
        "../scripts/claims.py"
