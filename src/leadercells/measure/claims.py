"""The paper's claims 1-11, each decided by a stated test on our runs (docs/reproduction.md).

Every function takes plain tables (the workflow's summary.csv, table1.csv, events.csv and
leader_onsets.csv as pandas DataFrames) and returns one row per claim:

    claim (int), paper (the claim in words), ours (means, sd and n as text), test (the test in
    words), p (the deciding p-value, NaN where an interval decides), verdict (reproduced | partly |
    not reproduced), detail (what decided the verdict).

A "not significantly different" is counted as reproduced only where the test could have seen an
effect of the size the paper reports elsewhere: the smallest difference detectable at 80 % power
(two-sided two-sample t-test at the Bonferroni-corrected level, pooled sd) must not exceed the
reference effect named in each claim. Runs are independent here (each run has its own streams),
so the tests are unpaired.
"""

from __future__ import annotations

import itertools
import math
from typing import Mapping, Sequence

import numpy as np
import pandas as pd
from scipy import stats as sps

from .stats import detectable_ttest

REPRODUCED, PARTLY, NOT = "reproduced", "partly", "not reproduced"
SUBSTRATES = ("9.4kPa", "21kPa", "33kPa")

PAPER = {
    1: "Leader % at 16 h is highest on 21 kPa; 9.4 and 33 kPa do not differ significantly",
    2: "Normalised area at 16 h is greatest on 33 kPa; 9.4 and 21 kPa are similar",
    3: "Radial and PIV velocities 50-100 um behind the border are highest on 33 kPa, lowest on 9.4 kPa",
    4: "Cell count at 16 h is highest on 21 kPa",
    5: "Fmax 1600-2500 (Fcable 800, 33 kPa): leader % rises with Fmax, differences not significant; "
       "higher Fmax gives faster expansion",
    6: "Fcable 100-900 (Fmax 1900, 33 kPa): no significant change in leader %",
    7: "Leader trajectories are straighter on 9.4 and 33 kPa than on 21 kPa; most leaders were border cells",
    8: "Followers within 100 um are ordered up to 120 min before a leader emerges; ordering highest on "
       "33 kPa, lowest on 9.4 kPa; the interior less ordered than the edge",
    9: "Around a division: small negative divergence before, large positive just after, all substrates",
    10: "Density rises behind a future leader about 2 h before it emerges, all substrates",
    11: "Seeding statistics match Table 1",
}


# --------------------------------------------------------------------------------------------
# Small tests


def _values(df: pd.DataFrame, group: str, level, value: str) -> np.ndarray:
    v = pd.to_numeric(df.loc[df[group].astype(str) == str(level), value], errors="coerce")
    return v.dropna().to_numpy(float)


def _ttest(a: np.ndarray, b: np.ndarray) -> float:
    """Two-sided two-sample Student t-test p (pooled variance, as the sweep statistics use)."""
    if len(a) < 2 or len(b) < 2:
        return float("nan")
    if np.ptp(np.r_[a, b]) == 0:
        return 1.0
    return float(sps.ttest_ind(a, b).pvalue)


def detectable_difference(a: np.ndarray, b: np.ndarray, alpha: float, power: float = 0.8) -> float:
    """Smallest difference of means a two-sample t-test at `alpha` detects with `power`.

    `measure.stats.detectable_ttest` for the two group sizes and their pooled sd.
    """
    na, nb = len(a), len(b)
    if na < 2 or nb < 2:
        return float("nan")
    sd = math.sqrt(((na - 1) * np.var(a, ddof=1) + (nb - 1) * np.var(b, ddof=1)) / (na + nb - 2))
    return detectable_ttest(na, nb, sd, alpha, power)


def _anova(df: pd.DataFrame, group: str, value: str, levels: Sequence) -> float:
    groups = [_values(df, group, lv, value) for lv in levels]
    groups = [g for g in groups if len(g)]
    if len(groups) < 2 or any(len(g) < 2 for g in groups):
        return float("nan")
    if np.ptp(np.concatenate(groups)) == 0:
        return 1.0
    return float(sps.f_oneway(*groups).pvalue)


def _describe(df: pd.DataFrame, group: str, value: str, levels: Sequence, fmt: str = ".3g") -> str:
    parts = []
    for lv in levels:
        v = _values(df, group, lv, value)
        sd = np.std(v, ddof=1) if len(v) > 1 else float("nan")
        parts.append(f"{lv}: {np.mean(v) if len(v) else float('nan'):{fmt}} +- {sd:{fmt}} (n={len(v)})")
    return "; ".join(parts)


def _pairs(df, group, value, levels, alpha):
    """Bonferroni-corrected pairwise p and detectable differences, keyed by (a, b)."""
    pairs = list(itertools.combinations(levels, 2))
    m = max(len(pairs), 1)
    out = {}
    for a, b in pairs:
        va, vb = _values(df, group, a, value), _values(df, group, b, value)
        p = _ttest(va, vb)
        out[(a, b)] = out[(b, a)] = {
            "p": min(1.0, p * m) if np.isfinite(p) else p,
            "diff": float(np.mean(va) - np.mean(vb)) if len(va) and len(vb) else float("nan"),
            "mdd": detectable_difference(va, vb, alpha / m),
        }
    return out


def _row(claim, ours, test, p, verdict, detail) -> dict:
    return {"claim": claim, "paper": PAPER[claim], "ours": ours, "test": test, "p": p,
            "verdict": verdict, "detail": detail}


# --------------------------------------------------------------------------------------------
# Claims 1-4: the substrates


def _highest_with_similar(df, value, top, similar, alpha, claim, what):
    """`top` highest (significantly above both others); the `similar` pair not different, powered."""
    levels = [s for s in SUBSTRATES if len(_values(df, "substrate", s, value))]
    ours = _describe(df, "substrate", value, levels)
    test = (f"one-way ANOVA of {what} over substrates; pairwise t-tests, Bonferroni; the "
            f"{similar[0]}-{similar[1]} pair counts as similar only if p >= {alpha} and its 80 % "
            f"power detectable difference <= the smaller difference between {top} and the others")
    if len(levels) < 3:
        return _row(claim, ours, test, float("nan"), NOT, "fewer than three substrates")
    p = _anova(df, "substrate", value, levels)
    pw = _pairs(df, "substrate", value, levels, alpha)
    others = [s for s in levels if s != top]
    means = {s: np.mean(_values(df, "substrate", s, value)) for s in levels}
    is_top = all(means[top] > means[o] for o in others)
    sig_top = all(pw[(top, o)]["p"] < alpha for o in others)
    sim = pw[tuple(similar)]
    effect = min(abs(pw[(top, o)]["diff"]) for o in others)
    similar_ok = sim["p"] >= alpha and sim["mdd"] <= effect
    detail = (f"{top} highest: {is_top}; {top} above both (Bonferroni p < {alpha}): {sig_top}; "
              f"{similar[0]} vs {similar[1]}: p_bonf = {sim['p']:.3g}, detectable difference "
              f"{sim['mdd']:.3g} against effect {effect:.3g}")
    if is_top and sig_top and similar_ok:
        verdict = REPRODUCED
    elif is_top and (sig_top or sim["p"] >= alpha):
        verdict = PARTLY
    else:
        verdict = NOT
    return _row(claim, ours, test, p, verdict, detail)


def claim_1(subs: pd.DataFrame, alpha: float = 0.05) -> dict:
    return _highest_with_similar(subs, "leader_pct_border", "21kPa", ("9.4kPa", "33kPa"), alpha, 1,
                                 "leader % of border cells")


def claim_2(subs: pd.DataFrame, alpha: float = 0.05) -> dict:
    return _highest_with_similar(subs, "normalised_area", "33kPa", ("9.4kPa", "21kPa"), alpha, 2,
                                 "normalised area")


def claim_3(subs: pd.DataFrame, alpha: float = 0.05) -> dict:
    parts, ps, good, order_ok = [], [], 0, 0
    for value in ("radial_velocity", "piv_velocity"):
        m = {s: np.mean(_values(subs, "substrate", s, value)) for s in SUBSTRATES}
        pw = _pairs(subs, "substrate", value, SUBSTRATES, alpha)
        ordered = m["33kPa"] > m["21kPa"] > m["9.4kPa"]
        sig = pw[("33kPa", "9.4kPa")]["p"] < alpha and pw[("33kPa", "21kPa")]["p"] < alpha
        order_ok += ordered
        good += ordered and sig
        ps.append(_anova(subs, "substrate", value, SUBSTRATES))
        parts.append(f"{value}: {_describe(subs, 'substrate', value, SUBSTRATES)}")
    verdict = REPRODUCED if good == 2 else PARTLY if (good or order_ok) else NOT
    detail = f"velocities with 33 > 21 > 9.4 kPa and 33 kPa significantly highest: {good} of 2"
    return _row(3, " | ".join(parts),
                "per velocity: order of means 33 > 21 > 9.4 kPa and 33 kPa above both others "
                f"(Bonferroni t-tests, p < {alpha}); p: the larger of the two ANOVA p", max(ps),
                verdict, detail)


def claim_4(subs: pd.DataFrame, alpha: float = 0.05) -> dict:
    value = "n_cells"
    levels = list(SUBSTRATES)
    pw = _pairs(subs, "substrate", value, levels, alpha)
    m = {s: np.mean(_values(subs, "substrate", s, value)) for s in levels}
    top = all(m["21kPa"] > m[o] for o in ("9.4kPa", "33kPa"))
    sig = all(pw[("21kPa", o)]["p"] < alpha for o in ("9.4kPa", "33kPa"))
    return _row(4, _describe(subs, "substrate", value, levels, ".4g"),
                f"21 kPa above both others, Bonferroni t-tests p < {alpha}",
                _anova(subs, "substrate", value, levels),
                REPRODUCED if top and sig else PARTLY if top else NOT,
                f"21 kPa highest: {top}; significantly: {sig}")


# --------------------------------------------------------------------------------------------
# Claims 5-6: the sweeps


def _ends(df: pd.DataFrame, key: str) -> tuple:
    levels = sorted(pd.to_numeric(df[key]).unique())
    return levels[0], levels[-1], levels


def claim_5(fmax: pd.DataFrame, alpha: float = 0.05, reference_effect: float | None = None) -> dict:
    """Leader % up with Fmax but not significantly (powered), area significantly up."""
    lo, hi, levels = _ends(fmax, "Fmax")
    df = fmax.assign(Fmax=pd.to_numeric(fmax["Fmax"]))
    lead_lo, lead_hi = _values(df, "Fmax", lo, "leader_pct_border"), _values(df, "Fmax", hi, "leader_pct_border")
    area_lo, area_hi = _values(df, "Fmax", lo, "normalised_area"), _values(df, "Fmax", hi, "normalised_area")
    p_lead = _anova(df, "Fmax", "leader_pct_border", levels)
    slope = sps.linregress(df["Fmax"], pd.to_numeric(df["normalised_area"]))
    rises = np.mean(lead_hi) >= np.mean(lead_lo)
    lead_ns = p_lead >= alpha
    mdd = detectable_difference(lead_lo, lead_hi, alpha)
    powered = reference_effect is None or (np.isfinite(mdd) and mdd <= reference_effect)
    faster = slope.slope > 0 and slope.pvalue < alpha
    det = _describe(df, "Fmax", "detached_pct", [lo, hi]) if "detached_pct" in df else "n/a"
    ours = (f"leader %: {_describe(df, 'Fmax', 'leader_pct_border', [lo, hi])}; area: "
            f"{_describe(df, 'Fmax', 'normalised_area', [lo, hi])}; detached %: {det}")
    detail = (f"leader % rises: {rises}; ANOVA p = {p_lead:.3g} (detectable difference "
              f"{mdd:.3g}, reference {reference_effect if reference_effect is not None else 'none'}); "
              f"area slope {slope.slope:.3g} per um/h^2, p = {slope.pvalue:.3g}")
    # The direction of a change that is not significant is not established either way: the
    # verdict needs the non-significant, powered test and the faster expansion; `rises` is reported.
    parts = [lead_ns and powered, faster]
    verdict = REPRODUCED if all(parts) else PARTLY if any(parts) or (lead_ns and faster) else NOT
    return _row(5, ours, "leader %: one-way ANOVA over "
                f"levels p >= {alpha} with 80 % power detectable difference <= the substrate effect "
                f"on leader %; area: linear regression on Fmax, slope > 0 with p < {alpha}",
                p_lead, verdict, detail)


def claim_6(fcable: pd.DataFrame, alpha: float = 0.05, reference_effect: float | None = None) -> dict:
    lo, hi, levels = _ends(fcable, "Fcable")
    df = fcable.assign(Fcable=pd.to_numeric(fcable["Fcable"]))
    p = _anova(df, "Fcable", "leader_pct_border", levels)
    mdd = detectable_difference(_values(df, "Fcable", lo, "leader_pct_border"),
                                _values(df, "Fcable", hi, "leader_pct_border"), alpha)
    powered = reference_effect is None or (np.isfinite(mdd) and mdd <= reference_effect)
    verdict = REPRODUCED if p >= alpha and powered else PARTLY if p >= alpha else NOT
    return _row(6, _describe(df, "Fcable", "leader_pct_border", [lo, hi]),
                f"one-way ANOVA of leader % over Fcable levels, p >= {alpha}, with 80 % power "
                "detectable difference (lowest vs highest level) <= the substrate effect on leader %",
                p, verdict, f"detectable difference {mdd:.3g}, reference "
                f"{reference_effect if reference_effect is not None else 'none'}")


def substrate_leader_effect(subs: pd.DataFrame) -> float:
    """The reference effect for the 'no change' claims: the largest difference of substrate means
    of leader % (the effect the paper calls significant in claim 1)."""
    m = [np.mean(_values(subs, "substrate", s, "leader_pct_border")) for s in SUBSTRATES]
    m = [v for v in m if np.isfinite(v)]
    return float(max(m) - min(m)) if len(m) > 1 else float("nan")


# --------------------------------------------------------------------------------------------
# Claims 7-10: events (leader_onsets.csv, events.csv)


def _ci_text(r) -> str:
    return f"{r['difference']:.3g} [{r['ci_low']:.3g}, {r['ci_high']:.3g}] (events {int(r['n_events'])}, runs {int(r['n_runs'])})"


def claim_7(onsets: pd.DataFrame, alpha: float = 0.05) -> dict:
    """Tortuosity per run (median over its leaders), 21 kPa above 9.4 and 33 kPa; border-origin
    fraction per run > 0.5 (one-sample t-test over runs)."""
    if onsets is None or onsets.empty:
        return _row(7, "no leader onsets", "", float("nan"), NOT, "no onsets")
    per_run = onsets.groupby(["substrate", "run"]).agg(
        tortuosity=("tortuosity", "median"),
        border=("origin", lambda s: float(np.mean(s == "border")))).reset_index()
    pw = _pairs(per_run, "substrate", "tortuosity", SUBSTRATES, alpha)
    m = {s: np.mean(_values(per_run, "substrate", s, "tortuosity")) for s in SUBSTRATES}
    straighter = all(m["21kPa"] > m[o] for o in ("9.4kPa", "33kPa"))
    sig = all(pw[("21kPa", o)]["p"] < alpha for o in ("9.4kPa", "33kPa"))
    frac = per_run["border"].to_numpy(float)
    p_border = float(sps.ttest_1samp(frac, 0.5, alternative="greater").pvalue) if len(frac) > 1 else float("nan")
    most_border = np.mean(frac) > 0.5 and p_border < alpha
    ours = (f"median tortuosity per run: {_describe(per_run, 'substrate', 'tortuosity', SUBSTRATES)}; "
            f"border-origin fraction per run {np.mean(frac):.2f} (runs {len(frac)}, "
            f"onsets {len(onsets)})")
    parts = [straighter and sig, most_border]
    return _row(7, ours, "per-run median tortuosity: 21 kPa above 9.4 and 33 kPa (Bonferroni "
                f"t-tests over runs, p < {alpha}); per-run border-origin fraction > 0.5 (one-sided "
                "one-sample t-test over runs)", p_border,
                REPRODUCED if all(parts) else PARTLY if any(parts) or straighter else NOT,
                f"21 kPa most tortuous: {straighter} (significant: {sig}); most leaders border-origin: "
                f"{most_border}")


def _event_rows(events: pd.DataFrame, event: str, quantity: str) -> pd.DataFrame:
    if events is None or events.empty:
        return pd.DataFrame()
    e = events[(events["event"] == event) & (events["quantity"] == quantity)]
    return e.assign(lag_min=pd.to_numeric(e["lag_min"]))


def _positive(r) -> bool:
    return bool(np.isfinite(r["ci_low"]) and r["ci_low"] > 0)


def _negative(r) -> bool:
    return bool(np.isfinite(r["ci_high"]) and r["ci_high"] < 0)


def claim_8(events: pd.DataFrame) -> dict:
    e = _event_rows(events, "onset", "order_100um")
    if e.empty:
        return _row(8, "no onset maps", "", float("nan"), NOT, "no events")
    far = e[e["lag_min"] == e["lag_min"].min()].set_index("substrate")
    ordered_120 = [s for s in SUBSTRATES if s in far.index and _positive(far.loc[s])]
    m = {s: far.loc[s, "event_mean"] for s in SUBSTRATES if s in far.index}
    ranking = len(m) == 3 and m["33kPa"] > m["21kPa"] > m["9.4kPa"]
    edge, inner = _event_rows(events, "onset", "order_edge"), _event_rows(events, "onset", "order_interior")
    edge_gt = 0
    if not edge.empty and not inner.empty:
        j = edge.merge(inner, on=["substrate", "lag_min"], suffixes=("_e", "_i"))
        edge_gt = int((j["event_mean_e"] > j["event_mean_i"]).sum())
        n_cmp = len(j)
    else:
        n_cmp = 0
    ours = "; ".join(f"{s} at {int(far['lag_min'].iloc[0])} min: event - control {_ci_text(far.loc[s])}"
                     for s in SUBSTRATES if s in far.index)
    parts = [len(ordered_120) == 3, ranking, n_cmp > 0 and edge_gt == n_cmp]
    detail = (f"ordered above control at the earliest lag on {len(ordered_120)} of 3 substrates; "
              f"event-mean ranking 33 > 21 > 9.4 kPa: {ranking}; edge above interior in {edge_gt} of "
              f"{n_cmp} (substrate, lag) maps")
    return _row(8, ours, "order parameter within 100 um, event minus control at the earliest lag "
                "(-120 min): 95 % bootstrap interval over runs above 0 on every substrate; event means "
                "ranked 33 > 21 > 9.4 kPa; edge mean above interior mean at every lag",
                float("nan"), REPRODUCED if all(parts) else PARTLY if any(parts) else NOT, detail)


def claim_9(events: pd.DataFrame) -> dict:
    e = _event_rows(events, "division", "divergence_site")
    if e.empty:
        return _row(9, "no divisions", "", float("nan"), NOT, "no events")
    before, after = e[e["lag_min"] < 0], e[e["lag_min"] > 0]
    neg = sum(_negative(r) for _, r in before.iterrows())
    pos = sum(_positive(r) for _, r in after.iterrows())
    bigger = all(abs(after[after.substrate == s]["event_mean"]).max()
                 > abs(before[before.substrate == s]["event_mean"]).max()
                 for s in SUBSTRATES if s in set(after.substrate) and s in set(before.substrate))
    ours = "; ".join(f"{r.substrate} {int(r.lag_min)} min: {_ci_text(r)}" for _, r in e.iterrows())
    parts = [neg == len(before) and len(before) > 0, pos == len(after) and len(after) > 0, bigger]
    return _row(9, ours, "divergence at the division site, event minus control: 95 % bootstrap "
                "interval over runs below 0 at every lag before, above 0 after, on every substrate; "
                "the after value larger in magnitude", float("nan"),
                REPRODUCED if all(parts) else PARTLY if any(parts[:2]) else NOT,
                f"negative before: {neg} of {len(before)}; positive after: {pos} of {len(after)}; "
                f"after larger: {bigger}")


def claim_10(events: pd.DataFrame) -> dict:
    e = _event_rows(events, "onset", "density_behind")
    if e.empty:
        return _row(10, "no onset maps", "", float("nan"), NOT, "no events")
    far = e[e["lag_min"] == e["lag_min"].min()]
    up = sum(_positive(r) for _, r in far.iterrows())
    ours = "; ".join(f"{r.substrate} {int(r.lag_min)} min: {_ci_text(r)}" for _, r in far.iterrows())
    return _row(10, ours, "relative density in the half disc behind the future leader, event minus "
                "control at -120 min: 95 % bootstrap interval over runs above 0 on every substrate",
                float("nan"), REPRODUCED if up == len(far) == 3 else PARTLY if up else NOT,
                f"above control on {up} of {len(far)} substrates")


# --------------------------------------------------------------------------------------------
# Claim 11: seeding


def claim_11(table1: pd.DataFrame, tolerance: float = 0.10) -> dict:
    """Table 1: neighbour distance mean and sd and angle sd within `tolerance` (relative)."""
    rows, ok = [], 0
    checks = [("distance_mean_um", "distance_mean_paper_um"), ("distance_sd_um", "distance_sd_paper_um"),
              ("angle_sd_deg", "angle_sd_paper_deg")]
    worst = 0.0
    for _, r in table1.iterrows():
        errs = [abs(r[a] - r[b]) / r[b] for a, b in checks]
        worst = max(worst, max(errs))
        ok += all(e <= tolerance for e in errs)
        rows.append(f"{r['substrate']}: {r['distance_mean_um']:.2f} +- {r['distance_sd_um']:.2f} um "
                    f"(paper {r['distance_mean_paper_um']} +- {r['distance_sd_paper_um']}), angle sd "
                    f"{r['angle_sd_deg']:.1f} (paper {r['angle_sd_paper_deg']}) deg, n={int(r['n_seeds'])}")
    n = len(table1)
    return _row(11, "; ".join(rows), f"fitted mean and sd of the neighbour distance and sd of the "
                f"neighbour angle within {100 * tolerance:.0f} % of Table 1 on every substrate",
                float("nan"), REPRODUCED if ok == n and n else PARTLY if ok else NOT,
                f"{ok} of {n} substrates within tolerance; largest relative error {worst:.3f}")


# --------------------------------------------------------------------------------------------
# Tables


def claims_table(subs: pd.DataFrame, fmax: pd.DataFrame | None, fcable: pd.DataFrame | None,
                 table1: pd.DataFrame | None = None, events: pd.DataFrame | None = None,
                 onsets: pd.DataFrame | None = None, alpha: float = 0.05,
                 claims: Sequence[int] | None = None) -> pd.DataFrame:
    """One row per claim (those whose inputs are given, or `claims`)."""
    ref = substrate_leader_effect(subs)
    makers = {
        1: lambda: claim_1(subs, alpha), 2: lambda: claim_2(subs, alpha),
        3: lambda: claim_3(subs, alpha), 4: lambda: claim_4(subs, alpha),
        5: (lambda: claim_5(fmax, alpha, ref)) if fmax is not None else None,
        6: (lambda: claim_6(fcable, alpha, ref)) if fcable is not None else None,
        7: (lambda: claim_7(onsets, alpha)) if onsets is not None else None,
        8: (lambda: claim_8(events)) if events is not None else None,
        9: (lambda: claim_9(events)) if events is not None else None,
        10: (lambda: claim_10(events)) if events is not None else None,
        11: (lambda: claim_11(table1)) if table1 is not None else None,
    }
    wanted = claims if claims is not None else [k for k, f in makers.items() if f is not None]
    rows = []
    for k in wanted:
        if makers.get(k) is None:
            raise ValueError(f"claim {k}: its input table was not given")
        rows.append(makers[k]())
    return pd.DataFrame(rows, columns=["claim", "paper", "ours", "test", "p", "verdict", "detail"])


def verdict_score(verdicts: Sequence[str]) -> float:
    """1 per reproduced claim, 0.5 per partly."""
    return float(sum(1.0 if v == REPRODUCED else 0.5 if v == PARTLY else 0.0 for v in verdicts))


# --------------------------------------------------------------------------------------------
# Sanity of a monolayer's look (the morphology columns of summary.csv)

SANITY_DEFAULTS = {"min_fingers": 1.0, "max_off_sheet_pct": 2.0, "max_psi6": 0.15,
                   "max_facet": 0.06, "area_range": [1.3, 3.5]}


def sanity(subs: pd.DataFrame, limits: Mapping | None = None) -> dict:
    """Per-substrate means of the morphology columns and whether each sanity check passes.

    fingers: mean n_fingers >= min_fingers on every substrate; cohesion: mean off_sheet_pct <
    max_off_sheet_pct on every substrate; lattice: mean psi6 <= max_psi6 and mean facet <=
    max_facet on every substrate; area: every substrate's mean normalised area within area_range.
    """
    lim = {**SANITY_DEFAULTS, **(limits or {})}
    out: dict = {}
    g = subs.groupby("substrate")
    means = {c: g[c].mean() for c in ("n_fingers", "off_sheet_pct", "psi6", "facet",
                                      "normalised_area", "leader_pct_border", "border_spacing")
             if c in subs}
    for c, m in means.items():
        for s in SUBSTRATES:
            out[f"{c}_{s}"] = float(m.get(s, float("nan")))
    def every(col, fn):
        return bool(col in means and all(fn(means[col].get(s, float("nan"))) for s in SUBSTRATES))
    lo, hi = lim["area_range"]
    out["sane_fingers"] = every("n_fingers", lambda v: v >= lim["min_fingers"])
    out["sane_cohesion"] = every("off_sheet_pct", lambda v: v < lim["max_off_sheet_pct"])
    out["sane_lattice"] = (every("psi6", lambda v: v <= lim["max_psi6"])
                           and every("facet", lambda v: v <= lim["max_facet"]))
    out["sane_area"] = every("normalised_area", lambda v: lo <= v <= hi)
    out["sane"] = all(out[k] for k in ("sane_fingers", "sane_cohesion", "sane_lattice", "sane_area"))
    return out


# --------------------------------------------------------------------------------------------
# The variant study's scores

VARIANT_CLAIMS = (1, 2, 3, 4, 5, 6, 11)


def variant_scores(summaries: Mapping[str, Mapping[str, pd.DataFrame]], choices: Mapping[str, Mapping],
                   table1: pd.DataFrame | None = None, limits: Mapping | None = None,
                   alpha: float = 0.05) -> pd.DataFrame:
    """One row per choice: its overrides, each claim's verdict and p, the sanity checks, the score.

    summaries: choice -> {"substrates": df, "fmax": df, "fcable": df} (summary.csv tables);
    choices: choice -> its overrides (written as `knobs`, key=value; '' for the default).
    score: 1 per reproduced claim, 0.5 per partly (claims 1-6 and 11). Rows sorted by sanity
    (passing first), then score, then the number of sanity checks passed.
    """
    rows = []
    for name, scenes in summaries.items():
        subs = scenes["substrates"]
        table = claims_table(subs, scenes.get("fmax"), scenes.get("fcable"), table1, alpha=alpha,
                             claims=[c for c in VARIANT_CLAIMS if c != 11 or table1 is not None])
        row = {"variant": name,
               "knobs": ", ".join(f"{k}={v}" for k, v in (choices.get(name) or {}).items())}
        for _, r in table.iterrows():
            row[f"claim{r['claim']}"] = r["verdict"]
            row[f"claim{r['claim']}_p"] = r["p"]
        row["score"] = verdict_score(table["verdict"])
        san = sanity(subs, limits)
        row["sanity_passed"] = sum(san[k] for k in ("sane_fingers", "sane_cohesion", "sane_lattice",
                                                    "sane_area"))
        row.update(san)
        rows.append(row)
    out = pd.DataFrame(rows)
    return out.sort_values(["sane", "score", "sanity_passed"], ascending=False, kind="stable").reset_index(drop=True)


# --------------------------------------------------------------------------------------------
# Markdown for the docs (docs/reproduction.md and the README quote these tables)


def claims_markdown(table: pd.DataFrame) -> str:
    """The claims table (`claims_table`) as a markdown table: claim, verdict, p, ours, detail."""
    lines = ["| claim | verdict | p | ours | what decided it |", "|---|---|---|---|---|"]
    for _, r in table.iterrows():
        p = "" if pd.isna(r["p"]) else f"{r['p']:.2g}"
        lines.append(f"| {r['claim']} | {r['verdict']} | {p} | {r['ours']} | {r['detail']} |")
    return "\n".join(lines)


def scores_markdown(scores: pd.DataFrame, rows: int | None = None) -> str:
    """The variant scores (`variant_scores`) as a markdown table, per-substrate values 9.4/21/33."""
    claims = [c for c in scores.columns if c.startswith("claim") and not c.endswith("_p")]
    short = {REPRODUCED: "yes", PARTLY: "partly", NOT: "no"}
    head = ("| choice | overrides | score | sanity | " + " | ".join(c.replace("claim", "C") for c in claims)
            + " | fingers | off sheet % | psi6 | facet | area | leaders % |")
    lines = [head, "|" + "---|" * (10 + len(claims))]
    def per(r, k, f):
        return " / ".join(f.format(r.get(f"{k}_{s}", float("nan"))) for s in SUBSTRATES)
    for _, r in (scores if rows is None else scores.head(rows)).iterrows():
        knobs = r["knobs"] if isinstance(r["knobs"], str) and r["knobs"] else "(defaults)"
        lines.append(f"| {r['variant']} | {knobs} | {r['score']:g} | {int(r['sanity_passed'])}/4 | "
                     + " | ".join(short.get(r[c], "?") for c in claims) + " | "
                     + " | ".join([per(r, "n_fingers", "{:.1f}"), per(r, "off_sheet_pct", "{:.1f}"),
                                   per(r, "psi6", "{:.2f}"), per(r, "facet", "{:.3f}"),
                                   per(r, "normalised_area", "{:.2f}"),
                                   per(r, "leader_pct_border", "{:.1f}")]) + " |")
    return "\n".join(lines)
