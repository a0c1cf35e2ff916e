"""The winner's curse of the calibration, measured on the selected candidates only.

A candidate is selected at race level r when the search (level 0) or level r - 1 (level r > 0)
ranks it among the best; its margins on the seeds that level adds (level 0: all its seeds;
level r: the seeds it has beyond level r - 1's, the ones no selection has seen) less its margins
on the search's seeds measure how optimistic the selection was (``curse_table``). The references
(Table 2, the first stage's start) ride along unselected: the same difference for them is the
control (what new seeds change without selection). Margins are point estimates in pooled sd;
the small-sample bias of a standardised difference (Cohen's d overstates |delta| by a factor of
about 1 / J(df), J = 1 - 3 / (4 df - 1), df = na + nb - 2) is corrected by Hedges' g = J d on
each side (`hedges_j`: 0.945 at 8 + 8 seeds, 0.966 at 12 + 12, 0.870 at 4 + 4), so the curse is
not the difference of two differently biased estimates. ``curse_summary``: per level and role,
the mean over candidates and parts with a 95 % t interval over the candidates (each candidate's
mean over its parts: parts of one candidate share its runs, so candidates are the units).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
import pandas as pd

from ...claims import margins as mg
from ...claims.definitions import PARTS
from ...planning.seeds import study_seeds
from .block import row_values
from .racing import run_key
from .trial import trial_tasks

__all__ = ["curse_summary", "curse_table", "hedges_j"]


def hedges_j(df: int) -> float:
    """Hedges' small-sample correction J(df) = 1 - 3 / (4 df - 1) (NaN for df < 1)."""
    return 1.0 - 3.0 / (4.0 * df - 1.0) if df >= 1 else float("nan")


def _seeds(text: str) -> list[int]:
    a, b = (int(x) for x in str(text).split("-"))
    return list(range(a, b + 1))


def curse_table(config: Mapping, trials: pd.DataFrame, races: pd.DataFrame,
                journal: list[dict]) -> pd.DataFrame:
    """One row per (race level, candidate, weighed part): trial, level, role (selected |
    reference), part, search (estimate on the search's seeds), n_search, race (estimate on the
    seeds the level adds), n_new, seeds_new, curse = race - search, and curse_g (both sides
    Hedges-corrected)."""
    block = config["calibration"]
    parts = list(block["loss"]["claims"])
    tol = float(block["loss"].get("tolerance", 1.0))
    stored = {r["run"]: r for r in journal if "run" in r}
    by_trial = trials.set_index("trial")
    n_search = len(study_seeds(config, "calibration"))
    scenes = list(block["scenes"])
    rows = []
    levels = sorted(int(v) for v in races["level"].unique())
    for level in levels:
        here = races[races["level"] == level]
        before = set(_seeds(races[races["level"] == level - 1]["seeds"].iloc[0])) if level else set()
        new = [s for s in _seeds(here["seeds"].iloc[0]) if s not in before]
        for _, cand in here.iterrows():
            trial = int(cand["trial"])
            values = row_values(by_trial.loc[trial])
            keys = [run_key(config, t) for t in trial_tasks(config, values, new)]
            if not all(k in stored for k in keys):
                continue                    # a journal without these runs: nothing to measure
            runs = pd.DataFrame([stored[k] for k in keys])
            tables = {s: runs[runs["scene"] == s].reset_index(drop=True) for s in scenes}
            role = "reference" if bool(cand.get("reference", cand.get("table2", False))) else "selected"
            for name in parts:
                search = float(by_trial.loc[trial].get(f"estimate_{name}", math.nan))
                race = float(mg.margin(PARTS[name], tables, tol))
                j_s, j_r = hedges_j(2 * n_search - 2), hedges_j(2 * len(new) - 2)
                rows.append({"trial": trial, "level": level, "role": role, "part": name,
                             "search": search, "n_search": n_search, "race": race,
                             "n_new": len(new), "seeds_new": f"{new[0]}-{new[-1]}",
                             "curse": race - search, "curse_g": j_r * race - j_s * search})
    return pd.DataFrame(rows)


def curse_summary(table: pd.DataFrame, column: str = "curse_g") -> pd.DataFrame:
    """Per level and role: candidates, parts, the mean of `column` over candidates and parts,
    its median, and a 95 % t interval over the candidates' means (`stats.one_sample`; NaN with
    one candidate)."""
    from ...stats import one_sample

    rows = []
    if table.empty:
        return pd.DataFrame(rows)
    finite = table[np.isfinite(table[column])]
    for (level, role), part in finite.groupby(["level", "role"], sort=True):
        per = part.groupby("trial")[column].mean()
        test = one_sample(per.to_numpy())
        rows.append({"level": int(level), "role": role, "candidates": test["n"],
                     "parts": len(part), "seeds_new": part["seeds_new"].iloc[0],
                     "mean": test["mean"], "median": float(part[column].median()),
                     "low": test["ci_low"], "high": test["ci_high"]})
    return pd.DataFrame(rows)
