"""The race's runs summarised for the docs (results/calibration/race_means.csv, rule
calibration_tables): per race row (trial, level) and substrate, the mean of every observable the
claims and the sanity checks read, over the level's seeds, from the race's journal."""

from __future__ import annotations

from collections.abc import Mapping

import pandas as pd

from ...measure.columns import QUOTED
from .block import row_values
from .racing import run_key
from .trial import trial_tasks

__all__ = ["MEAN_COLUMNS", "race_means"]

#: the 16 h observables the docs quote per substrate (``measure.columns.QUOTED``)
MEAN_COLUMNS = list(QUOTED)


def race_means(config: Mapping, trials: pd.DataFrame, races: pd.DataFrame,
               journal: list[dict]) -> pd.DataFrame:
    """trial, level, n_seeds, seeds, substrate, n_runs and the mean of each of `MEAN_COLUMNS`
    (abs for psi6) over the level's runs of the candidate (rows whose runs the journal lacks are
    left out)."""
    stored = {r["run"]: r for r in journal if "run" in r}
    by_trial = trials.set_index("trial")
    rows = []
    for _, cand in races.iterrows():
        a, b = (int(x) for x in str(cand["seeds"]).split("-"))
        values = row_values(by_trial.loc[int(cand["trial"])])
        keys = [run_key(config, t) for t in trial_tasks(config, values, range(a, b + 1))]
        if not all(k in stored for k in keys):
            continue
        runs = pd.DataFrame([stored[k] for k in keys])
        for sub, part in runs.groupby("substrate", sort=False):
            row = {"trial": int(cand["trial"]), "level": int(cand["level"]),
                   "n_seeds": int(cand["n_seeds"]), "seeds": cand["seeds"], "substrate": sub,
                   "n_runs": len(part)}
            for col in MEAN_COLUMNS:
                if col in part:
                    v = pd.to_numeric(part[col], errors="coerce")
                    row[col] = float((v.abs() if col == "psi6" else v).mean())
            rows.append(row)
    return pd.DataFrame(rows)
