"""Rule numerics_step_cost: benchmarks/step_cost.py with the configured sizes, into a text file."""
import contextlib
import importlib.util

from wfutil import atomic, logged

with logged(snakemake.log[0]):
    opts = snakemake.params.options
    argv = ["--sizes", *map(str, opts.get("sizes", [400, 1000, 3000])),
            "--repeats", str(opts.get("repeats", 3)), "--steps", str(opts.get("steps", 30))]
    print("benchmarks/step_cost.py", " ".join(argv), flush=True)
    spec = importlib.util.spec_from_file_location("step_cost", snakemake.params.script)
    step_cost = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(step_cost)
    with atomic(snakemake.output.txt) as tmp, open(tmp, "w") as fh:
        with contextlib.redirect_stdout(fh):
            step_cost.main(argv)
