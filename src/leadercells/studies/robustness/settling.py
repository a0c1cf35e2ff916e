"""Which tests decide a strict verdict on all seeds, and whether more seeds would change them.

* ``settling(evidence, n_seeds, alpha)``: per test that decides a strict verdict on all seeds,
  whether it is **settled** (a stated difference established, or shown the other way; a "no
  difference" either found to differ or powered against its reference effect) and, if not, the
  seeds per condition that would settle it at 80 % power: from the detectable difference at the
  measured spread, scaled to the effect it must see (the reference effect of the claims module
  for a "no difference"; the measured effect for a stated difference, the paper giving no size).
* ``claim_settling(settle)``, ``effects_text(settle)``: one claim's summary of it, in words.
"""

from __future__ import annotations

import re

import numpy as np
import pandas as pd

from ... import stats
from ...claims.verdicts import REPORTED, STRICT

__all__ = ["NO_DIFFERENCE", "SETTLE_COLUMNS", "claim_settling", "deciding_tests", "effects_text",
           "settling"]


SETTLE_COLUMNS = ["claim", "part", "substrate", "what", "kind", "estimate", "ci_low", "ci_high", "p",
                  "detectable", "effect", "settled", "outcome", "seeds_needed"]


#: the strict parts that say "no difference" (held against the claims module's reference effect)
NO_DIFFERENCE = {(1, "similar"), (2, "similar"), (5, "not_significant"), (6, "no_change")}
#: the value a stated difference is measured from (default 0) and its claimed sign (default +)
NULL = {(7, "border"): 0.5}
SIGN = {(5, "detachment"): -1, (9, "before"): -1}
#: claims with no statistical test (claim 11: fitted seeding against a 10 % tolerance)
NO_TEST = {11}


def deciding_tests(evidence: pd.DataFrame) -> pd.DataFrame:
    """The rows of ``evidence`` (``claims.verdicts``) that decide a strict verdict: the strict parts,
    except those decided by their pairs, with those pairs (the ``reported`` rows named
    '<part>:<a>><b>' after a strict part of the same claim)."""
    e = evidence.reset_index(drop=True)
    strict = e["reading"] == STRICT
    heads = set(zip(e.loc[strict, "claim"], e.loc[strict, "part"]))
    prefix = e["part"].astype(str).str.split(":").str[0]
    pair = (e["reading"] == REPORTED) & e["part"].astype(str).str.contains(":") & \
        np.array([(c, p) in heads for c, p in zip(e["claim"], prefix)], dtype=bool)
    has_pairs = set(zip(e.loc[pair, "claim"], prefix[pair]))
    head_with_pairs = strict & np.array([(c, p) in has_pairs for c, p in zip(e["claim"], e["part"])],
                                        dtype=bool)
    return e[(strict & ~head_with_pairs) | pair].assign(base=prefix)


def as_float(v) -> float:
    try:
        return float(v)
    except (TypeError, ValueError):
        return float("nan")


def settling(evidence: pd.DataFrame, n_seeds: int, alpha: float = 0.05) -> pd.DataFrame:
    """Per deciding test (``deciding_tests``) of an evaluation on ``n_seeds`` seeds per condition:
    its kind ('difference', 'no difference', 'no test', 'not testable'), estimate, 95 % interval,
    p, the difference it detects at 80 % power (``detectable``), the effect it must see
    (``effect``), whether it is settled, how ('holds', 'shown otherwise', 'differs', 'powered'),
    and if not the seeds per condition that would settle it (``stats.seeds_to_detect``).

    A stated difference is settled when it holds at its test's level, or when its 95 % interval
    lies wholly on the other side of the claim (the claim shown wrong); else the seeds that would
    detect the measured effect. A "no difference" is settled when its test rejects (it differs)
    or when it is powered against its reference (the detectable difference no larger than the
    reference effect); else the seeds at which the detectable difference would equal the
    reference. The detectable difference is the claims module's where it gives one (t-tests,
    ANOVA, one-sample tests: the exact one at the test's level), else from the 95 % interval
    (``stats.detectable_from_interval``) or the p (``stats.detectable_from_p``) at ``alpha``.
    """
    rows = []
    for _, r in deciding_tests(evidence).iterrows():
        claim, base = int(r["claim"]), r["base"]
        est, lo, hi, p = (as_float(r[k]) for k in ("estimate", "ci_low", "ci_high", "p"))
        md, ref = as_float(r["min_detectable"]), as_float(r["reference"])
        row = {"claim": claim, "part": r["part"], "substrate": r["substrate"], "what": r["what"],
               "estimate": est, "ci_low": lo, "ci_high": hi, "p": p, "detectable": md,
               "effect": np.nan, "settled": pd.NA, "outcome": "", "seeds_needed": np.nan}
        if pd.isna(r["holds"]):
            row.update(kind="not testable")
        elif claim in NO_TEST:
            row.update(kind="no test", effect=ref)
        elif (claim, base) in NO_DIFFERENCE:
            row.update(kind="no difference", effect=ref)
            if np.isfinite(p) and p < alpha:
                row.update(settled=True, outcome="differs")
            elif bool(r["holds"]):
                row.update(settled=True, outcome="powered")
            else:
                row.update(settled=False, seeds_needed=stats.seeds_to_detect(n_seeds, md, ref))
        else:
            null, sign = NULL.get((claim, base), 0.0), SIGN.get((claim, base), 1)
            effect = est - null if np.isfinite(est) else np.nan
            row.update(kind="difference", effect=effect)
            # an interval of no width (one run) shows nothing
            against = (np.isfinite(lo) and np.isfinite(hi) and hi > lo
                       and max(sign * (lo - null), sign * (hi - null)) < 0)
            if bool(r["holds"]):
                row.update(settled=True, outcome="holds")
            elif against:
                row.update(settled=True, outcome="shown otherwise")
            else:
                if not np.isfinite(md):
                    md = stats.detectable_from_interval(lo, hi, alpha) if np.isfinite(lo) \
                        else stats.detectable_from_p(est, p, alpha)
                row.update(settled=False, detectable=md,
                           seeds_needed=stats.seeds_to_detect(n_seeds, md, effect))
        rows.append(row)
    out = pd.DataFrame(rows, columns=SETTLE_COLUMNS)
    out["settled"] = out["settled"].astype("boolean")
    return out


def _num(v, f=".3g") -> str:
    v = as_float(v)
    return "" if not np.isfinite(v) else format(v, f)


def _label(r) -> str:
    """A test's short name: its part, the substrate unless the part names it, the lag if its
    description gives one ('before 33kPa -60 min')."""
    sub = r["substrate"] if isinstance(r["substrate"], str) and r["substrate"] else ""
    part = str(r["part"])
    label = f"{part} {sub}" if sub and sub not in part else part
    lag = re.search(r" at ([+-]?\d+(?:\.\d+)?) min", str(r.get("what", "")))
    return f"{label} {lag.group(1)} min" if lag else label


def effects_text(settle: pd.DataFrame) -> str:
    """Each deciding test as 'label: estimate [95 % interval]' (a test without an estimate: its p
    and its detectable difference against the reference)."""
    out = []
    for _, r in settle.iterrows():
        if r["kind"] == "not testable":
            continue
        if np.isfinite(as_float(r["estimate"])):
            ci = (f" [{_num(r['ci_low'])}, {_num(r['ci_high'])}]" if np.isfinite(as_float(r["ci_low"]))
                  else "")
            out.append(f"{_label(r)}: {_num(r['estimate'])}{ci}")
        else:
            det = (f", detectable {_num(r['detectable'])} against {_num(r['effect'])}"
                   if np.isfinite(as_float(r["detectable"])) else "")
            out.append(f"{_label(r)}: p {_num(r['p'], '.2g')}{det}")
    return "; ".join(out)


def claim_settling(settle: pd.DataFrame) -> dict:
    """One claim's tests (rows of ``settling``) summed up: settled ('yes', 'no', 'no test', 'not
    testable'), the unsettled tests with their seeds, and the largest of those seeds."""
    tests = settle[~settle["kind"].isin(["not testable"])]
    if tests.empty:
        return {"settled": "not testable", "unsettled": "", "seeds_needed": np.nan}
    if (tests["kind"] == "no test").all():
        return {"settled": "no test", "unsettled": "", "seeds_needed": np.nan}
    tests = tests[tests["kind"] != "no test"]
    open_ = tests[~tests["settled"].astype(bool)]
    if open_.empty:
        return {"settled": "yes", "unsettled": "", "seeds_needed": np.nan}
    need = open_["seeds_needed"].to_numpy(float)

    def seeds(v):
        return "never (effect 0)" if v == np.inf else _num(v, ".0f")

    text = "; ".join(f"{_label(r)}: {seeds(r['seeds_needed'])}" for _, r in open_.iterrows())
    known = need[~np.isnan(need)]
    return {"settled": "no", "unsettled": text,
            "seeds_needed": float(known.max()) if known.size else np.nan}
