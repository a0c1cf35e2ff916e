"""Rule calibration_tables: trials.csv, best.yaml (a config overlay) and moves.csv."""
from leadercells.search.calibration import (best_overlay, best_trial, moves, open_study,
                                            overlay_text, trials_table)
from wfutil import atomic, logged, write_csv

with logged(snakemake.log[0]):
    config = snakemake.config
    trials = trials_table(open_study(config))
    best = best_trial(trials)
    print(f"{len(trials)} trials; best: trial {int(best['trial'])}, {best['best_reason']}", flush=True)
    text = overlay_text(config, best, best_overlay(config, best))
    print(text, flush=True)
    write_csv(trials, snakemake.output.trials)
    write_csv(moves(config, best), snakemake.output.moves)
    with atomic(snakemake.output.best) as tmp, open(tmp, "w") as f:
        f.write(text)
