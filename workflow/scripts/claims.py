"""Rule claims: the paper's claims 1-11 decided on the default pipeline's tables."""
import pandas as pd

from leadercells.measure.claims import claims_table
from leadercells.seeds import check_held_out
from wfutil import logged, write_csv

with logged(snakemake.log[0]):
    t = {k: pd.read_csv(v) for k, v in snakemake.input.items()}
    # the verdicts only on held-out seeds: none of the search range (leadercells.seeds)
    for k in ("substrates", "fmax", "fcable"):
        check_held_out(snakemake.config, t[k]["seed"], f"claims ({snakemake.input[k]})")
    table = claims_table(t["substrates"], t["fmax"], t["fcable"], table1=t["table1"],
                         events=t["events"], onsets=t["onsets"], alpha=float(snakemake.params.alpha))
    print(table[["claim", "verdict", "p", "detail"]].to_string(), flush=True)
    write_csv(table, snakemake.output.claims)
