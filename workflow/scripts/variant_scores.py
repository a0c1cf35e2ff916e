"""Rule variant_scores: claims 1-6 and 11 and the sanity checks, one row per choice."""
import pandas as pd
from wfutil import logged, write_csv

from leadercells.claims.variant_scores import variant_scores
from leadercells.planning.experiments import stats_block
from leadercells.studies.variants import scene_names, variant_experiment, variant_names

with logged(snakemake.log[0]):
    config = snakemake.config
    limits = dict(snakemake.params.limits)
    tables = {path: pd.read_csv(path) for path in snakemake.input.summaries}
    summaries = {c: {s: tables[f"results/{variant_experiment(c, s)}/summary.csv"]
                     for s in scene_names(config)} for c in variant_names(config)}
    table1 = pd.read_csv(snakemake.input.table1)
    # the scenes' statistics blocked as their stats.csv are (the first choice stands for all)
    first = variant_names(config)[0]
    blocks = {s: stats_block(config, variant_experiment(first, s)) for s in scene_names(config)}
    scores = variant_scores(summaries, config["variants"]["choices"], table1,
                            {k: v for k, v in limits.items() if k != "alpha"},
                            alpha=float(limits.get("alpha", 0.05)), blocks=blocks)
    print(scores.to_string(), flush=True)
    write_csv(scores, snakemake.output.scores)
