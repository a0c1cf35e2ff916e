"""Rule claims: the paper's claims 1-11 on the default pipeline's tables (claims.verdicts.evaluate)."""
import pandas as pd
from wfutil import logged, write_csv

from leadercells.claims.inputs import claim_inputs
from leadercells.claims.verdicts import evaluate
from leadercells.planning.seeds import check_held_out
from leadercells.studies.robustness.analysis import six_seed_columns

with logged(snakemake.log[0]):
    t = {k: pd.read_csv(v) for k, v in snakemake.input.items()}
    # the verdicts only on held-out seeds: none of the search range (leadercells.planning.seeds)
    for k in ("substrates", "fmax", "fcable"):
        if k in t:
            check_held_out(snakemake.config, t[k]["seed"], f"claims ({snakemake.input[k]})")
    p = snakemake.params
    inputs = claim_inputs(t, p.alpha, p.blocks, p.missing, p.bootstrap)
    out = evaluate(inputs)
    print(out.table[["claim", "verdict", "verdict_strict", "verdict_unmatched", "p", "note"]]
          .to_string(), flush=True)
    # how often six seeds give each verdict, from the last robustness run (if any)
    last = snakemake.params.robustness
    table = six_seed_columns(out.table, pd.DataFrame(last) if last else None)
    write_csv(table, snakemake.output.claims)
    write_csv(out.evidence, snakemake.output.evidence)
