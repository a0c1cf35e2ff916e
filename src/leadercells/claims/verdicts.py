"""The paper's claims 1-11, each read two ways on our tables (docs/claims.md).

* **as worded**: what the paper's sentence says, no more: "highest" is the order of the means,
  "not significantly different" a test at alpha, "rises" the sign of a change, "ordered" a
  positive order parameter;
* **strict**: the project's stronger tests: every stated difference significant at the
  Bonferroni-corrected level, every "no difference" powered (its smallest detectable difference at
  80 % power no larger than a reference effect), and the event claims against controls matched on
  the confounders (``measure.events.controls``); the event claims also keep the same test against
  the random controls (``unmatched``).

A claim about a quantity that is absent or constant (no leader anywhere, no event) is **not
testable**, never reproduced. Each reading's verdict comes from its parts: reproduced if every
testable part holds, partly if some do, not reproduced if none does.

Entry point: ``evaluate(inputs, seeds=None)``, a pure function of tables (``ClaimInputs``: the
summary.csv of the three experiments, table1.csv, leader_onsets.csv and the per-run event tables
per_run.csv and order_regions.csv), re-evaluable on any subset of seeds without reading a file.
It returns ``Verdicts``: ``table`` (one row per claim, ``CLAIM_COLUMNS``) and ``evidence`` (one
row per tested part and reading, ``EVIDENCE_COLUMNS``, with its estimate, interval, p and
detectable difference). Every p-value comes from ``leadercells.stats`` (the same rows as stats.csv:
``anova_bonferroni`` with the experiment's block), every interval from its run bootstrap.

Every claim is defined once, in ``definitions.CLAIMS``: claims 1-6 by their parts, decided by
the one evaluator by kind (``evaluator``, ``kinds``); claims 7-10 by their evaluators in
``events``, claim 11 (the seeding) here (``EVALUATORS``); the verdicts' words and the parts they
are decided from in ``evidence``.
"""

from __future__ import annotations

from collections.abc import Sequence

import pandas as pd

from .definitions import CLAIMS
from .evaluator import evaluate_claim
from .events import claim_7, claim_8, claim_9, claim_10, claim_events
from .evidence import (
    CLAIM_COLUMNS,
    EVIDENCE_COLUMNS,
    NOT,
    NOT_TESTABLE,
    PAPER,
    PARTLY,
    REPORTED,
    REPRODUCED,
    STRICT,
    SUBSTRATES,
    UNMATCHED,
    WORDED,
    Verdicts,
    claim_row,
    part_row,
    untestable,
    verdict,
)
from .inputs import ClaimInputs

#: the verdicts' words and tables (``evidence``) with the entry point, as the claims table's
#: readers name them (``claims.verdicts.STRICT``, ...)
__all__ = ["EVALUATORS", "CLAIM_COLUMNS", "EVIDENCE_COLUMNS", "NOT", "NOT_TESTABLE", "PAPER",
           "PARTLY", "REPORTED", "REPRODUCED", "STRICT", "SUBSTRATES", "UNMATCHED", "WORDED",
           "ClaimInputs", "Verdicts", "all_claims", "claim_11", "evaluate", "verdict"]


# --------------------------------------------------------------------------------------------
# Claim 11: seeding


def claim_11(inp, tolerance: float = 0.10):
    claim, t1 = 11, inp.table1
    test = (f"fitted mean and sd of the neighbour distance and sd of the neighbour angle within "
            f"{100 * tolerance:.0f} % of Table 1 on every substrate")
    test_s = test + " (the same test: Table 1 gives no spread to test against)"
    if inp.missing.get("substrates") or t1 is None or t1.empty:
        return untestable(claim, inp.missing.get("substrates") or "no table1", test, test_s)
    checks = [("distance_mean_um", "distance_mean_paper_um"), ("distance_sd_um", "distance_sd_paper_um"),
              ("angle_sd_deg", "angle_sd_paper_deg")]
    parts, rows = [], []
    for _, r in t1.iterrows():
        errs = [abs(r[a] - r[b]) / r[b] for a, b in checks]
        for rd in (WORDED, STRICT):
            parts.append(part_row(claim, "table1", rd, "largest relative error within tolerance",
                                  max(errs) <= tolerance, r["substrate"], estimate=max(errs),
                                  reference=tolerance, n=r["n_seeds"]))
        rows.append(f"{r['substrate']}: {r['distance_mean_um']:.2f} +- {r['distance_sd_um']:.2f} um "
                    f"(paper {r['distance_mean_paper_um']} +- {r['distance_sd_paper_um']}), angle sd "
                    f"{r['angle_sd_deg']:.1f} (paper {r['angle_sd_paper_deg']}) deg, n={int(r['n_seeds'])}")
    return claim_row(claim, parts, test, test_s, "; ".join(rows),
                     note="from every seed of table1.csv (not re-evaluated on a subset of seeds)"), parts


# --------------------------------------------------------------------------------------------
# The entry point


def _by_seed(df, seeds):
    if df is None or seeds is None or "seed" not in df:
        return df
    return df[df["seed"].isin(set(seeds))]


class _Events:
    """The event table of claims 8-10 (``events.claim_events``), built once, on first use."""

    def __init__(self, inp):
        self.inp, self._table = inp, None

    @property
    def table(self) -> pd.DataFrame:
        if self._table is None:
            self._table = claim_events(self.inp)
        return self._table


#: the evaluators of the claims defined without parts (``Claim.evaluator``): (inputs, events)
EVALUATORS = {
    "trajectories": lambda i, e: claim_7(i),
    "order before onset": lambda i, e: claim_8(i, e.table),
    "divergence at division": lambda i, e: claim_9(i, e.table),
    "density before onset": lambda i, e: claim_10(i, e.table),
    "seeding": lambda i, e: claim_11(i),
}


def all_claims() -> tuple[int, ...]:
    """The numbers of every defined claim (``definitions.CLAIMS``)."""
    return tuple(CLAIMS)


def evaluate(inputs: ClaimInputs, seeds: Sequence[int] | None = None,
             claims: Sequence[int] | None = None) -> Verdicts:
    """Every claim (or those in ``claims``) on the runs of ``inputs`` whose seed is in ``seeds``
    (None: all). Pure: no file is read; the event claims' intervals are recomputed from the per-run
    table of the runs kept. Returns ``Verdicts(table, evidence)``."""
    inp = inputs
    if seeds is not None:
        inp = ClaimInputs(**{**inputs.__dict__, **{
            k: _by_seed(getattr(inputs, k), seeds)
            for k in ("substrates", "fmax", "fcable", "onsets", "per_run", "regions")}})
    wanted = list(claims) if claims is not None else list(CLAIMS)
    events = _Events(inp)
    rows, evidence = [], []
    for c in wanted:
        claim = CLAIMS[c]
        row, parts = (evaluate_claim(claim, inp) if claim.parts
                      else EVALUATORS[claim.evaluator](inp, events))
        rows.append(row)
        evidence += parts
    return Verdicts(pd.DataFrame(rows, columns=CLAIM_COLUMNS),
                    pd.DataFrame(evidence, columns=EVIDENCE_COLUMNS))
