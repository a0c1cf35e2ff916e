"""Rule claims: the paper's claims 1-11 decided on the default pipeline's tables."""
import pandas as pd

from leadercells.measure.claims import claims_table
from wfutil import logged, write_csv

with logged(snakemake.log[0]):
    t = {k: pd.read_csv(v) for k, v in snakemake.input.items()}
    table = claims_table(t["substrates"], t["fmax"], t["fcable"], table1=t["table1"],
                         events=t["events"], onsets=t["onsets"], alpha=float(snakemake.params.alpha))
    print(table[["claim", "verdict", "p", "detail"]].to_string(), flush=True)
    write_csv(table, snakemake.output.claims)
