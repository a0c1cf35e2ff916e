"""Rule leader_study: every model scored on held-out runs (leadercells.studies.leaders.study.run_study)."""
import pandas as pd

from leadercells.studies.leaders.study import run_study
from wfutil import atomic, logged

with logged(snakemake.log[0]):
    table = pd.read_csv(snakemake.input.features)
    out = run_study(table, dict(snakemake.params.settings), processes=snakemake.threads)
    names = ("scores", "added", "coefficients", "reliability")
    with atomic(*[snakemake.output[n] for n in names]) as temps:  # the four tables or none
        for name, tmp in zip(names, temps):
            out[name].to_csv(tmp, index=False)
    best = out["scores"][~out["scores"]["model"].str.startswith("single:")]
    print(best.to_string(), flush=True)
