"""Rule calibration_figure: loss history, front, parameter moves (leadercells.figures.calibration)."""
import pandas as pd

from leadercells.figures.calibration import history
from wfutil import logged

with logged(snakemake.log[0]):
    history(pd.read_csv(snakemake.input.trials), pd.read_csv(snakemake.input.moves),
            snakemake.config["calibration"], snakemake.output.png, snakemake.output.pdf)
