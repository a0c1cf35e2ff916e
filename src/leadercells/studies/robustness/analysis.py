"""How often a set of six seeds gives each verdict, and which verdicts more seeds would settle.

Pure functions of tables (the claims' inputs of the robustness study, ``leadercells.studies.robustness.study``):

* ``seed_sets(seeds, size, resampled, rng_seed)``: the sets judged. **Disjoint**: the seeds in
  order, cut into consecutive sets of ``size`` (24 seeds: 4 sets; independent draws, but few).
  **Resampled**: ``resampled`` sets of ``size`` seeds drawn without replacement from all of them,
  each set on its own from a seeded generator. The share of resampled sets giving a verdict
  estimates the chance that ``size`` fresh seeds give it: averaged over every such subset it is
  the U-statistic of that chance, unbiased, and the draws approach that average (binomial error
  <= 0.5 / sqrt(resampled)).
* ``set_verdicts(inputs, sets)``: every claim on every set (``claims.verdicts.evaluate`` on the
  runs of the set's seeds; claim 11 on Table 1 of the set's runs, from the per-run seeding table).
* ``shares(set_table)``: per claim, kind of set and reading, the share of sets giving each verdict.
* which tests decide and how many seeds would settle them: ``settling`` (this folder).
* ``robustness_table(...)``: the 11 rows of results/reproduction/robustness.csv
  (``ROBUSTNESS_COLUMNS``); ``six_seed_columns(claims, robustness)`` the columns the default
  claims table takes from it; ``run_study(...)`` all of it, as the workflow's rule
  ``robustness_claims`` calls it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from ...claims.verdicts import (
    NOT,
    NOT_TESTABLE,
    PARTLY,
    REPRODUCED,
    ClaimInputs,
    Verdicts,
    evaluate,
)
from ...measure.seeding_stats import table1_from_seeding
from ...model import streams
from .settling import as_float, claim_settling, effects_text, settling

__all__ = ["DISJOINT", "LAST_RUN_COLUMNS", "RESAMPLED", "ROBUSTNESS_COLUMNS", "SET_COLUMNS",
           "SIX_SEED_COLUMNS", "VERDICTS", "last_robustness", "robustness_table", "run_study",
           "seed_sets", "set_verdicts", "share_of", "shares", "six_seed_columns"]

VERDICTS = (REPRODUCED, PARTLY, NOT, NOT_TESTABLE)
READINGS = {"worded": "verdict", "strict": "verdict_strict", "unmatched": "verdict_unmatched"}
DISJOINT, RESAMPLED = "disjoint", "resampled"
SET_COLUMNS = ["kind", "set", "seeds", "claim", "verdict", "verdict_strict", "verdict_unmatched"]


def _key(v: str) -> str:
    return v.replace(" ", "_")


SHARE_COLUMNS = [f"share_{r}_{_key(v)}" for r in ("worded", "strict") for v in VERDICTS]
ROBUSTNESS_COLUMNS = (
    ["claim", "paper", "seeds", "n_seeds", "verdict", "verdict_strict", "verdict_unmatched",
     "share", "share_strict", "share_unmatched", "disjoint", "disjoint_strict", "shares_worded",
     "shares_strict"] + SHARE_COLUMNS
    + ["effects", "settled", "unsettled", "seeds_needed", "set_size", "sets_resampled",
       "sets_disjoint", "commit", "note"])
#: the columns ``six_seed_columns`` adds to the default claims table
SIX_SEED_COLUMNS = ["six_seeds", "six_seeds_strict", "robustness_run"]

#: spawn-key tag of the resampled sets' stream (``leadercells.model.streams`` holds every tag)
STREAM_SETS = streams.SEED_SETS


# --------------------------------------------------------------------------------------------
# The sets


def seed_sets(seeds: Sequence[int], size: int = 6, resampled: int = 200,
              rng_seed: int = 0) -> list[tuple[str, int, tuple[int, ...]]]:
    """(kind, index, seeds) of every set judged: the disjoint consecutive sets of ``size`` of the
    sorted seeds (a remainder shorter than ``size`` is left out), then ``resampled`` sets of
    ``size`` seeds drawn without replacement from all of them (``np.random.Generator.choice``,
    from ``SeedSequence(rng_seed, spawn_key=(STREAM_SETS,))``), each sorted."""
    pool = sorted({int(s) for s in seeds})
    if size < 1 or size > len(pool):
        raise ValueError(f"sets of {size} seeds from {len(pool)} seeds")
    out = [(DISJOINT, i, tuple(pool[i * size:(i + 1) * size])) for i in range(len(pool) // size)]
    rng = streams.tagged_rng(rng_seed, STREAM_SETS)
    for i in range(resampled):
        pick = rng.choice(len(pool), size=size, replace=False)
        out.append((RESAMPLED, i, tuple(sorted(pool[j] for j in pick))))
    return out


def _set_inputs(inputs: ClaimInputs, seeds, seeding, paper) -> ClaimInputs:
    if seeding is None:
        return inputs
    rows = seeding[seeding["seed"].isin(set(seeds))]
    table1 = table1_from_seeding(rows, paper) if len(rows) else None
    return ClaimInputs(**{**inputs.__dict__, "table1": table1})


def _verdict_rows(kind, index, seeds, table) -> list[dict]:
    label = " ".join(str(s) for s in seeds)
    return [{"kind": kind, "set": index, "seeds": label, "claim": int(r["claim"]),
             "verdict": r["verdict"], "verdict_strict": r["verdict_strict"],
             "verdict_unmatched": r["verdict_unmatched"]} for _, r in table.iterrows()]


_WORK: dict = {}


def _init(inputs, seeding, paper, claims):
    _WORK.update(inputs=inputs, seeding=seeding, paper=paper, claims=claims)


def _one(job) -> list[dict]:
    kind, index, seeds = job
    w = _WORK
    v = evaluate(_set_inputs(w["inputs"], seeds, w["seeding"], w["paper"]), seeds=seeds,
                 claims=w["claims"])
    return _verdict_rows(kind, index, seeds, v.table)


def set_verdicts(inputs: ClaimInputs, sets, seeding: pd.DataFrame | None = None,
                 paper: Mapping | None = None, claims: Sequence[int] | None = None,
                 processes: int = 1) -> pd.DataFrame:
    """Every claim's verdicts on every set of ``sets`` (``seed_sets``): one row per set and claim
    (``SET_COLUMNS``). ``seeding``: the per-run seeding table (``seeding_stats.seeding_runs``) of
    the substrate runs, from which claim 11 gets Table 1 of each set's runs (``paper``: Table 1 of
    the paper); without it claim 11 reads ``inputs.table1`` whatever the set. ``processes`` > 1
    evaluates the sets in that many forked workers (the result does not depend on it)."""
    jobs = list(sets)
    _init(inputs, seeding, paper, claims)
    try:
        if processes > 1 and len(jobs) > 1:
            import multiprocessing as mp

            with mp.get_context("fork").Pool(min(processes, len(jobs))) as pool:
                parts = pool.map(_one, jobs, chunksize=max(1, len(jobs) // (4 * processes)))
        else:
            parts = [_one(j) for j in jobs]
    finally:
        _WORK.clear()
    return pd.DataFrame([r for p in parts for r in p], columns=SET_COLUMNS)


def shares(set_table: pd.DataFrame) -> pd.DataFrame:
    """Per claim, kind of set (disjoint, resampled) and reading (worded, strict, unmatched): the
    number of sets and the share giving each verdict. Long: claim, kind, reading, verdict, sets,
    count, share (a verdict no set gave has count 0)."""
    rows = []
    for (claim, kind), g in set_table.groupby(["claim", "kind"], sort=True):
        for reading, col in READINGS.items():
            got = g[col].fillna("").astype(str)
            if (got == "").all():
                continue
            for v in VERDICTS:
                k = int((got == v).sum())
                rows.append({"claim": int(claim), "kind": kind, "reading": reading, "verdict": v,
                             "sets": len(g), "count": k, "share": k / len(g)})
    return pd.DataFrame(rows, columns=["claim", "kind", "reading", "verdict", "sets", "count", "share"])


def share_of(share_table: pd.DataFrame, claim: int, reading: str, verdict: str,
             kind: str | None = None) -> float:
    """The share of sets giving ``verdict`` for ``claim`` under ``reading``: over the resampled
    sets if there are any, else the disjoint ones (or over ``kind``). NaN if no set was judged."""
    t = share_table[(share_table["claim"] == claim) & (share_table["reading"] == reading)]
    if kind is None:
        kind = RESAMPLED if (t["kind"] == RESAMPLED).any() else DISJOINT
    t = t[(t["kind"] == kind) & (t["verdict"] == verdict)]
    return float(t["share"].iloc[0]) if len(t) else float("nan")


# --------------------------------------------------------------------------------------------
# Which tests decide, and whether more seeds would change them


# --------------------------------------------------------------------------------------------
# The table


def _seed_label(seeds) -> str:
    s = sorted({int(x) for x in seeds})
    if not s:
        return ""
    return f"{s[0]}-{s[-1]}" if s == list(range(s[0], s[-1] + 1)) else " ".join(map(str, s))


def _shares_text(share_table, claim, reading) -> str:
    t = share_table[(share_table["claim"] == claim) & (share_table["reading"] == reading)]
    kind = RESAMPLED if (t["kind"] == RESAMPLED).any() else DISJOINT
    t = t[(t["kind"] == kind) & (t["count"] > 0)].sort_values("share", ascending=False)
    return ", ".join(f"{r.verdict} {r.share:.2f}" for r in t.itertuples())


def robustness_table(all_seeds: Verdicts, set_table: pd.DataFrame, seeds: Sequence[int],
                     alpha: float = 0.05, commit: str = "", set_size: int = 6,
                     notes: Mapping[int, str] | None = None) -> pd.DataFrame:
    """The robustness table (``ROBUSTNESS_COLUMNS``), one row per claim of ``all_seeds`` (the
    evaluation on every seed): the verdicts on all seeds; the share of resampled sets (else of
    the disjoint ones) giving each (``share``, ``share_strict``, ``share_unmatched``) and every
    verdict (``share_<reading>_<verdict>``, ``shares_<reading>``); of the disjoint sets, 'k/m'
    giving it; the deciding tests' estimates and intervals (``effects``); whether the claim is
    settled, what is not and the seeds per condition that would settle it (``settling``); the
    commit and the notes (claim -> text)."""
    sh = shares(set_table)
    settle = settling(all_seeds.evidence, len({int(s) for s in seeds}), alpha)
    n_res = set_table.loc[set_table["kind"] == RESAMPLED, "set"].nunique()
    n_dis = set_table.loc[set_table["kind"] == DISJOINT, "set"].nunique()
    rows = []
    for _, c in all_seeds.table.iterrows():
        claim = int(c["claim"])
        row = {"claim": claim, "paper": c["paper"], "seeds": _seed_label(seeds),
               "n_seeds": len({int(s) for s in seeds}), "verdict": c["verdict"],
               "verdict_strict": c["verdict_strict"], "verdict_unmatched": c["verdict_unmatched"]}
        for reading, col, out in (("worded", "verdict", "share"), ("strict", "verdict_strict", "share_strict"),
                                  ("unmatched", "verdict_unmatched", "share_unmatched")):
            v = c[col] if isinstance(c[col], str) else ""
            row[out] = share_of(sh, claim, reading, v) if v else np.nan
        for _reading, col, out in (("worded", "verdict", "disjoint"), ("strict", "verdict_strict", "disjoint_strict")):
            d = set_table[(set_table["kind"] == DISJOINT) & (set_table["claim"] == claim)]
            row[out] = f"{int((d[col] == c[col]).sum())}/{len(d)}" if len(d) else ""
        row["shares_worded"] = _shares_text(sh, claim, "worded")
        row["shares_strict"] = _shares_text(sh, claim, "strict")
        for reading in ("worded", "strict"):
            for v in VERDICTS:
                row[f"share_{reading}_{_key(v)}"] = share_of(sh, claim, reading, v)
        mine = settle[settle["claim"] == claim]
        row["effects"] = effects_text(mine)
        row.update(claim_settling(mine))
        row.update(set_size=set_size, sets_resampled=n_res, sets_disjoint=n_dis, commit=commit,
                   note=(notes or {}).get(claim, ""))
        rows.append(row)
    return pd.DataFrame(rows, columns=ROBUSTNESS_COLUMNS)


def six_seed_columns(claims: pd.DataFrame, robustness: pd.DataFrame | None) -> pd.DataFrame:
    """The default claims table with ``SIX_SEED_COLUMNS``: per claim, the share of the robustness
    run's six-seed sets that give this table's verdict as worded (``six_seeds``) and strict
    (``six_seeds_strict``), and which run that was (``robustness_run``: its commit, seeds and
    sets). Without a robustness table the shares are empty and ``robustness_run`` says so."""
    out = claims.copy()
    if robustness is None or robustness.empty:
        out["six_seeds"] = np.nan
        out["six_seeds_strict"] = np.nan
        out["robustness_run"] = "no robustness run (snakemake --cores 2 robustness)"
        return out
    rob = robustness.set_index("claim")
    worded, strict, run = [], [], []
    for _, c in claims.iterrows():
        claim = int(c["claim"])
        if claim not in rob.index:
            worded.append(np.nan), strict.append(np.nan), run.append("claim not in the robustness run")
            continue
        r = rob.loc[claim]
        if isinstance(r, pd.DataFrame):
            r = r.iloc[0]
        worded.append(as_float(r.get(f"share_worded_{_key(str(c['verdict']))}")))
        strict.append(as_float(r.get(f"share_strict_{_key(str(c['verdict_strict']))}")))
        n_res, n_dis = int(as_float(r["sets_resampled"])), int(as_float(r["sets_disjoint"]))
        kind = "resampled" if n_res else "disjoint"
        n = n_res or n_dis
        commit = r["commit"] if isinstance(r["commit"], str) and r["commit"] else "unknown"
        run.append(f"commit {commit}, seeds {r['seeds']}, {n} {kind} sets of {int(as_float(r['set_size']))}")
    out["six_seeds"], out["six_seeds_strict"], out["robustness_run"] = worded, strict, run
    return out


def run_study(inputs: ClaimInputs, seeds: Sequence[int], seeding: pd.DataFrame | None = None,
              paper: Mapping | None = None, set_size: int = 6, resampled: int = 200,
              sets_seed: int = 0, processes: int = 1, commit: str = "",
              notes: Mapping[int, str] | None = None) -> dict:
    """The whole study on its tables: every claim on all ``seeds`` (claim 11 on Table 1 of all the
    runs of ``seeding``), on every set of ``seed_sets(seeds, set_size, resampled, sets_seed)``, and
    the table. Returns a dict of DataFrames: ``robustness`` (``ROBUSTNESS_COLUMNS``), ``sets``
    (``SET_COLUMNS``), ``claims`` and ``evidence`` (the evaluation on all seeds), ``settling``
    (``SETTLE_COLUMNS``)."""
    every = _set_inputs(inputs, seeds, seeding, paper)
    all_seeds = evaluate(every, seeds=list(seeds))
    sets = seed_sets(seeds, set_size, resampled, sets_seed)
    table = set_verdicts(inputs, sets, seeding, paper, processes=processes)
    n = len({int(s) for s in seeds})
    alpha = inputs.alpha
    return {"robustness": robustness_table(all_seeds, table, seeds, alpha, commit, set_size, notes),
            "sets": table, "claims": all_seeds.table, "evidence": all_seeds.evidence,
            "settling": settling(all_seeds.evidence, n, alpha)}


#: the columns of a robustness table the default claims table reads (``six_seed_columns``)
LAST_RUN_COLUMNS = ["claim"] + SHARE_COLUMNS + ["commit", "seeds", "set_size", "sets_resampled",
                                                "sets_disjoint"]


def last_robustness(path) -> list[dict] | None:
    """The rows of the robustness table at ``path`` that ``six_seed_columns`` reads, as plain
    records (what the workflow hands the claims rule as a parameter, so a new robustness run
    reruns it), or None if there is no such file."""
    from pathlib import Path

    if not Path(path).is_file():
        return None
    t = pd.read_csv(path)
    missing = [c for c in LAST_RUN_COLUMNS if c not in t]
    if missing:
        raise ValueError(f"{path}: not a robustness table (no column {missing[0]}); rerun "
                         "snakemake --cores 2 robustness")
    recs = t[LAST_RUN_COLUMNS].astype(object).where(t[LAST_RUN_COLUMNS].notna(), None)
    return recs.to_dict("records")
