"""The one evaluator of a claim part, by kind (``claims.definitions``): its margin (what the
calibration weighs, ``margin``) and its evidence rows as worded and strict (what the verdicts
read, ``claims.evaluator``), from the same definition.

``KIND`` maps each kind to a ``Kind``: ``margin(df, part, tolerance, alpha)`` (``claims.effects``;
None for the kinds decided in the verdicts only), ``rows(ctx, part)`` -> (as-worded rows, strict
rows, facts: the numbers the claim's templates may name), ``why(df, part)`` (why it cannot be
tested, '' if it can), its default words and whether it reads a sweep (``x``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from itertools import combinations, pairwise

import numpy as np
import pandas as pd

from .. import stats
from . import effects
from .definitions import KINDS, ClaimPart, claim_part
from .evidence import (
    STRICT,
    SUBSTRATES,
    WORDED,
    Tests,
    constant_or_absent,
    describe_levels,
    kpa,
    level_values,
    pairs_part,
    part_row,
)

__all__ = ["KIND", "Kind", "margin", "part_words", "substrate_effect"]


@dataclass
class Context:
    """What a part's rows read: the claim's number, the experiment's table (a sweep's key made
    numeric), its stats block, alpha, the substrates table (the flat parts' reference), the facts
    of the group's parts evaluated before (part name -> facts) and a cache of stats tests."""
    claim: int
    df: pd.DataFrame
    block: str | None
    alpha: float
    substrates: pd.DataFrame | None
    facts: dict
    cache: dict

    def tests(self, group: str, value: str) -> Tests:
        key = (group, value)
        if key not in self.cache:
            self.cache[key] = Tests(self.df, group, value, self.alpha, self.block)
        return self.cache[key]


def part_words(p: ClaimPart) -> dict:
    """The fields a part's templates name: its own, and top_kpa ('21 kPa'), a and b (the pair),
    chain ('33 > 21 > 9.4') and each ('33 > 21, 33 > 9.4 and 21 > 9.4') of its order."""
    out = {k: getattr(p, k) for k in p.__dataclass_fields__}
    out.update(top_kpa=kpa(p.top) if p.top else "", a=p.pair[0] if p.pair else "",
               b=p.pair[1] if p.pair else "")
    if p.order:
        pairs = list(combinations(p.order, 2))
        out["chain"] = " > ".join(kpa(s, "") for s in p.order)
        out["each"] = (", ".join(f"{kpa(a, '')} > {kpa(b, '')}" for a, b in pairs[:-1])
                       + f" and {kpa(pairs[-1][0], '')} > {kpa(pairs[-1][1], '')}")
    return out


def _what(p: ClaimPart, kind: Kind) -> tuple[str, ...]:
    words = p.words or kind.words
    ns = part_words(p)
    return tuple(w.format(**ns) for w in words)


def substrate_effect(subs: pd.DataFrame | None, value: str) -> float:
    """The reference effect of a ``flat`` part: the largest difference of the substrate means of
    its observable (the effect the paper calls significant on the substrates)."""
    if subs is None or value not in subs:
        return float("nan")
    m = [np.mean(level_values(subs, "substrate", s, value)) for s in SUBSTRATES
         if len(level_values(subs, "substrate", s, value))]
    return float(max(m) - min(m)) if len(m) > 1 else float("nan")


def _detectable(row, ref) -> str:
    """', detectable difference D against REF' for a test that did not reject (leadercells.stats
    gives the detectable difference only there: a rejecting test needs none)."""
    d = row.get("min_detectable", np.nan)
    return f", detectable difference {d:.3g} against {ref:.3g}" if np.isfinite(d) else ""


# --------------------------------------------------------------------------------------------
# The substrates: highest, order, similar


def _why_substrates(df, p):
    why = constant_or_absent(df, p.observable)
    if why:
        return why
    levels = [s for s in SUBSTRATES if len(level_values(df, "substrate", s, p.observable))]
    return "fewer than three substrates" if len(levels) < 3 or set(p.substrates) - set(levels) else ""


def _highest(c: Context, p: ClaimPart):
    t = c.tests("substrate", p.observable)
    levels = [s for s in SUBSTRATES if len(level_values(c.df, "substrate", s, p.observable))]
    others = [s for s in levels if s != p.top]
    is_top = all(t.means[p.top] > t.means[o] for o in others)
    w_what, s_what = _what(p, KIND["highest"])
    if p.worded == "anova":
        w = part_row(c.claim, p.part, WORDED, w_what, is_top, p.top, p=t.anova["p"], row=t.anova)
    else:
        w = part_row(c.claim, p.part, WORDED, w_what, is_top, p.top,
                     estimate=min(t.pair[(p.top, o)]["diff"] for o in others))
    strict = pairs_part(c.claim, p.part, s_what, t, [(p.top, o) for o in others], c.alpha, p.top)
    effect = min(abs(t.pair[(p.top, o)]["diff"]) for o in others)
    return [w], strict, {"is_top": is_top, "effect": effect}


def _similar(c: Context, p: ClaimPart):
    """Not significant as worded; strict: also powered against the smaller difference between
    the top level of the group's ``highest`` part on the same observable and the others."""
    t = c.tests("substrate", p.observable)
    sim = t.pair[tuple(p.pair)]
    effect = next((f["effect"] for name, f in c.facts.items()
                   if f.get("kind") == "highest" and f.get("observable") == p.observable),
                  float("nan"))
    w_what, s_what = _what(p, KIND["similar"])
    ok = sim["p_bonferroni"] >= c.alpha
    w = part_row(c.claim, p.part, WORDED, w_what, ok, estimate=sim["diff"], p=sim["p_bonferroni"],
                 row=sim)
    s = part_row(c.claim, p.part, STRICT, s_what, ok and sim["min_detectable"] <= effect,
                 estimate=sim["diff"], p=sim["p_bonferroni"], min_detectable=sim["min_detectable"],
                 reference=effect, row=sim)
    return [w], [s], {"p_bonferroni": sim["p_bonferroni"], "min_detectable": sim["min_detectable"],
                      "reference": effect}


def _order(c: Context, p: ClaimPart):
    t = c.tests("substrate", p.observable)
    m = t.means
    ordered = all(m[a] > m[b] for a, b in pairwise(p.order))
    w_what, s_what = _what(p, KIND["order"])
    w = part_row(c.claim, p.part, WORDED, w_what, ordered, p=t.anova["p"], row=t.anova)
    strict = pairs_part(c.claim, p.part, s_what, t, list(combinations(p.order, 2)), c.alpha)
    return [w], strict, {"ordered": ordered, "p": t.anova["p"]}


# --------------------------------------------------------------------------------------------
# The sweeps: slope, flat, attached_slope, detachment


def _why_sweep(df, p):
    return constant_or_absent(df, p.observable)


def _flat(c: Context, p: ClaimPart):
    ref = substrate_effect(c.substrates, p.observable)
    a = c.tests(p.x, p.observable).anova
    ok = a["p"] >= c.alpha if np.isfinite(a["p"]) else None
    w_what, s_what = _what(p, KIND["flat"])
    w = part_row(c.claim, p.part, WORDED, w_what, ok, p=a["p"], row=a)
    s = part_row(c.claim, p.part, STRICT, s_what, None if ok is None else ok and a["min_detectable"] <= ref,
                 p=a["p"], min_detectable=a["min_detectable"], reference=ref, row=a)
    return [w], [s], {"p": a["p"], "reference": ref, "detectable": _detectable(a, ref)}


def _slope(c: Context, p: ClaimPart):
    r = stats.trend(c.df, p.x, p.observable, block=c.block, alpha=c.alpha)
    w_what, s_what = _what(p, KIND["slope"])
    w = part_row(c.claim, p.part, WORDED, w_what, r["slope"] > 0, estimate=r["slope"],
                 ci_low=r["ci_low"], ci_high=r["ci_high"], n=r["n"])
    s = part_row(c.claim, p.part, STRICT, s_what, r["slope"] > 0 and r["p"] < c.alpha,
                 estimate=r["slope"], p=r["p"], ci_low=r["ci_low"], ci_high=r["ci_high"], n=r["n"])
    return [w], [s], {"slope": r["slope"], "p": r["p"], "n": r["n"]}


def _detached(df):
    return pd.to_numeric(df["detached_pct"], errors="coerce") if "detached_pct" in df else None


def _attached_slope(c: Context, p: ClaimPart):
    """The slope's sign over the runs where no cell detaches (no block: the runs kept differ
    between levels); as worded only."""
    det = _detached(c.df)
    calm = c.df[det == 0] if det is not None else c.df
    r = stats.trend(calm, p.x, p.observable, block=None, alpha=c.alpha)
    (w_what,) = _what(p, KIND["attached_slope"])[:1]
    w = part_row(c.claim, p.part, WORDED, w_what, r["slope"] > 0 if np.isfinite(r["slope"]) else None,
                 estimate=r["slope"], ci_low=r["ci_low"], ci_high=r["ci_high"], n=r["n"])
    return [w], [], {"slope": r["slope"], "n": r["n"]}


def _why_detachment(df, p):
    return constant_or_absent(df, "detached_pct")


def _detachment(c: Context, p: ClaimPart):
    """Detached % rises with x, and the runs with detachment have less of the observable than
    the runs without at the levels where some run detaches (t-test)."""
    df, key, lead, alpha = c.df, p.x, p.observable, c.alpha
    det = _detached(df)
    dtrend = stats.trend(df, key, "detached_pct", block=c.block, alpha=alpha)
    levels = df.loc[det > 0, key].unique()
    at = df[df[key].isin(levels)].assign(detached=np.where(det[df[key].isin(levels)] > 0,
                                                           "detached", "attached"))
    lower = (at.loc[at.detached == "detached", lead].mean()
             < at.loc[at.detached == "attached", lead].mean())
    if (at.detached == "attached").any():
        r = Tests(at, "detached", lead, alpha).pair[("detached", "attached")]
    else:
        r = {"p_bonferroni": np.nan, "diff": np.nan, "min_detectable": np.nan}
    lo, hi = stats.t_interval(r["diff"], r.get("statistic", np.nan), r.get("df", np.nan))
    w_what, s_what = _what(p, KIND["detachment"])
    n = int((det > 0).sum())
    w = part_row(c.claim, p.part, WORDED, w_what, dtrend["slope"] > 0 and bool(lower),
                 estimate=r["diff"], ci_low=lo, ci_high=hi, n=n)
    s = part_row(c.claim, p.part, STRICT, s_what, dtrend["slope"] > 0 and dtrend["p"] < alpha
                 and r["diff"] < 0 and r["p_bonferroni"] < alpha, estimate=r["diff"], ci_low=lo,
                 ci_high=hi, p=max(dtrend["p"], r["p_bonferroni"]) if np.isfinite(r["p_bonferroni"])
                 else np.nan, n=n)
    return [w], [s], {"slope": dtrend["slope"], "p": dtrend["p"], "n": n}


# --------------------------------------------------------------------------------------------
# The table of kinds and the margin


@dataclass(frozen=True)
class Kind:
    """One kind of claim part: its margin (None: decided in the verdicts only), its evidence
    rows, why a table cannot test it, its default words (as worded, strict) and whether it
    reads a sweep; ``described``: the column its means describe (None: the observable)."""
    margin: Callable | None
    rows: Callable
    why: Callable
    words: tuple[str, ...]
    sweep: bool
    described: str | None = None


KIND: dict[str, Kind] = {
    "highest": Kind(lambda df, p, tol, a: effects.highest(df, p.observable, p.top, alpha=a),
                    _highest, _why_substrates,
                    ("{top} has the highest mean", "{top} above both others (Bonferroni)"), False),
    "order": Kind(lambda df, p, tol, a: effects.order(df, p.observable, p.order, alpha=a),
                  _order, _why_substrates, ("{observable}: means {chain} kPa", "{observable}: {each} kPa"),
                  False),
    "similar": Kind(lambda df, p, tol, a: effects.similar(df, p.observable, p.pair, tol, alpha=a),
                    _similar, _why_substrates,
                    ("{a} vs {b} not significant", "{a} vs {b} not significant and powered"), False),
    "slope": Kind(lambda df, p, tol, a: effects.slope(df, p.observable, p.x, alpha=a),
                  _slope, _why_sweep, ("{observable} rises with {x}",
                                       "{observable} slope on {x} > 0, significant"), True),
    "flat": Kind(lambda df, p, tol, a: effects.flat(df, p.observable, p.x, tol, alpha=a),
                 _flat, _why_sweep, ("{observable} differences not significant",
                                     "{observable} not significant and powered"), True),
    "attached_slope": Kind(None, _attached_slope, _why_sweep,
                           ("{observable} rises with {x} where no cell detaches",), True),
    "detachment": Kind(None, _detachment, _why_detachment,
                       ("detached % rises with {x} and runs with detachment have less {observable}",
                        "detached % slope > 0 and less {observable} with detachment (p < alpha)"),
                       True, "detached_pct"),
}


def describe(df: pd.DataFrame | None, p: ClaimPart) -> str | None:
    """Our means of the part's column (mean +- sd (n) per substrate, or at the sweep's first and
    last level); None where the table or the column is absent."""
    kind = KIND[p.kind]
    col = kind.described or p.observable
    if df is None or df.empty or col not in df:
        return None
    if not kind.sweep:
        return describe_levels(df, "substrate", col, SUBSTRATES, p.fmt)
    levels = sorted(df[p.x].unique())
    return describe_levels(df, p.x, col, [levels[0], levels[-1]], p.fmt)


def margin(part: ClaimPart | str, tables: Mapping[str, pd.DataFrame], tolerance: float = 1.0,
           alpha: float | None = None) -> float:
    """The margin of one claim part (a ``claims.definitions.ClaimPart`` or its name, as config
    calibration.loss.claims lists them) on tables = experiment (the part's scene) -> summary
    table; with `alpha`, its lower confidence bound (``claims.margins``)."""
    p = claim_part(part) if isinstance(part, str) else part
    df = tables[p.experiment]
    if p.observable not in df:          # no run of the scene measured it (all unstable)
        return float("nan")
    kind = KIND.get(p.kind)
    if kind is None or kind.margin is None:
        raise ValueError(f"margin kind {p.kind!r}: expected one of {', '.join(KINDS)}")
    return kind.margin(df, p, tolerance, alpha)
