"""Rule variant_heatmap: choices against claims, morphology beside."""
from wfutil import logged

from leadercells.figures.variants import heatmap

with logged(snakemake.log[0]):
    heatmap(snakemake.input.scores, dict(snakemake.params.limits), snakemake.output.png,
            snakemake.output.pdf, n_seeds=snakemake.params.seeds)
