"""Claims 1-6 on the 16 h summaries (``verdicts``): the substrates' orders and similarities of
leader %, area, velocities and cell count (1-4, their parts from ``definitions``), and the Fmax
and Fcable sweeps (5, 6)."""

from __future__ import annotations

from itertools import combinations

import numpy as np
import pandas as pd

from .. import stats
from .definitions import claim_part, parts_of
from .evidence import (
    STRICT,
    SUBSTRATES,
    WORDED,
)
from .evidence import Tests as _Tests
from .evidence import claim_row as _claim_row
from .evidence import constant_or_absent as _constant_or_absent
from .evidence import describe_levels as _describe
from .evidence import kpa as _kpa
from .evidence import level_values as _values
from .evidence import pairs_part as _pairs_part
from .evidence import part_row as _part
from .evidence import untestable as _untestable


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
