"""Rule sensitivity_chunk: one chunk of the screen's runs, simulated and measured in process."""
import pandas as pd
from wfutil import logged, write_csv

from leadercells.studies.sensitivity import run_chunk

with logged(snakemake.log[0]):
    config = snakemake.config
    design = pd.read_csv(snakemake.input.design)
    rows = run_chunk(config, design, int(snakemake.wildcards.chunk),
                     int(config["sensitivity"].get("chunks", 1)))
    write_csv(rows, snakemake.output.runs)
