"""Rule calibration_tables: trials.csv (with the race's re-runs), best.yaml (a config overlay of
the race's winner), calibrated.yaml (best.yaml under a generated header: the shipped form of
config/calibrated.yaml), moves.csv and curse.csv (the winner's curse of the selected candidates:
leadercells.studies.calibration.curse, from the race's journal)."""
import pandas as pd
from wfutil import atomic, logged, write_csv

from leadercells.studies.calibration.conflicts import conflicts
from leadercells.studies.calibration.curse import curse_table
from leadercells.studies.calibration.racing import journal_path, read_journal
from leadercells.studies.calibration.shipped import shipped_text
from leadercells.studies.calibration.study import stage_studies
from leadercells.studies.calibration.summaries import race_means
from leadercells.studies.calibration.tables import (
    best_overlay,
    best_trial,
    moves,
    overlay_text,
    trials_table,
    with_race,
)

with logged(snakemake.log[0]):
    config = snakemake.config
    trials = trials_table(stage_studies(config))
    race = snakemake.input.get("race")
    races = pd.read_csv(race) if race else None
    best = best_trial(trials, races, config)
    print(f"{len(trials)} trials; best: trial {int(best['trial'])}, {best['best_reason']}", flush=True)
    text = overlay_text(config, best, best_overlay(config, best))
    print(text, flush=True)
    table = with_race(trials, races)
    table["best"] = table["trial"].eq(int(best["trial"]))
    table["lost_vs_table2"] = table["best"].map({True: best.get("lost_vs_table2", ""), False: ""})
    write_csv(table, snakemake.output.trials)
    write_csv(moves(config, best), snakemake.output.moves)
    write_csv(conflicts(trials, races), snakemake.output.conflicts)
    raced = races is not None and len(races)
    journal = read_journal(journal_path(config)) if raced else []
    write_csv(curse_table(config, trials, races, journal) if raced else pd.DataFrame(),
              snakemake.output.curse)
    write_csv(race_means(config, trials, races, journal) if raced else pd.DataFrame(),
              snakemake.output.means)
    with atomic(snakemake.output.best) as tmp, open(tmp, "w") as f:
        f.write(text)
    with atomic(snakemake.output.shipped) as tmp, open(tmp, "w") as f:
        f.write(shipped_text(config, best, races, text))
