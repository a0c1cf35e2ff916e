"""Rule leader_ceiling: p_hat against the original outcome beside the study's models on the same
rows (leadercells.studies.leaders.ceiling)."""
import pandas as pd
from wfutil import logged, write_csv

from leadercells.core.io import read_dataset
from leadercells.studies.leaders.ceiling import ceiling_table, eta_model_scores, model_scores_at
from leadercells.studies.leaders.replays import eta_columns

with logged(snakemake.log[0]):
    s = dict(snakemake.params.settings)
    replays = pd.read_csv(snakemake.input.replays)
    features = pd.read_csv(snakemake.input.features)
    # the noise at each replayed frame, from the runs' checkpoints (what no feature sees)
    paths = dict(zip(snakemake.params.names, snakemake.input.runs))
    replays = pd.concat([eta_columns(read_dataset(paths[run]), rows)
                         for run, rows in replays.groupby("run", sort=False)], ignore_index=True)
    models, folds = model_scores_at(features, replays, s["horizons_min"],
                                    tuple(s["replays"]["models"]), s["folds"], s["boosting"],
                                    s["seed"])
    eta = eta_model_scores(features, replays, s["horizons_min"], folds, s["seed"])
    models = models.merge(eta, on=["run", "cell", "frame", "horizon_min"], validate="one_to_one")
    table = ceiling_table(replays, s["horizons_min"], s["bootstrap"], s["confidence"], s["seed"],
                          models, folds)
    print(table.to_string(), flush=True)
    write_csv(table, snakemake.output.ceiling)
