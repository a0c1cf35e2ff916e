"""Rule calibration_frames: 16 h frames of Table 2 and of the calibrated set per substrate."""
import yaml
from wfutil import logged

from leadercells.figures.variants import frames
from leadercells.studies.calibration.tables import frame_runs

with logged(snakemake.log[0]):
    config = snakemake.config
    with open(snakemake.input.best) as f:
        overlay = yaml.safe_load(f)
    runs, seed = frame_runs(config, overlay, snakemake.output.runs)
    frames(runs, snakemake.output.png, snakemake.output.pdf,
           float(config["analysis"]["measure_time"]), seed=seed,
           title="Table 2 (top) against the calibrated set (bottom)")
