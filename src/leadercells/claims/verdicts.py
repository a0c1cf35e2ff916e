"""The paper's claims 1-11, each read two ways on our tables (docs/reproduction.md).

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
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations
from typing import Sequence

import numpy as np
import pandas as pd

from .. import stats
from ..measure.events.aggregate import event_table
from .definitions import claim_part, parts_of
from .inputs import ClaimInputs

REPRODUCED, PARTLY, NOT, NOT_TESTABLE = "reproduced", "partly", "not reproduced", "not testable"
WORDED, STRICT, UNMATCHED = "as worded", "strict", "unmatched"
SUBSTRATES = ("9.4kPa", "21kPa", "33kPa")

PAPER = {
    1: "Leader % at 16 h is highest on 21 kPa; 9.4 and 33 kPa do not differ significantly",
    2: "Normalised area at 16 h is greatest on 33 kPa; 9.4 and 21 kPa are similar",
    3: "Radial and PIV velocities 50-100 um behind the border are highest on 33 kPa, lowest on 9.4 kPa",
    4: "Cell count at 16 h is highest on 21 kPa",
    5: "Fmax 1600-2500 (Fcable 800, 33 kPa): leader % rises with Fmax where no cell detaches and falls "
       "at high Fmax through detachment, differences not significant; higher Fmax gives faster expansion",
    6: "Fcable 100-900 (Fmax 1900, 33 kPa): no significant change in leader %",
    7: "Leader trajectories are straighter on 9.4 and 33 kPa than on 21 kPa; most leaders were border cells",
    8: "Followers within 100 um are ordered up to 120 min before a leader emerges; ordering highest on "
       "33 kPa, lowest on 9.4 kPa; the interior less ordered than the edge",
    9: "Around a division: small negative divergence before, large positive just after, all substrates",
    10: "Density rises behind a future leader about 2 h before it emerges, all substrates",
    11: "Seeding statistics match Table 1",
}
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


# --------------------------------------------------------------------------------------------
# Parts and verdicts


def _part(claim, part, reading, what, holds, substrate="", estimate=np.nan, ci_low=np.nan,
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


def _claim_row(claim, parts, test, test_strict, ours, detail="", central=(), note="",
               alpha=0.05) -> dict:
    by = {rd: [p for p in parts if p["reading"] == rd] for rd in (WORDED, STRICT, UNMATCHED)}
    notes = [n for n in (note, _fragile(by[WORDED] + by[STRICT], alpha)) if n]
    return {"claim": claim, "paper": PAPER[claim], "verdict": verdict(by[WORDED], central),
            "p": _deciding_p(by[WORDED]), "verdict_strict": verdict(by[STRICT], central),
            "p_strict": _deciding_p(by[STRICT]),
            "verdict_unmatched": verdict(by[UNMATCHED], central) if by[UNMATCHED] else "",
            "test": test, "test_strict": test_strict, "ours": ours, "note": "; ".join(notes),
            "detail": detail}


def _kpa(substrate: str, unit: str = " kPa") -> str:
    """'21kPa' as the claims' texts write it: '21 kPa' (unit '': '21')."""
    return substrate.replace("kPa", unit)


def _untestable(claim, why, test="", test_strict="") -> tuple[dict, list]:
    parts = [_part(claim, "all", rd, why, None) for rd in (WORDED, STRICT)]
    return _claim_row(claim, parts, test, test_strict, "", why, note=why), parts


# --------------------------------------------------------------------------------------------
# Small helpers on summary tables


def _values(df: pd.DataFrame, group: str, level, value: str) -> np.ndarray:
    v = pd.to_numeric(df.loc[df[group].astype(str) == str(level), value], errors="coerce")
    return v.dropna().to_numpy(float)


def _constant_or_absent(df: pd.DataFrame | None, value: str) -> str:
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


def _describe(df, group, value, levels, fmt=".3g") -> str:
    parts = []
    for lv in levels:
        v = _values(df, group, lv, value)
        sd = np.std(v, ddof=1) if len(v) > 1 else float("nan")
        parts.append(f"{lv}: {np.mean(v) if len(v) else float('nan'):{fmt}} +- {sd:{fmt}} (n={len(v)})")
    return "; ".join(parts)


class _Tests:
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


def _pairs_part(claim, part, what, t: "_Tests", pairs, alpha, substrate="") -> list[dict]:
    """A strict part that holds if every (a, b) of ``pairs`` has a above b at the Bonferroni level,
    with one ``reported`` evidence row per pair (its stats row, p and detectable difference)."""
    rows = []
    for a, b in pairs:
        r = t.pair[(a, b)]
        rows.append(_part(claim, f"{part}:{a}>{b}", REPORTED, f"{a} above {b}", t.above(a, b, alpha),
                          a, estimate=r["diff"], p=r["p_bonferroni"],
                          min_detectable=r["min_detectable"], row=r))
    held = all(bool(r["holds"]) for r in rows)
    head = _part(claim, part, STRICT, what, held, substrate,
                 estimate=min(r["estimate"] for r in rows), p=max(r["p"] for r in rows))
    return [head] + rows


# --------------------------------------------------------------------------------------------
# Claims 1-4: the substrates


def _top_and_similar(claim, inp, what):
    """A claim of a ``highest`` part and a ``similar`` part (claim{N}_top, claim{N}_similar of
    ``claims.definitions``) on one observable of the substrates."""
    hi, lk = claim_part(f"claim{claim}_top"), claim_part(f"claim{claim}_similar")
    assert (hi.kind, lk.kind, hi.experiment) == ("highest", "similar", "substrates")
    assert hi.observable == lk.observable
    value, top, similar = hi.observable, hi.top, lk.pair
    subs, alpha = getattr(inp, hi.experiment), inp.alpha
    test = (f"{what}: mean highest on {top}; {similar[0]} vs {similar[1]} Bonferroni t-test "
            f"p >= {alpha}")
    test_s = (f"{top} above both others (Bonferroni p < {alpha}); {similar[0]} vs {similar[1]} "
              f"p >= {alpha} and its 80 % power detectable difference <= the smaller difference "
              f"between {top} and the others")
    why = inp.missing.get(hi.experiment) or _constant_or_absent(subs, value)
    if why:
        return _untestable(claim, why, test, test_s)
    levels = [s for s in SUBSTRATES if len(_values(subs, "substrate", s, value))]
    if len(levels) < 3:
        return _untestable(claim, "fewer than three substrates", test, test_s)
    t = _Tests(subs, "substrate", value, alpha, inp.blocks.get(hi.experiment))
    others = [s for s in levels if s != top]
    is_top = all(t.means[top] > t.means[o] for o in others)
    sim = t.pair[tuple(similar)]
    effect = min(abs(t.pair[(top, o)]["diff"]) for o in others)
    parts = [_part(claim, hi.part, WORDED, f"{top} has the highest mean", is_top, top,
                   estimate=min(t.pair[(top, o)]["diff"] for o in others))]
    parts.append(_part(claim, lk.part, WORDED, f"{similar[0]} vs {similar[1]} not significant",
                       sim["p_bonferroni"] >= alpha, estimate=sim["diff"], p=sim["p_bonferroni"],
                       row=sim))
    parts += _pairs_part(claim, hi.part, f"{top} above both others (Bonferroni)", t,
                         [(top, o) for o in others], alpha, top)
    parts.append(_part(claim, lk.part, STRICT, f"{similar[0]} vs {similar[1]} not significant and "
                       "powered", sim["p_bonferroni"] >= alpha and sim["min_detectable"] <= effect,
                       estimate=sim["diff"], p=sim["p_bonferroni"],
                       min_detectable=sim["min_detectable"], reference=effect, row=sim))
    ours = _describe(subs, "substrate", value, levels)
    detail = (f"{top} highest: {is_top}; {similar[0]} vs {similar[1]}: p_bonf = "
              f"{sim['p_bonferroni']:.3g}, detectable difference {sim['min_detectable']:.3g} "
              f"against effect {effect:.3g}")
    return _claim_row(claim, parts, test, test_s, ours, detail, alpha=alpha), parts


def claim_1(inp):
    return _top_and_similar(1, inp, "leader % of border cells")


def claim_2(inp):
    return _top_and_similar(2, inp, "normalised area")


def claim_3(inp):
    """Every ``order`` part of claim 3 (``claims.definitions``): one per velocity."""
    alpha, claim = inp.alpha, 3
    test = "per velocity (radial, PIV): means ordered 33 > 21 > 9.4 kPa"
    test_s = f"per velocity: 33 > 21, 33 > 9.4 and 21 > 9.4 kPa, each Bonferroni p < {alpha}"
    parts, ours = [], []
    for d in parts_of(claim):
        assert d.kind == "order"
        value, subs = d.observable, getattr(inp, d.experiment)
        why = inp.missing.get(d.experiment) or _constant_or_absent(subs, value)
        if why:
            parts += [_part(claim, d.part, rd, why, None) for rd in (WORDED, STRICT)]
            continue
        t = _Tests(subs, "substrate", value, alpha, inp.blocks.get(d.experiment))
        m = t.means
        ordered = all(m[a] > m[b] for a, b in zip(d.order, d.order[1:]))
        pairs = list(combinations(d.order, 2))
        chain = " > ".join(_kpa(s, "") for s in d.order)
        each = ", ".join(f"{_kpa(a, '')} > {_kpa(b, '')}" for a, b in pairs[:-1])
        each += f" and {_kpa(pairs[-1][0], '')} > {_kpa(pairs[-1][1], '')}"
        parts.append(_part(claim, d.part, WORDED, f"{value}: means {chain} kPa", ordered,
                           p=t.anova["p"], row=t.anova))
        parts += _pairs_part(claim, d.part, f"{value}: {each} kPa", t, pairs, alpha)
        ours.append(f"{value}: {_describe(subs, 'substrate', value, SUBSTRATES)}")
    held = {rd: sum(bool(p["holds"]) for p in parts if p["reading"] == rd and not pd.isna(p["holds"]))
            for rd in (WORDED, STRICT)}
    return _claim_row(claim, parts, test, test_s, " | ".join(ours),
                      f"velocities ordered: {held[WORDED]} of 2; with every pair significant: "
                      f"{held[STRICT]} of 2", alpha=alpha), parts


def claim_4(inp):
    (d,) = parts_of(4)
    assert d.kind == "highest"
    subs, alpha, claim, value, top = getattr(inp, d.experiment), inp.alpha, 4, d.observable, d.top
    test = f"mean cell count highest on {_kpa(top)}"
    test_s = f"{_kpa(top)} above both others, Bonferroni p < {alpha}"
    why = inp.missing.get(d.experiment) or _constant_or_absent(subs, value)
    if why:
        return _untestable(claim, why, test, test_s)
    t = _Tests(subs, "substrate", value, alpha, inp.blocks.get(d.experiment))
    others = [s for s in SUBSTRATES if s != top]
    parts = [_part(claim, d.part, WORDED, f"{_kpa(top)} has the highest mean",
                   all(t.means[top] > t.means[o] for o in others), top, p=t.anova["p"],
                   row=t.anova)]
    parts += _pairs_part(claim, d.part, f"{_kpa(top)} above both others", t,
                         [(top, o) for o in others], alpha, top)
    return _claim_row(claim, parts, test, test_s, _describe(subs, "substrate", value, SUBSTRATES, ".4g"),
                      alpha=alpha), parts


# --------------------------------------------------------------------------------------------
# Claims 5-6: the sweeps


def substrate_leader_effect(subs: pd.DataFrame | None) -> float:
    """The reference effect of the 'no change' claims: the largest difference of substrate means
    of leader % (the effect the paper calls significant in claim 1: claim1_top's observable)."""
    value = claim_part("claim1_top").observable
    if subs is None or value not in subs:
        return float("nan")
    m = [np.mean(_values(subs, "substrate", s, value)) for s in SUBSTRATES
         if len(_values(subs, "substrate", s, value))]
    return float(max(m) - min(m)) if len(m) > 1 else float("nan")


def claim_5(inp):
    """The parts claim5_flat (leader %) and claim5_area (the area's slope) of
    ``claims.definitions``, with two parts of this claim alone: leader % rising over the runs
    without detachment, and detachment at high Fmax."""
    flat, area_p = claim_part("claim5_flat"), claim_part("claim5_area")
    assert (flat.kind, area_p.kind, flat.experiment, flat.x) == ("flat", "slope", area_p.experiment, area_p.x)
    df, alpha, claim, key = getattr(inp, flat.experiment), inp.alpha, 5, flat.x
    lead, grow = flat.observable, area_p.observable
    block = inp.blocks.get(flat.experiment)
    test = (f"leader % on Fmax over the runs without detachment: slope > 0; leader % ANOVA over the "
            f"levels p >= {alpha}; area on Fmax: slope > 0; where cells detach (detached % rising "
            "with Fmax) the runs with detachment have fewer leaders than the others of their levels")
    test_s = (f"leader % ANOVA p >= {alpha} and its detectable difference <= the substrate effect on "
              f"leader %; area slope > 0 with p < {alpha}; detached % slope > 0 with p < {alpha} and "
              f"fewer leaders in runs with detachment (t-test p < {alpha})")
    why = inp.missing.get(flat.experiment) or _constant_or_absent(df, lead)
    if why:
        return _untestable(claim, why, test, test_s)
    df = df.assign(**{key: pd.to_numeric(df[key])})
    ref = substrate_leader_effect(inp.substrates)
    t = _Tests(df, key, lead, alpha, block)
    a = t.anova
    det = pd.to_numeric(df["detached_pct"], errors="coerce") if "detached_pct" in df else None
    calm = df[det == 0] if det is not None else df
    rise = stats.trend(calm, key, lead, block=None, alpha=alpha)
    area = stats.trend(df, key, grow, block=block, alpha=alpha)
    parts = [
        _part(claim, "rises", WORDED, "leader % rises with Fmax where no cell detaches",
              rise["slope"] > 0 if np.isfinite(rise["slope"]) else None, estimate=rise["slope"],
              ci_low=rise["ci_low"], ci_high=rise["ci_high"], n=rise["n"]),
        _part(claim, flat.part, WORDED, "leader % differences not significant (ANOVA)",
              a["p"] >= alpha if np.isfinite(a["p"]) else None, p=a["p"], row=a),
        _part(claim, area_p.part, WORDED, "area rises with Fmax", area["slope"] > 0,
              estimate=area["slope"], ci_low=area["ci_low"], ci_high=area["ci_high"], n=area["n"]),
        _part(claim, flat.part, STRICT, "leader % not significant and powered",
              (a["p"] >= alpha and a["min_detectable"] <= ref) if np.isfinite(a["p"]) else None,
              p=a["p"], min_detectable=a["min_detectable"], reference=ref, row=a),
        _part(claim, area_p.part, STRICT, "area slope on Fmax > 0, significant",
              area["slope"] > 0 and area["p"] < alpha, estimate=area["slope"], p=area["p"],
              ci_low=area["ci_low"], ci_high=area["ci_high"], n=area["n"]),
    ]
    # detachment at high Fmax: testable only if some run detaches
    why_det = _constant_or_absent(df, "detached_pct")
    if why_det:
        note = f"detachment not testable: {why_det}"
        parts += [_part(claim, "detachment", rd, note, None) for rd in (WORDED, STRICT)]
    else:
        note = ""
        dtrend = stats.trend(df, key, "detached_pct", block=block, alpha=alpha)
        levels = df.loc[det > 0, key].unique()
        at = df[df[key].isin(levels)].assign(detached=np.where(det[df[key].isin(levels)] > 0,
                                                               "detached", "attached"))
        lower = (at.loc[at.detached == "detached", lead].mean()
                 < at.loc[at.detached == "attached", lead].mean())
        if (at.detached == "attached").any():
            tt = _Tests(at, "detached", lead, alpha)
            r = tt.pair[("detached", "attached")]
        else:
            r = {"p_bonferroni": np.nan, "diff": np.nan, "min_detectable": np.nan}
        lo_d, hi_d = stats.t_interval(r["diff"], r.get("statistic", np.nan), r.get("df", np.nan))
        parts += [
            _part(claim, "detachment", WORDED, "detached % rises with Fmax and runs with detachment "
                  "have fewer leaders", dtrend["slope"] > 0 and bool(lower),
                  estimate=r["diff"], ci_low=lo_d, ci_high=hi_d, n=int((det > 0).sum())),
            _part(claim, "detachment", STRICT, "detached % slope > 0 (p < alpha) and fewer leaders "
                  "with detachment (p < alpha)", dtrend["slope"] > 0 and dtrend["p"] < alpha
                  and r["diff"] < 0 and r["p_bonferroni"] < alpha,
                  estimate=r["diff"], ci_low=lo_d, ci_high=hi_d, p=max(dtrend["p"], r["p_bonferroni"])
                  if np.isfinite(r["p_bonferroni"]) else np.nan, n=int((det > 0).sum())),
        ]
    lo, hi = sorted(df[key].unique())[0], sorted(df[key].unique())[-1]
    ours = (f"leader %: {_describe(df, key, lead, [lo, hi])}; area: "
            f"{_describe(df, key, grow, [lo, hi])}; detached %: "
            f"{_describe(df, key, 'detached_pct', [lo, hi]) if det is not None else 'n/a'}")
    detail = (f"leader % slope without detachment {rise['slope']:.3g} per um/h^2 (n={rise['n']}); "
              f"ANOVA p = {a['p']:.3g}{_detectable(a, ref)}; area slope {area['slope']:.3g}, "
              f"p = {area['p']:.3g}")
    return _claim_row(claim, parts, test, test_s, ours, detail, central=(flat.part,),
                      note=note, alpha=alpha), parts


def claim_6(inp):
    (d,) = parts_of(6)
    assert d.kind == "flat"
    df, alpha, claim, key, value = getattr(inp, d.experiment), inp.alpha, 6, d.x, d.observable
    test = f"leader % ANOVA over the Fcable levels p >= {alpha}"
    test_s = test + " and its detectable difference <= the substrate effect on leader %"
    why = inp.missing.get(d.experiment) or _constant_or_absent(df, value)
    if why:
        return _untestable(claim, why, test, test_s)
    df = df.assign(**{key: pd.to_numeric(df[key])})
    ref = substrate_leader_effect(inp.substrates)
    a = _Tests(df, key, value, alpha, inp.blocks.get(d.experiment)).anova
    ok = a["p"] >= alpha if np.isfinite(a["p"]) else None
    parts = [_part(claim, d.part, WORDED, "leader % differences not significant", ok, p=a["p"],
                   row=a),
             _part(claim, d.part, STRICT, "not significant and powered",
                   None if ok is None else ok and a["min_detectable"] <= ref, p=a["p"],
                   min_detectable=a["min_detectable"], reference=ref, row=a)]
    lo, hi = sorted(df[key].unique())[0], sorted(df[key].unique())[-1]
    return _claim_row(claim, parts, test, test_s, _describe(df, key, value, [lo, hi]),
                      f"ANOVA p = {a['p']:.3g}{_detectable(a, ref)}", alpha=alpha), parts


def _detectable(row, ref) -> str:
    """', detectable difference D against REF' for a test that did not reject (leadercells.stats gives
    the detectable difference only there: a rejecting test needs none)."""
    d = row.get("min_detectable", np.nan)
    return f", detectable difference {d:.3g} against {ref:.3g}" if np.isfinite(d) else ""


# --------------------------------------------------------------------------------------------
# Claims 7-10: events


def claim_7(inp):
    on, alpha, claim = inp.onsets, inp.alpha, 7
    test = "mean of the per-run median tortuosity highest on 21 kPa; over half the onsets border-origin"
    test_s = (f"21 kPa above 9.4 and 33 kPa (Bonferroni t-tests over runs, p < {alpha}); per-run "
              f"border-origin fraction > 0.5 (one-sided one-sample t-test over runs, p < {alpha})")
    why = inp.missing.get("substrates") or ("no leader onsets" if on is None or on.empty else "")
    if why:
        return _untestable(claim, why, test, test_s)
    per_run = on.groupby(["substrate", "run"]).agg(
        tortuosity=("tortuosity", "median"),
        border=("origin", lambda s: float(np.mean(s == "border")))).reset_index()
    frac = per_run["border"].to_numpy(float)
    pooled = float(np.mean(on["origin"] == "border"))
    one = stats.one_sample(frac, 0.5, alternative="greater", alpha=alpha)
    # every run with the same fraction above 0.5: no spread to test, and none needed
    certain = one["n"] >= 2 and one["sd"] == 0
    parts = [_part(claim, "border", WORDED, "over half the leaders were border cells", pooled > 0.5,
                   estimate=pooled, n=len(on)),
             _part(claim, "border", STRICT, "per-run border-origin fraction above 0.5",
                   one["mean"] > 0.5 and (one["p"] < alpha or certain), estimate=one["mean"], p=one["p"],
                   ci_low=one["ci_low"], ci_high=one["ci_high"], min_detectable=one["min_detectable"],
                   n=one["n"])]
    have = [s for s in SUBSTRATES if (per_run["substrate"] == s).any()]
    if len(have) == 3 and _constant_or_absent(per_run, "tortuosity") == "":
        t = _Tests(per_run, "substrate", "tortuosity", alpha)
        parts.insert(0, _part(claim, "straighter", WORDED, "21 kPa most tortuous (means)",
                              all(t.means["21kPa"] > t.means[o] for o in ("9.4kPa", "33kPa")),
                              "21kPa", p=t.anova["p"], row=t.anova))
        parts += _pairs_part(claim, "straighter", "21 kPa more tortuous than both others", t,
                             [("21kPa", o) for o in ("9.4kPa", "33kPa")], alpha, "21kPa")
    else:
        parts += [_part(claim, "straighter", rd, "onsets on fewer than three substrates", None)
                  for rd in (WORDED, STRICT)]
    ours = (f"median tortuosity per run: {_describe(per_run, 'substrate', 'tortuosity', SUBSTRATES)}; "
            f"border-origin {100 * pooled:.0f} % of {len(on)} onsets (per run {one['mean']:.2f}, "
            f"{one['n']} runs)")
    return _claim_row(claim, parts, test, test_s, ours, alpha=alpha), parts


def _events(inp, quantities=EVENT_QUANTITIES) -> pd.DataFrame:
    pr = inp.per_run
    if pr is None or pr.empty:
        return pd.DataFrame()
    pr = pr[pr["quantity"].isin(quantities)]
    return event_table(pr, inp.n_boot, inp.boot_seed)


def _rows(et, event, quantity, controls=None):
    e = et[(et["event"] == event) & (et["quantity"] == quantity)]
    return e if controls is None else e[e["controls"] == controls]


def _ci(r) -> str:
    r = r._asdict() if hasattr(r, "_asdict") else r
    return (f"{r['difference']:.3g} [{r['ci_low']:.3g}, {r['ci_high']:.3g}] (events "
            f"{int(r['n_events'])}, runs {int(r['n_runs'])})")


def _interval_part(claim, part, reading, what, r, sign, event_only=False):
    """A part decided by a bootstrap interval: sign +1 above 0, -1 below 0."""
    est, lo, hi = ((r["event_mean"], np.nan, np.nan) if event_only
                   else (r["difference"], r["ci_low"], r["ci_high"]))
    if event_only:
        holds = np.isfinite(est) and sign * est > 0
    else:
        holds = np.isfinite(lo) and (lo > 0 if sign > 0 else hi < 0)
    return _part(claim, part, reading, what, holds if np.isfinite(est) else None, r["substrate"],
                 estimate=est, ci_low=lo, ci_high=hi, n=r["n_events"])


def claim_8(inp, et):
    claim, alpha = 8, inp.alpha
    test = ("event order within 100 um > 0 at every onset lag before 0, every substrate; sheet-wide "
            "order (per-run means) ranked 33 > 21 > 9.4 kPa; edge above deep interior on every substrate")
    test_s = (f"event minus matched control at the earliest lag, 95 % run-bootstrap interval above 0 "
              f"on every substrate; sheet-wide ranking with 33 > 21 and 21 > 9.4 kPa Bonferroni "
              f"p < {alpha}; edge minus deep interior per run, one-sided t-test p < {alpha}/3 per "
              "substrate")
    e = _rows(et, "onset", "order_100um") if len(et) else et
    if inp.missing.get("substrates") or e is None or e.empty:
        return _untestable(claim, inp.missing.get("substrates") or "no onsets", test, test_s)
    parts = []
    first = e["lag_min"].min()
    for s in SUBSTRATES:
        es = e[(e["substrate"] == s) & (e["controls"] == "matched")]
        before = es[es["lag_min"] < 0]
        if before.empty:
            parts.append(_part(claim, "ordered", WORDED, "no onsets", None, s))
            continue
        parts.append(_part(claim, "ordered", WORDED, "event order > 0 at every lag before onset",
                           bool((before["event_mean"] > 0).all()), s,
                           estimate=float(before["event_mean"].min()), n=int(before["n_events"].min())))
        for ctrl, rd in (("matched", STRICT), ("control", UNMATCHED)):
            r = e[(e["substrate"] == s) & (e["controls"] == ctrl) & (e["lag_min"] == first)]
            if len(r):
                parts.append(_interval_part(claim, "ordered", rd, f"event - {ctrl} at {first:g} min",
                                            r.iloc[0], +1))
    reg = inp.regions
    ranking = {}
    if reg is not None and len(reg) and set(SUBSTRATES) <= set(reg["substrate"]):
        for region in ("order_sheet", "order_edge", "order_deep"):
            if _constant_or_absent(reg, region):
                continue
            t = _Tests(reg, "substrate", region, alpha)
            ranking[region] = t
        if "order_sheet" in ranking:
            t = ranking["order_sheet"]
            m = t.means
            parts.append(_part(claim, "ranking", WORDED, "sheet-wide order 33 > 21 > 9.4 kPa (means)",
                               m["33kPa"] > m["21kPa"] > m["9.4kPa"], p=t.anova["p"], row=t.anova))
            parts += _pairs_part(claim, "ranking", "sheet-wide order 33 > 21 > 9.4 kPa", t,
                                 [("33kPa", "21kPa"), ("21kPa", "9.4kPa")], alpha)
        for region in ("order_edge", "order_deep"):     # reported, not deciding
            if region in ranking:
                t = ranking[region]
                for a, b in (("33kPa", "21kPa"), ("21kPa", "9.4kPa")):
                    r = t.pair[(a, b)]
                    parts.append(_part(claim, f"ranking_{region}:{a}>{b}", REPORTED,
                                       f"{region} {a} above {b}", r["diff"] > 0, a,
                                       estimate=r["diff"], p=r["p_bonferroni"],
                                       min_detectable=r["min_detectable"], row=r))
        for s in SUBSTRATES:
            g = reg[reg["substrate"] == s]
            d = (g["order_edge"] - g["order_deep"]).to_numpy(float)
            one = stats.one_sample(d, 0.0, alternative="greater", alpha=alpha / 3)
            parts.append(_part(claim, "edge>interior", WORDED, "edge above deep interior (mean over runs)",
                               one["mean"] > 0 if np.isfinite(one["mean"]) else None, s,
                               estimate=one["mean"], ci_low=one["ci_low"], ci_high=one["ci_high"],
                               n=one["n"]))
            parts.append(_part(claim, "edge>interior", STRICT, "edge above deep interior, paired over runs",
                               (one["mean"] > 0 and one["p"] < alpha / 3) if np.isfinite(one["mean"]) else None,
                               s, estimate=one["mean"], p=one["p"], ci_low=one["ci_low"],
                               ci_high=one["ci_high"], min_detectable=one["min_detectable"],
                               n=one["n"]))
    else:
        parts += [_part(claim, p, rd, "no order_regions table", None)
                  for p in ("ranking", "edge>interior") for rd in (WORDED, STRICT)]
    far = e[(e["lag_min"] == first)]
    ours = "; ".join(f"{r.substrate} {r.controls} at {int(first)} min: {_ci(r)}"
                     for r in far.itertuples())
    rank_txt = "; ".join(
        f"{region}: " + ", ".join(f"{s} {t.means[s]:.3f}" for s in SUBSTRATES)
        for region, t in ranking.items())
    return _claim_row(claim, parts, test, test_s, ours, f"per-run means by region: {rank_txt}",
                      alpha=alpha), parts


def claim_9(inp, et):
    claim = 9
    test = ("event divergence at the site (grid field): mean < 0 at every lag before the division "
            "and > 0 after, larger after, on every substrate")
    test_s = ("grid-free divergence (cells within flow_radius) event minus density-matched control: "
              "95 % run-bootstrap interval below 0 at every lag before, above 0 after, every substrate")
    if inp.missing.get("substrates") or not len(et) or _rows(et, "division", "divergence_site").empty:
        return _untestable(claim, inp.missing.get("substrates") or "no divisions", test, test_s)
    parts = []
    grid = _rows(et, "division", "divergence_site", "matched")
    for s in SUBSTRATES:
        g = grid[grid["substrate"] == s]
        if g.empty:
            parts.append(_part(claim, "before", WORDED, "no divisions", None, s))
            continue
        b, a = g[g["lag_min"] < 0], g[g["lag_min"] > 0]
        parts.append(_part(claim, "before", WORDED, "event divergence < 0 at every lag before",
                           bool((b["event_mean"] < 0).all()), s,
                           estimate=float(b["event_mean"].max()), n=int(b["n_events"].min())))
        parts.append(_part(claim, "after", WORDED, "event divergence > 0 after, larger than before",
                           bool((a["event_mean"] > 0).all() and a["event_mean"].abs().max()
                                > b["event_mean"].abs().max()), s,
                           estimate=float(a["event_mean"].min()), n=int(a["n_events"].min())))
        for ctrl, rd in (("matched", STRICT), ("control", UNMATCHED)):
            c = _rows(et, "division", "divergence_cells", ctrl)
            c = c[c["substrate"] == s]
            for r in c.itertuples():
                r = r._asdict()
                parts.append(_interval_part(claim, "before" if r["lag_min"] < 0 else "after", rd,
                                            f"grid-free event - {ctrl} at {r['lag_min']:+g} min", r,
                                            -1 if r["lag_min"] < 0 else +1))
    chance = []
    for q in ("divergence_site", "divergence_cells"):
        c = _rows(et, "division", q, "matched")
        b = c[c["lag_min"] < 0]
        for s in SUBSTRATES:
            x = b[b["substrate"] == s]
            if len(x):
                ev_pct = float(np.average(x["event_negative_pct"], weights=x["n_events"]))
                ct_pct = float(np.average(x["control_negative_pct"], weights=x["n_controls"]))
                parts.append(_part(claim, f"single_sample_dip:{q}", REPORTED,
                                   f"% of single {q} samples before division below 0: events "
                                   f"(estimate) against matched controls (reference)", ev_pct > ct_pct,
                                   s, estimate=ev_pct, reference=ct_pct, n=int(x["n_events"].sum())))
                chance.append(f"{s} {q}: {ev_pct:.0f} % of event samples negative, {ct_pct:.0f} % of controls")
    for q in ("dip_site", "dip_cells"):
        c = _rows(et, "division", q, "matched")
        for r in c.itertuples():
            parts.append(_part(claim, f"example_dip:{q}", REPORTED,
                               f"share of single examples negative at every lag before "
                               f"({q}): events (estimate) against matched controls (reference)",
                               r.event_mean > r.control_mean, r.substrate, estimate=r.event_mean,
                               reference=r.control_mean, n=r.n_events))
            chance.append(f"{r.substrate} {q}: {100 * r.event_mean:.0f} % of events dip at every lag "
                          f"before, {100 * r.control_mean:.0f} % of controls")
    cells = _rows(et, "division", "divergence_cells", "matched")
    ours = "; ".join(f"{r.substrate} {int(r.lag_min):+d} min: {_ci(r)}" for r in cells.itertuples())
    return _claim_row(claim, parts, test, test_s, "grid-free, against matched controls: " + ours,
                      "chance of a dip: " + "; ".join(chance), alpha=inp.alpha), parts


def claim_10(inp, et):
    claim = 10
    test = ("followers' density directly behind the future leader (strip along the inward normal): "
            "event mean change from the earliest onset lag to onset > 0 on every substrate")
    test_s = ("that change, event minus matched control (curvature and radius at the earliest lag): "
              "95 % run-bootstrap interval above 0 on every substrate")
    ch = _rows(et, "onset", "follower_density_change") if len(et) else et
    if inp.missing.get("substrates") or ch is None or ch.empty:
        return _untestable(claim, inp.missing.get("substrates") or "no onsets", test, test_s)
    parts = []
    for s in SUBSTRATES:
        c = ch[ch["substrate"] == s]
        m = c[c["controls"] == "matched"]
        if m.empty:
            parts.append(_part(claim, "rises", WORDED, "no onsets", None, s))
            continue
        parts.append(_interval_part(claim, "rises", WORDED, "event change > 0", m.iloc[0], +1,
                                    event_only=True))
        for ctrl, rd in (("matched", STRICT), ("control", UNMATCHED)):
            r = c[c["controls"] == ctrl]
            if len(r):
                parts.append(_interval_part(claim, "rises", rd, f"change, event - {ctrl}", r.iloc[0], +1))
    for q in ("follower_density_behind", "density_behind"):        # the level at the earliest lag
        e = _rows(et, "onset", q)
        first = e["lag_min"].min() if len(e) else np.nan
        for r in e[e["lag_min"] == first].itertuples():
            r = r._asdict()
            parts.append(_part(claim, f"level:{q}", REPORTED,
                               f"{q} at {first:g} min, event - {r['controls']}",
                               np.isfinite(r["ci_low"]) and r["ci_low"] > 0, r["substrate"],
                               estimate=r["difference"], ci_low=r["ci_low"], ci_high=r["ci_high"],
                               n=r["n_events"]))
    ours = "; ".join(f"{r.substrate} change vs {r.controls}: event {r.event_mean:.3g}, control "
                     f"{r.control_mean:.3g}, difference {_ci(r)}" for r in ch.itertuples())
    lv = _rows(et, "onset", "follower_density_behind")
    lv = lv[lv["lag_min"] == lv["lag_min"].min()] if len(lv) else lv
    detail = "level at the earliest lag: " + "; ".join(
        f"{r.substrate} vs {r.controls} {_ci(r)}" for r in lv.itertuples())
    return _claim_row(claim, parts, test, test_s, ours, detail, alpha=inp.alpha), parts


# --------------------------------------------------------------------------------------------
# Claim 11: seeding


def claim_11(inp, tolerance: float = 0.10):
    claim, t1 = 11, inp.table1
    test = (f"fitted mean and sd of the neighbour distance and sd of the neighbour angle within "
            f"{100 * tolerance:.0f} % of Table 1 on every substrate")
    test_s = test + " (the same test: Table 1 gives no spread to test against)"
    if inp.missing.get("substrates") or t1 is None or t1.empty:
        return _untestable(claim, inp.missing.get("substrates") or "no table1", test, test_s)
    checks = [("distance_mean_um", "distance_mean_paper_um"), ("distance_sd_um", "distance_sd_paper_um"),
              ("angle_sd_deg", "angle_sd_paper_deg")]
    parts, rows = [], []
    for _, r in t1.iterrows():
        errs = [abs(r[a] - r[b]) / r[b] for a, b in checks]
        for rd in (WORDED, STRICT):
            parts.append(_part(claim, "table1", rd, "largest relative error within tolerance",
                               max(errs) <= tolerance, r["substrate"], estimate=max(errs),
                               reference=tolerance, n=r["n_seeds"]))
        rows.append(f"{r['substrate']}: {r['distance_mean_um']:.2f} +- {r['distance_sd_um']:.2f} um "
                    f"(paper {r['distance_mean_paper_um']} +- {r['distance_sd_paper_um']}), angle sd "
                    f"{r['angle_sd_deg']:.1f} (paper {r['angle_sd_paper_deg']}) deg, n={int(r['n_seeds'])}")
    return _claim_row(claim, parts, test, test_s, "; ".join(rows),
                      note="from every seed of table1.csv (not re-evaluated on a subset of seeds)"), parts


# --------------------------------------------------------------------------------------------
# The entry point


def _by_seed(df, seeds):
    if df is None or seeds is None or "seed" not in df:
        return df
    return df[df["seed"].isin(set(seeds))]


ALL_CLAIMS = tuple(range(1, 12))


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
    wanted = list(claims) if claims is not None else list(ALL_CLAIMS)
    et = _events(inp) if any(c in wanted for c in (8, 9, 10)) else pd.DataFrame()
    makers = {1: claim_1, 2: claim_2, 3: claim_3, 4: claim_4, 5: claim_5, 6: claim_6, 7: claim_7,
              8: lambda i: claim_8(i, et), 9: lambda i: claim_9(i, et), 10: lambda i: claim_10(i, et),
              11: claim_11}
    rows, evidence = [], []
    for c in wanted:
        row, parts = makers[c](inp)
        rows.append(row)
        evidence += parts
    return Verdicts(pd.DataFrame(rows, columns=CLAIM_COLUMNS),
                    pd.DataFrame(evidence, columns=EVIDENCE_COLUMNS))
