"""Rule variant_frames: 16 h frames of the best choices (by scores.csv) beside the default."""
import pandas as pd
from wfutil import logged

from leadercells.figures.variants import frames
from leadercells.planning.experiments import experiment_runs
from leadercells.studies.variants import variant_experiment

with logged(snakemake.log[0]):
    config = snakemake.config
    scores = pd.read_csv(snakemake.input.scores)
    best = [v for v in scores["variant"] if v != "default"][: int(snakemake.params.best)]
    seed = int(snakemake.params.seed)
    shown = (["default"] if "default" in set(scores["variant"]) else []) + best
    runs = {c: {r.substrate: r.path for r in experiment_runs(config, variant_experiment(c, "substrates"))
                if r.seed == seed} for c in shown}
    frames(runs, snakemake.output.png, snakemake.output.pdf, float(snakemake.params.t), seed=seed)
