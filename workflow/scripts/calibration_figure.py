"""Rule calibration_figure: the calibration's figure (leadercells.figures.calibration): with the
held objective claims held per trial, held against distance, claim 1 against claim 6, the race;
otherwise loss history and front; the parameter moves in both."""
import pandas as pd
from wfutil import logged

from leadercells.figures.calibration import held_figure, history

with logged(snakemake.log[0]):
    block = snakemake.config["calibration"]
    trials, moves = pd.read_csv(snakemake.input.trials), pd.read_csv(snakemake.input.moves)
    if block.get("objective") == "held":
        race = snakemake.input.get("race")
        curse = snakemake.input.get("curse")
        held_figure(trials, moves, pd.read_csv(race) if race else None, block,
                    snakemake.output.png, snakemake.output.pdf,
                    curse=pd.read_csv(curse) if curse else None)
    else:
        history(trials, moves, block, snakemake.output.png, snakemake.output.pdf)
