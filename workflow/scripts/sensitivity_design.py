"""Rule sensitivity_design: the Morris design of the screen (leadercells.studies.sensitivity)."""
from wfutil import logged, write_csv

from leadercells.studies.sensitivity import design_table

with logged(snakemake.log[0]):
    design = design_table(snakemake.config)
    print(f"{len(design)} points in {design['trajectory'].nunique()} trajectories", flush=True)
    write_csv(design, snakemake.output.design)
