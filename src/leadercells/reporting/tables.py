"""The documents' tables as markdown, each from result tables (``leadercells.reporting`` puts
them into README.md and docs/*.md): the 16 h summary, the claims (full, short, detail, held-out
beside the calibrated set), robustness on held-out seeds, matched controls and their balance,
the variant scores, the calibration's moves and its held-out margins."""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from ..measure import metadata as meta
from ..measure.columns import QUOTED
from .formats import SHORT_VERDICT, format_share, format_value

SUBSTRATES = ("9.4kPa", "21kPa", "33kPa")


def summary_markdown(subs: pd.DataFrame) -> str:
    """The default pipeline's measurements per substrate (mean +- sd over runs) from the substrates
    experiment's summary.csv (``measure.columns.QUOTED``, worded by ``measure.metadata``)."""
    cols = [(c, meta.label(c, meta.SUMMARY), meta.value_format(c, meta.SUMMARY))
            for c in QUOTED if c in subs]
    n = subs.groupby("substrate").size()
    lines = ["| substrate | runs | " + " | ".join(c[1] for c in cols) + " |",
             "|---|---|" + "---|" * len(cols)]
    for s in [s for s in SUBSTRATES if s in set(subs["substrate"])]:
        g = subs[subs["substrate"] == s]
        cells = [f"{format_value(g[c].mean(), f)} +- {format_value(g[c].std(ddof=1), f)}" for c, _, f in cols]
        lines.append(f"| {s.replace('kPa', ' kPa')} | {int(n[s])} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _p(v) -> str:
    return "" if pd.isna(v) else f"{v:.2g}"


def _text(v) -> str:
    return "" if pd.isna(v) else str(v)


SIX_SEEDS_HEAD = " six seeds give it (worded / strict) "
SIX_SEEDS_NOTE = "Six seeds give it:"


def claims_markdown(table: pd.DataFrame) -> str:
    """The claims table (results/reproduction/claims.csv): both readings, short. With the shares
    of the last robustness run (``studies.robustness.analysis.six_seed_columns``), a column of how often six
    seeds give each verdict (as worded / strict) and a line naming that run."""
    six = "six_seeds" in table and table["six_seeds"].notna().any()
    head = "| claim | as worded | p | strict | p | unmatched controls |"
    head += SIX_SEEDS_HEAD + "|" if six else ""
    lines = [head + " note |", "|---|---|---|---|---|---|" + ("---|" if six else "") + "---|"]
    for _, r in table.iterrows():
        shares = f" {format_share(r['six_seeds'])} / {format_share(r['six_seeds_strict'])} |" if six else ""
        lines.append(f"| {r['claim']}. {r['paper']} | {r['verdict']} | {_p(r['p'])} | "
                     f"{r['verdict_strict']} | {_p(r['p_strict'])} | "
                     f"{_text(r['verdict_unmatched'])} |{shares} {_text(r['note'])} |")
    if six:
        runs = sorted({str(v) for v in table["robustness_run"].dropna()})
        lines += ["", SIX_SEEDS_NOTE + " the share of the six-seed sets of the last robustness run "
                  f"({'; '.join(runs)}) that give this table's verdict (docs/robustness.md, "
                  "\"Verdicts on many seeds\")."]
    return "\n".join(lines)


def claims_short_markdown(table: pd.DataFrame) -> str:
    """The README's claims table (results/reproduction/claims.csv): one row per claim, its
    verdict as worded and strict, nothing else (docs/claims.md has the long one)."""
    lines = ["| claim | as worded | strict |", "|---|---|---|"]
    lines += [f"| {r['claim']}. {r['paper']} | {r['verdict']} | {r['verdict_strict']} |"
              for _, r in table.iterrows()]
    return "\n".join(lines)


def claims_heldout_short_markdown(rob: pd.DataFrame, rob_cal: pd.DataFrame) -> str:
    """The README's held-out claims table (results/reproduction/robustness.csv and
    robustness_calibrated.csv): per claim, Table 2's and the calibrated set's verdicts, as worded
    and strict, on the robustness study's held-out seeds (docs/calibration.md has the shares,
    the margins and the means)."""
    cal = rob_cal.set_index("claim")
    lines = ["| claim | Table 2: as worded | strict | calibrated: as worded | strict |",
             "|---|---|---|---|---|"]
    for _, r in rob.iterrows():
        c = cal.loc[r["claim"]] if r["claim"] in cal.index else None
        other = f"{c['verdict']} | {c['verdict_strict']}" if c is not None else "- | -"
        lines.append(f"| {r['claim']} | {r['verdict']} | {r['verdict_strict']} | {other} |")
    r0 = rob.iloc[0]
    lines += ["", f"Seeds {r0['seeds']} ({int(r0['n_seeds'])} per condition), held out from every "
              "search."]
    return "\n".join(lines)


def robustness_markdown(rob: pd.DataFrame) -> str:
    """The robustness table (results/reproduction/robustness.csv): per claim, the verdicts on all
    the study's seeds, the share of six-seed sets giving each, how many disjoint sets give it,
    whether it is settled and the seeds per condition that would settle it."""
    n, size = int(rob["n_seeds"].iloc[0]), int(rob["set_size"].iloc[0])
    lines = [f"| claim | as worded on {n} seeds | sets of {size} giving it | strict on {n} seeds | "
             f"sets of {size} giving it | disjoint sets (worded, strict) | unmatched controls | "
             f"settled at {n} seeds | seeds per condition to settle it |",
             "|---|---|---|---|---|---|---|---|---|"]
    for _, r in rob.iterrows():
        need = r["seeds_needed"]
        need = "" if pd.isna(need) else "never (an effect of 0)" if np.isinf(need) else f"{need:.0f}"
        un = _text(r["verdict_unmatched"])
        un = f"{un} ({format_share(r['share_unmatched'])})" if un else ""
        lines.append(f"| {r['claim']} | {r['verdict']} | {format_share(r['share'])} | {r['verdict_strict']} | "
                     f"{format_share(r['share_strict'])} | {_text(r['disjoint'])}, {_text(r['disjoint_strict'])} | "
                     f"{un} | {r['settled']} | {need} |")
    r0 = rob.iloc[0]
    kind = (f"{int(r0['sets_resampled'])} sets of {size} seeds drawn without replacement"
            if int(r0["sets_resampled"]) else f"the {int(r0['sets_disjoint'])} disjoint sets")
    lines += ["", f"Seeds {r0['seeds']} (commit {r0['commit']}); shares over {kind}; disjoint: of "
              f"the {int(r0['sets_disjoint'])} sets of consecutive seeds, how many give the verdict."]
    return "\n".join(lines)


def robustness_detail_markdown(rob: pd.DataFrame) -> str:
    """Per claim, every verdict's share, the deciding tests' effects with their 95 % intervals on
    all the study's seeds, and the tests that are not settled with the seeds each needs."""
    lines = ["| claim | verdicts of the sets, as worded | strict | effects on all seeds [95 % CI] | "
             "not settled (seeds per condition each needs) | note |", "|---|---|---|---|---|---|"]
    for _, r in rob.iterrows():
        lines.append(f"| {r['claim']} | {_text(r['shares_worded'])} | {_text(r['shares_strict'])} | "
                     f"{_text(r['effects'])} | {_text(r['unsettled'])} | {_text(r['note'])} |")
    return "\n".join(lines)


def claims_detail_markdown(table: pd.DataFrame) -> str:
    """The claims table with our numbers and what decided each verdict."""
    lines = ["| claim | as worded | strict | unmatched | ours | what decided it |",
             "|---|---|---|---|---|---|"]
    for _, r in table.iterrows():
        un = "" if pd.isna(r["verdict_unmatched"]) else r["verdict_unmatched"]
        detail = "" if pd.isna(r["detail"]) else r["detail"]
        lines.append(f"| {r['claim']} | {r['verdict']} | {r['verdict_strict']} | {un} | "
                     f"{r['ours']} | {detail} |")
    return "\n".join(lines)


def matched_markdown(events: pd.DataFrame) -> str:
    """Claims 8-10 per substrate, event minus matched and minus random controls with their 95 %
    run-bootstrap intervals, from results/figures/events.csv."""
    rows = [("onset", "order_100um", None, "8: order within 100 um"),
            ("onset", "follower_density_behind", None, "10: followers' density behind"),
            ("onset", "follower_density_change", None, "10: its change to onset"),
            ("division", "divergence_cells", None, "9: grid-free divergence"),
            ("division", "divergence_site", None, "9: grid divergence at the site")]
    lines = ["| claim: quantity | substrate | lag (min) | event | matched control | event - matched "
             "[95 % CI] | random control | event - random [95 % CI] | events |",
             "|---|---|---|---|---|---|---|---|---|"]
    for ev, q, _, label in rows:
        e = events[(events["event"] == ev) & (events["quantity"] == q)]
        if e.empty:
            continue
        lags = sorted(e["lag_min"].unique())
        show = [lags[0]] if ev == "onset" and q != "follower_density_change" else lags
        if q == "follower_density_change":
            show = [lags[-1]]
        for s in [s for s in SUBSTRATES if s in set(e["substrate"])]:
            for lag in show:
                x = e[(e["substrate"] == s) & (e["lag_min"] == lag)].set_index("controls")
                if not {"matched", "control"} <= set(x.index):
                    continue
                m, c = x.loc["matched"], x.loc["control"]
                lines.append(
                    f"| {label} | {s} | {lag:+g} | {m['event_mean']:.4g} | {m['control_mean']:.4g} | "
                    f"{m['difference']:+.3g} [{m['ci_low']:+.3g}, {m['ci_high']:+.3g}] | "
                    f"{c['control_mean']:.4g} | {c['difference']:+.3g} [{c['ci_low']:+.3g}, "
                    f"{c['ci_high']:+.3g}] | {int(m['n_events'])} |")
    return "\n".join(lines)


def balance_markdown(samples: pd.DataFrame) -> str:
    """The matching's balance from results/events/samples.csv.gz: per substrate and event type,
    the mean covariate at the matching frame of the events, their random and their matched
    controls (one row per event and control sample, the first lag of each)."""
    s = samples.drop_duplicates(["run", "event", "event_index", "group", "cell"])
    cov = {"onset": [("match_H", "H (1/um)", ".4f"), ("match_radius", "distance from the centre (um)", ".1f")],
           "division": [("match_density", "density (1/um^2)", ".5f")]}
    lines = ["| event | covariate | substrate | events | random controls | matched controls |",
             "|---|---|---|---|---|---|"]
    for ev, cols in cov.items():
        for c, label, f in cols:
            for sub in [x for x in SUBSTRATES if x in set(s["substrate"])]:
                g = s[(s["event"] == ev) & (s["substrate"] == sub)].groupby("group")[c].mean()
                if g.empty:
                    continue
                cells = [format_value(g.get(k, np.nan), f) for k in ("event", "control", "matched")]
                lines.append(f"| {ev} | {label} | {sub} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


#: the variant table's per-substrate columns: the sanity measures and the leaders
VARIANT_COLUMNS = ("n_fingers", "off_sheet_pct", "psi6", "facet", "normalised_area",
                   "leader_pct_border")


def variants_markdown(scores: pd.DataFrame, rows: int | None = None) -> str:
    """The variant scores (results/variants/scores.csv), per-substrate values 9.4 / 21 / 33 kPa."""
    claims = [c for c in scores.columns if re.fullmatch(r"claim\d+", c)]
    head = ("| choice | overrides | score | sanity | " + " | ".join(c.replace("claim", "C") for c in claims)
            + "".join(f" | {meta.label(c, meta.VARIANTS)}" for c in VARIANT_COLUMNS) + " |")
    lines = [head, "|" + "---|" * (4 + len(claims) + len(VARIANT_COLUMNS))]

    def per(r, k):
        f = meta.value_format(k, meta.VARIANTS)
        return " / ".join(format(r.get(f"{k}_{s}", float("nan")), f) for s in SUBSTRATES)

    for _, r in (scores if rows is None else scores.head(rows)).iterrows():
        knobs = r["knobs"] if isinstance(r["knobs"], str) and r["knobs"] else "(defaults)"
        lines.append(f"| {r['variant']} | {knobs} | {r['score']:g} | {int(r['sanity_passed'])}/4 | "
                     + " | ".join(SHORT_VERDICT.get(r[c], "?") for c in claims) + " | "
                     + " | ".join(per(r, c) for c in VARIANT_COLUMNS) + " |")
    return "\n".join(lines)


def moves_markdown(moved: pd.DataFrame) -> str:
    """results/calibration/moves.csv: every calibrated parameter that moved, its Table 2 value and
    its move."""
    lines = ["| parameter | substrate | Table 2 | calibrated | x |", "|---|---|---|---|---|"]
    for _, m in moved[moved["log2_ratio"] != 0].sort_values(["parameter", "substrate"]).iterrows():
        lines.append(f"| {m['parameter']} | {m['substrate']} | {m['table2']:.4g} | "
                     f"{m['calibrated']:.4g} | {2.0 ** m['log2_ratio']:.2f} |")
    return "\n".join(lines)


#: the 16 h means (and sanity measures) shown per substrate beside the held-out verdicts
HELDOUT_MEANS = [(c, meta.label(c, meta.HELDOUT), meta.value_format(c, meta.HELDOUT))
                 for c in QUOTED]


def heldout_margins(tables: Mapping[str, pd.DataFrame], parts: Sequence[str],
                    tolerance: float = 1.0, alpha: float = 0.05) -> pd.DataFrame:
    """The calibration's claim margins (config `calibration.loss.claims`: names of
    claims.definitions parts; tables: experiment -> table) on a study's tables: part, estimate
    (pooled sd) and its one-sided 1 - alpha bound (the similar and flat parts: equivalence within
    +-tolerance sd, TOST), held where the bound > 0."""
    from ..claims.definitions import claim_part
    from ..claims.margins import margin

    rows = []
    for name in parts:
        p = claim_part(name)
        if p.experiment not in tables:
            continue
        est = margin(p, tables, tolerance)
        bound = margin(p, tables, tolerance, alpha=alpha)
        rows.append({"part": name, "kind": p.kind, "estimate": est, "bound": bound,
                     "held": bool(bound > 0)})
    return pd.DataFrame(rows)


def heldout_markdown(rob: pd.DataFrame, rob_cal: pd.DataFrame, tables: Mapping[str, pd.DataFrame],
                     tables_cal: Mapping[str, pd.DataFrame], margins: Sequence[str],
                     tolerance: float = 1.0, alpha: float = 0.05) -> str:
    """Table 2 against the calibrated overlay on the robustness study's held-out seeds: each
    claim's verdicts (as worded, strict) with the share of six-seed sets giving them; each claim
    margin's estimate and bound (equivalence for the similar and flat parts); the 16 h means and
    sanity measures per substrate."""
    cal = rob_cal.set_index("claim")
    n = int(rob["n_seeds"].iloc[0])
    lines = ["| claim | Table 2: as worded (six seeds give it) | strict | calibrated: as worded | strict |",
             "|---|---|---|---|---|"]
    for _, r in rob.iterrows():
        c = cal.loc[r["claim"]] if r["claim"] in cal.index else None
        def v(x, key):
            return f"{SHORT_VERDICT.get(x[key], x[key])} ({format_share(x['share' + key[len('verdict'):]])})"
        other = f"{v(c, 'verdict')} | {v(c, 'verdict_strict')}" if c is not None else "- | -"
        lines.append(f"| {r['claim']} | {v(r, 'verdict')} | {v(r, 'verdict_strict')} | {other} |")
    m2 = heldout_margins(tables, margins, tolerance, alpha).set_index("part")
    mc = heldout_margins(tables_cal, margins, tolerance, alpha).set_index("part")
    lines += ["", f"| claim part | kind | Table 2: estimate (sd) | {100 * (1 - alpha):.0f} % bound | "
              "calibrated: estimate | bound |", "|---|---|---|---|---|---|"]
    for part, r in m2.iterrows():
        c = mc.loc[part] if part in mc.index else None
        def b(x):
            return f"{x['bound']:+.2f} {'held' if x['held'] else 'not held'}"
        other = f"{c['estimate']:+.2f} | {b(c)}" if c is not None else "- | -"
        lines.append(f"| {part} | {r['kind']} | {r['estimate']:+.2f} | {b(r)} | {other} |")
    subs = [s for s in SUBSTRATES if s in set(tables["substrates"]["substrate"])]
    cols = [c for c in HELDOUT_MEANS if c[0] in tables["substrates"]]
    lines += ["", "| set | " + " | ".join(c[1] for c in cols) + " |", "|---|" + "---|" * len(cols)]
    for label, t in (("Table 2", tables["substrates"]), ("calibrated", tables_cal["substrates"])):
        means = t.groupby("substrate").mean(numeric_only=True)
        cells = [" / ".join(format_value(means.loc[s, c], f) if s in means.index else "" for s in subs)
                 for c, _, f in cols]
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    r0 = rob.iloc[0]
    lines += ["", f"Seeds {r0['seeds']} ({n} per condition; commits {r0['commit']} and "
              f"{rob_cal.iloc[0]['commit']}); shares over the six-seed sets of each study; bounds "
              f"one-sided at {alpha:g}, the similar and flat parts as equivalence within "
              f"+-{tolerance:g} pooled sd; means at 16 h per substrate "
              f"({' / '.join(s.replace('kPa', ' kPa') for s in subs)})."]
    return "\n".join(lines)
