"""Claims 7-10 (``verdicts``): the leaders' trajectories (7) and the events around leader onsets
and divisions against their controls (8-10: order, divergence, density), from the per-run event
tables."""

from __future__ import annotations

import numpy as np
import pandas as pd

from .. import stats
from ..measure.events.aggregate import event_table
from .evidence import (
    EVENT_QUANTITIES,
    REPORTED,
    STRICT,
    SUBSTRATES,
    UNMATCHED,
    WORDED,
    Tests,
    claim_row,
    constant_or_absent,
    describe_levels,
    pairs_part,
    part_row,
    untestable,
)


def claim_7(inp):
    on, alpha, claim = inp.onsets, inp.alpha, 7
    test = "mean of the per-run median tortuosity highest on 21 kPa; over half the onsets border-origin"
    test_s = (f"21 kPa above 9.4 and 33 kPa (Bonferroni t-tests over runs, p < {alpha}); per-run "
              f"border-origin fraction > 0.5 (one-sided one-sample t-test over runs, p < {alpha})")
    why = inp.missing.get("substrates") or ("no leader onsets" if on is None or on.empty else "")
    if why:
        return untestable(claim, why, test, test_s)
    per_run = on.groupby(["substrate", "run"]).agg(
        tortuosity=("tortuosity", "median"),
        border=("origin", lambda s: float(np.mean(s == "border")))).reset_index()
    frac = per_run["border"].to_numpy(float)
    pooled = float(np.mean(on["origin"] == "border"))
    one = stats.one_sample(frac, 0.5, alternative="greater", alpha=alpha)
    # every run with the same fraction above 0.5: no spread to test, and none needed
    certain = one["n"] >= 2 and one["sd"] == 0
    parts = [part_row(claim, "border", WORDED, "over half the leaders were border cells", pooled > 0.5,
                      estimate=pooled, n=len(on)),
             part_row(claim, "border", STRICT, "per-run border-origin fraction above 0.5",
                      one["mean"] > 0.5 and (one["p"] < alpha or certain), estimate=one["mean"], p=one["p"],
                      ci_low=one["ci_low"], ci_high=one["ci_high"], min_detectable=one["min_detectable"],
                      n=one["n"])]
    have = [s for s in SUBSTRATES if (per_run["substrate"] == s).any()]
    if len(have) == 3 and constant_or_absent(per_run, "tortuosity") == "":
        t = Tests(per_run, "substrate", "tortuosity", alpha)
        parts.insert(0, part_row(claim, "straighter", WORDED, "21 kPa most tortuous (means)",
                                 all(t.means["21kPa"] > t.means[o] for o in ("9.4kPa", "33kPa")),
                                 "21kPa", p=t.anova["p"], row=t.anova))
        parts += pairs_part(claim, "straighter", "21 kPa more tortuous than both others", t,
                            [("21kPa", o) for o in ("9.4kPa", "33kPa")], alpha, "21kPa")
    else:
        parts += [part_row(claim, "straighter", rd, "onsets on fewer than three substrates", None)
                  for rd in (WORDED, STRICT)]
    ours = (f"median tortuosity per run: {describe_levels(per_run, 'substrate', 'tortuosity', SUBSTRATES)}; "
            f"border-origin {100 * pooled:.0f} % of {len(on)} onsets (per run {one['mean']:.2f}, "
            f"{one['n']} runs)")
    return claim_row(claim, parts, test, test_s, ours, alpha=alpha), parts


def claim_events(inp, quantities=EVENT_QUANTITIES) -> pd.DataFrame:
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
    return part_row(claim, part, reading, what, holds if np.isfinite(est) else None, r["substrate"],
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
        return untestable(claim, inp.missing.get("substrates") or "no onsets", test, test_s)
    parts = []
    first = e["lag_min"].min()
    for s in SUBSTRATES:
        es = e[(e["substrate"] == s) & (e["controls"] == "matched")]
        before = es[es["lag_min"] < 0]
        if before.empty:
            parts.append(part_row(claim, "ordered", WORDED, "no onsets", None, s))
            continue
        parts.append(part_row(claim, "ordered", WORDED, "event order > 0 at every lag before onset",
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
            if constant_or_absent(reg, region):
                continue
            t = Tests(reg, "substrate", region, alpha)
            ranking[region] = t
        if "order_sheet" in ranking:
            t = ranking["order_sheet"]
            m = t.means
            parts.append(part_row(claim, "ranking", WORDED, "sheet-wide order 33 > 21 > 9.4 kPa (means)",
                                  m["33kPa"] > m["21kPa"] > m["9.4kPa"], p=t.anova["p"], row=t.anova))
            parts += pairs_part(claim, "ranking", "sheet-wide order 33 > 21 > 9.4 kPa", t,
                                [("33kPa", "21kPa"), ("21kPa", "9.4kPa")], alpha)
        for region in ("order_edge", "order_deep"):     # reported, not deciding
            if region in ranking:
                t = ranking[region]
                for a, b in (("33kPa", "21kPa"), ("21kPa", "9.4kPa")):
                    r = t.pair[(a, b)]
                    parts.append(part_row(claim, f"ranking_{region}:{a}>{b}", REPORTED,
                                          f"{region} {a} above {b}", r["diff"] > 0, a,
                                          estimate=r["diff"], p=r["p_bonferroni"],
                                          min_detectable=r["min_detectable"], row=r))
        for s in SUBSTRATES:
            g = reg[reg["substrate"] == s]
            d = (g["order_edge"] - g["order_deep"]).to_numpy(float)
            one = stats.one_sample(d, 0.0, alternative="greater", alpha=alpha / 3)
            parts.append(part_row(claim, "edge>interior", WORDED, "edge above deep interior (mean over runs)",
                                  one["mean"] > 0 if np.isfinite(one["mean"]) else None, s,
                                  estimate=one["mean"], ci_low=one["ci_low"], ci_high=one["ci_high"],
                                  n=one["n"]))
            parts.append(part_row(claim, "edge>interior", STRICT, "edge above deep interior, paired over runs",
                                  (one["mean"] > 0 and one["p"] < alpha / 3) if np.isfinite(one["mean"]) else None,
                                  s, estimate=one["mean"], p=one["p"], ci_low=one["ci_low"],
                                  ci_high=one["ci_high"], min_detectable=one["min_detectable"],
                                  n=one["n"]))
    else:
        parts += [part_row(claim, p, rd, "no order_regions table", None)
                  for p in ("ranking", "edge>interior") for rd in (WORDED, STRICT)]
    far = e[(e["lag_min"] == first)]
    ours = "; ".join(f"{r.substrate} {r.controls} at {int(first)} min: {_ci(r)}"
                     for r in far.itertuples())
    rank_txt = "; ".join(
        f"{region}: " + ", ".join(f"{s} {t.means[s]:.3f}" for s in SUBSTRATES)
        for region, t in ranking.items())
    return claim_row(claim, parts, test, test_s, ours, f"per-run means by region: {rank_txt}",
                     alpha=alpha), parts


def claim_9(inp, et):
    claim = 9
    test = ("event divergence at the site (grid field): mean < 0 at every lag before the division "
            "and > 0 after, larger after, on every substrate")
    test_s = ("grid-free divergence (cells within flow_radius) event minus density-matched control: "
              "95 % run-bootstrap interval below 0 at every lag before, above 0 after, every substrate")
    if inp.missing.get("substrates") or not len(et) or _rows(et, "division", "divergence_site").empty:
        return untestable(claim, inp.missing.get("substrates") or "no divisions", test, test_s)
    parts = []
    grid = _rows(et, "division", "divergence_site", "matched")
    for s in SUBSTRATES:
        g = grid[grid["substrate"] == s]
        if g.empty:
            parts.append(part_row(claim, "before", WORDED, "no divisions", None, s))
            continue
        b, a = g[g["lag_min"] < 0], g[g["lag_min"] > 0]
        parts.append(part_row(claim, "before", WORDED, "event divergence < 0 at every lag before",
                              bool((b["event_mean"] < 0).all()), s,
                              estimate=float(b["event_mean"].max()), n=int(b["n_events"].min())))
        parts.append(part_row(claim, "after", WORDED, "event divergence > 0 after, larger than before",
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
                parts.append(part_row(claim, f"single_sample_dip:{q}", REPORTED,
                                      f"% of single {q} samples before division below 0: events "
                                      f"(estimate) against matched controls (reference)", ev_pct > ct_pct,
                                      s, estimate=ev_pct, reference=ct_pct, n=int(x["n_events"].sum())))
                chance.append(f"{s} {q}: {ev_pct:.0f} % of event samples negative, {ct_pct:.0f} % of controls")
    for q in ("dip_site", "dip_cells"):
        c = _rows(et, "division", q, "matched")
        for r in c.itertuples():
            parts.append(part_row(claim, f"example_dip:{q}", REPORTED,
                                  f"share of single examples negative at every lag before "
                                  f"({q}): events (estimate) against matched controls (reference)",
                                  r.event_mean > r.control_mean, r.substrate, estimate=r.event_mean,
                                  reference=r.control_mean, n=r.n_events))
            chance.append(f"{r.substrate} {q}: {100 * r.event_mean:.0f} % of events dip at every lag "
                          f"before, {100 * r.control_mean:.0f} % of controls")
    cells = _rows(et, "division", "divergence_cells", "matched")
    ours = "; ".join(f"{r.substrate} {int(r.lag_min):+d} min: {_ci(r)}" for r in cells.itertuples())
    return claim_row(claim, parts, test, test_s, "grid-free, against matched controls: " + ours,
                     "chance of a dip: " + "; ".join(chance), alpha=inp.alpha), parts


def claim_10(inp, et):
    claim = 10
    test = ("followers' density directly behind the future leader (strip along the inward normal): "
            "event mean change from the earliest onset lag to onset > 0 on every substrate")
    test_s = ("that change, event minus matched control (curvature and radius at the earliest lag): "
              "95 % run-bootstrap interval above 0 on every substrate")
    ch = _rows(et, "onset", "follower_density_change") if len(et) else et
    if inp.missing.get("substrates") or ch is None or ch.empty:
        return untestable(claim, inp.missing.get("substrates") or "no onsets", test, test_s)
    parts = []
    for s in SUBSTRATES:
        c = ch[ch["substrate"] == s]
        m = c[c["controls"] == "matched"]
        if m.empty:
            parts.append(part_row(claim, "rises", WORDED, "no onsets", None, s))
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
            parts.append(part_row(claim, f"level:{q}", REPORTED,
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
    return claim_row(claim, parts, test, test_s, ours, detail, alpha=inp.alpha), parts
