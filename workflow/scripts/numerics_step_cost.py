"""Rule numerics_step_cost: leadercells.studies.numerics.cost (as benchmarks/step_cost.py) with the
configured sizes, on the workflow's config, into a text file."""
from wfutil import atomic, logged

from leadercells.studies.numerics.cost import step_cost_report

with logged(snakemake.log[0]):
    opts = snakemake.params.options
    with atomic(snakemake.output.txt) as tmp, open(tmp, "w") as fh:
        step_cost_report(opts.get("sizes", [400, 1000, 3000]), int(opts.get("steps", 30)),
                         int(opts.get("repeats", 3)), config=snakemake.config,
                         out=lambda line: (print(line, file=fh, flush=True),
                                           print(line, flush=True)))
