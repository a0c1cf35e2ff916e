"""Rule parent_frames: the parent model's 16 h frames beside the default's."""
from wfutil import logged

from leadercells.figures.variants import frames
from leadercells.planning.experiments import experiment_runs
from leadercells.studies.variants import variant_experiment

with logged(snakemake.log[0]):
    config, seed = snakemake.config, int(snakemake.params.seed)
    runs = {label: {r.substrate: r.path for r in experiment_runs(config, variant_experiment(c, "substrates"))
                    if r.seed == seed}
            for label, c in (("default (Table 2)", "default"), ("parent (ref 12)", "parent"))}
    frames(runs, snakemake.output.png, snakemake.output.pdf, float(snakemake.params.t), seed=seed,
           title="Table 2 (top) against the parent model, ref 12 (bottom)")
