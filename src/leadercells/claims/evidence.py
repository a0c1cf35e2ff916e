"""The words and tables of the claims (``verdicts``): the verdicts and readings, the paper's
sentences (``PAPER``, from ``definitions``), the columns of claims.csv and evidence.csv, and the
parts a claim is decided from (``part_row``: one evidence row; ``verdict``: a reading's verdict from
its parts; ``Tests``: the sweep tests of one experiment, as stats.csv has them)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .. import stats
from .definitions import PAPER

REPRODUCED, PARTLY, NOT, NOT_TESTABLE = "reproduced", "partly", "not reproduced", "not testable"
WORDED, STRICT, UNMATCHED = "as worded", "strict", "unmatched"
SUBSTRATES = ("9.4kPa", "21kPa", "33kPa")

CLAIM_COLUMNS = ["claim", "paper", "verdict", "p", "verdict_strict", "p_strict", "verdict_unmatched",
                 "test", "test_strict", "ours", "note", "detail"]
EVIDENCE_COLUMNS = ["claim", "part", "reading", "what", "substrate", "estimate", "ci_low", "ci_high",
                    "p", "min_detectable", "reference", "n", "holds", "measurement", "test",
                    "group_a", "group_b"]
#: the event-table quantities the claims read
EVENT_QUANTITIES = ("order_100um", "order_edge", "order_interior", "divergence_site",
                    "divergence_cells", "dip_site", "dip_cells", "follower_density_behind",
                    "follower_density_change", "density_behind")


@dataclass
class Verdicts:
    table: pd.DataFrame
    evidence: pd.DataFrame


def part_row(claim, part, reading, what, holds, substrate="", estimate=np.nan, ci_low=np.nan,
             ci_high=np.nan, p=np.nan, min_detectable=np.nan, reference=np.nan, n=np.nan,
             row=None) -> dict:
    """One tested part of a claim under one reading. holds: True/False, or None (not testable).
    row: the leadercells.stats row it was read from (its measurement, test and groups are kept; a
    pairwise row also gives the estimate's 95 % interval, ``stats.t_interval``, unless one is
    passed)."""
    r = row if row is not None else {}
    if (r.get("test") == "pairwise" and np.isnan(ci_low) and np.isnan(ci_high)
            and np.isfinite(estimate)):
        ci_low, ci_high = stats.t_interval(estimate, r.get("statistic", np.nan), r.get("df", np.nan))
    return {"claim": claim, "part": part, "reading": reading, "what": what, "substrate": substrate,
            "estimate": estimate, "ci_low": ci_low, "ci_high": ci_high, "p": p,
            "min_detectable": min_detectable, "reference": reference, "n": n,
            "holds": pd.NA if holds is None else bool(holds),
            "measurement": r.get("measurement", ""), "test": r.get("test", ""),
            "group_a": _label(r.get("group_a")), "group_b": _label(r.get("group_b"))}


def _label(v) -> str:
    return "" if v is None or (isinstance(v, float) and np.isnan(v)) else str(v)


def verdict(parts: Sequence[dict], central: Sequence[str] = ()) -> str:
    """Reproduced if every testable part holds, partly if some do, not reproduced if none; not
    testable if no part is, or a part named in ``central`` (the quantity the claim is about) is not."""
    testable = [p for p in parts if not pd.isna(p["holds"])]
    if not testable or any(pd.isna(p["holds"]) for p in parts if p["part"] in central):
        return NOT_TESTABLE
    held = sum(bool(p["holds"]) for p in testable)
    return REPRODUCED if held == len(testable) else PARTLY if held else NOT


def _deciding_p(parts) -> float:
    ps = [p["p"] for p in parts if not pd.isna(p["p"]) and not pd.isna(p["holds"])]
    return float(max(ps)) if ps else float("nan")


def _fragile(parts, alpha) -> str:
    """A note for every deciding p within a factor of 2 of alpha (a verdict that rests on it)."""
    near = sorted({f"{p['p']:.3g}" for p in parts if not pd.isna(p["p"]) and not pd.isna(p["holds"])
                   and alpha / 2 <= p["p"] <= 2 * alpha})
    return f"rests on p = {', '.join(near)} (alpha {alpha:g})" if near else ""


def claim_row(claim, parts, test, test_strict, ours, detail="", central=(), note="",
              alpha=0.05) -> dict:
    by = {rd: [p for p in parts if p["reading"] == rd] for rd in (WORDED, STRICT, UNMATCHED)}
    notes = [n for n in (note, _fragile(by[WORDED] + by[STRICT], alpha)) if n]
    return {"claim": claim, "paper": PAPER[claim], "verdict": verdict(by[WORDED], central),
            "p": _deciding_p(by[WORDED]), "verdict_strict": verdict(by[STRICT], central),
            "p_strict": _deciding_p(by[STRICT]),
            "verdict_unmatched": verdict(by[UNMATCHED], central) if by[UNMATCHED] else "",
            "test": test, "test_strict": test_strict, "ours": ours, "note": "; ".join(notes),
            "detail": detail}


def kpa(substrate: str, unit: str = " kPa") -> str:
    """'21kPa' as the claims' texts write it: '21 kPa' (unit '': '21')."""
    return substrate.replace("kPa", unit)


def untestable(claim, why, test="", test_strict="") -> tuple[dict, list]:
    parts = [part_row(claim, "all", rd, why, None) for rd in (WORDED, STRICT)]
    return claim_row(claim, parts, test, test_strict, "", why, note=why), parts


def level_values(df: pd.DataFrame, group: str, level, value: str) -> np.ndarray:
    v = pd.to_numeric(df.loc[df[group].astype(str) == str(level), value], errors="coerce")
    return v.dropna().to_numpy(float)


def constant_or_absent(df: pd.DataFrame | None, value: str) -> str:
    """Why a quantity cannot be tested ('' if it can): no table, no column, no finite value, or
    the same value in every run."""
    if df is None or df.empty:
        return "no runs"
    if value not in df:
        return f"no column {value}"
    v = pd.to_numeric(df[value], errors="coerce").dropna().to_numpy(float)
    if not v.size:
        return f"no finite {value}"
    if np.ptp(v) == 0:
        return f"{value} is {v[0]:g} in every run (constant)"
    return ""


def describe_levels(df, group, value, levels, fmt=".3g") -> str:
    parts = []
    for lv in levels:
        v = level_values(df, group, lv, value)
        sd = np.std(v, ddof=1) if len(v) > 1 else float("nan")
        parts.append(f"{lv}: {np.mean(v) if len(v) else float('nan'):{fmt}} +- {sd:{fmt}} (n={len(v)})")
    return "; ".join(parts)


class Tests:
    """The leadercells.stats rows of one measurement over one grouping: the ANOVA row and the pairwise
    rows keyed by (a, b) in both orders (``diff`` = mean_a - mean_b for that order)."""

    def __init__(self, df, group, value, alpha, block=None):
        t = stats.anova_bonferroni(df, group, value, alpha=alpha, block=block)
        self.anova = t.iloc[0].to_dict()
        self.pair = {}
        for _, r in t.iloc[1:].iterrows():
            r = r.to_dict()
            a, b = str(r["group_a"]), str(r["group_b"])
            self.pair[(a, b)] = {**r, "diff": r["mean_a"] - r["mean_b"]}
            self.pair[(b, a)] = {**r, "diff": r["mean_b"] - r["mean_a"]}
        self.means = {}
        for _, r in t.iloc[1:].iterrows():
            self.means[str(r["group_a"])] = r["mean_a"]
            self.means[str(r["group_b"])] = r["mean_b"]

    def above(self, a, b, alpha) -> bool:
        r = self.pair[(a, b)]
        return bool(r["diff"] > 0 and r["p_bonferroni"] < alpha)


REPORTED = "reported"      # evidence rows that do not decide a verdict (one pair of a strict part)


def pairs_part(claim, part, what, t: Tests, pairs, alpha, substrate="") -> list[dict]:
    """A strict part that holds if every (a, b) of ``pairs`` has a above b at the Bonferroni level,
    with one ``reported`` evidence row per pair (its stats row, p and detectable difference)."""
    rows = []
    for a, b in pairs:
        r = t.pair[(a, b)]
        rows.append(part_row(claim, f"{part}:{a}>{b}", REPORTED, f"{a} above {b}", t.above(a, b, alpha),
                             a, estimate=r["diff"], p=r["p_bonferroni"],
                             min_detectable=r["min_detectable"], row=r))
    held = all(bool(r["holds"]) for r in rows)
    head = part_row(claim, part, STRICT, what, held, substrate,
                    estimate=min(r["estimate"] for r in rows), p=max(r["p"] for r in rows))
    return [head] + rows
