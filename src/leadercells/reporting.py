"""The result tables a reader sees in README.md, docs/reproduction.md and docs/events.md,
generated from a run's results, never typed.

Each generated table sits in its document between two marker lines::

    <!-- begin generated: NAME (python -m leadercells.reporting) -->
    ...
    <!-- end generated: NAME -->

``sections(results)`` builds every table that the files under ``results`` allow (``SECTIONS``);
``update(text, tables)`` rewrites the marked blocks of a document; ``stale(text, tables)`` names
the blocks that differ. From the shell::

    python -m leadercells.reporting README.md docs/reproduction.md          # rewrite them
    python -m leadercells.reporting --check README.md docs/reproduction.md  # exit 1 if stale
    python -m leadercells.reporting README.md --calibrated ../calibrated/results  # + both claims tables

The workflow's rule ``docs_tables`` writes the same tables to results/reproduction/tables.md, and
tests/test_reporting.py checks the documents against the results of the checkout.
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

SUBSTRATES = ("9.4kPa", "21kPa", "33kPa")
MARK = re.compile(r"^<!-- begin generated: (?P<name>[\w-]+)[^\n]*-->\n(?P<body>.*?)"
                  r"^<!-- end generated: (?P=name) -->$", re.M | re.S)


def _fmt(v, f):
    return "" if v is None or (isinstance(v, float) and not np.isfinite(v)) else format(v, f)


def summary_markdown(subs: pd.DataFrame) -> str:
    """The default pipeline's measurements per substrate (mean +- sd over runs) from the substrates
    experiment's summary.csv."""
    cols = [("leader_pct_border", "leaders (% of border)", ".1f"),
            ("normalised_area", "area A(16 h)/A(0)", ".2f"),
            ("radial_velocity", "radial v, 50-100 um band (um/h)", ".2f"),
            ("piv_velocity", "PIV speed (um/h)", ".2f"), ("n_cells", "cells", ".0f"),
            ("n_fingers", "fingers per sheet", ".1f"), ("off_sheet_pct", "off sheet at 35 um (%)", ".1f"),
            ("psi6", "abs(psi6)", ".3f"), ("facet", "facet", ".3f")]
    cols = [c for c in cols if c[0] in subs]
    n = subs.groupby("substrate").size()
    lines = ["| substrate | runs | " + " | ".join(c[1] for c in cols) + " |",
             "|---|---|" + "---|" * len(cols)]
    for s in [s for s in SUBSTRATES if s in set(subs["substrate"])]:
        g = subs[subs["substrate"] == s]
        cells = [f"{_fmt(g[c].mean(), f)} +- {_fmt(g[c].std(ddof=1), f)}" for c, _, f in cols]
        lines.append(f"| {s.replace('kPa', ' kPa')} | {int(n[s])} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _p(v) -> str:
    return "" if pd.isna(v) else f"{v:.2g}"


def _pct(v) -> str:
    return "" if pd.isna(v) else f"{100 * float(v):.0f} %"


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
        shares = f" {_pct(r['six_seeds'])} / {_pct(r['six_seeds_strict'])} |" if six else ""
        lines.append(f"| {r['claim']}. {r['paper']} | {r['verdict']} | {_p(r['p'])} | "
                     f"{r['verdict_strict']} | {_p(r['p_strict'])} | "
                     f"{_text(r['verdict_unmatched'])} |{shares} {_text(r['note'])} |")
    if six:
        runs = sorted({str(v) for v in table["robustness_run"].dropna()})
        lines += ["", SIX_SEEDS_NOTE + " the share of the six-seed sets of the last robustness run "
                  f"({'; '.join(runs)}) that give this table's verdict (docs/reproduction.md, "
                  "\"Verdicts on many seeds\")."]
    return "\n".join(lines)


def claims_short_markdown(table: pd.DataFrame) -> str:
    """The README's claims table (results/reproduction/claims.csv): one row per claim, its
    verdict as worded and strict, nothing else (docs/reproduction.md has the long one)."""
    lines = ["| claim | as worded | strict |", "|---|---|---|"]
    lines += [f"| {r['claim']}. {r['paper']} | {r['verdict']} | {r['verdict_strict']} |"
              for _, r in table.iterrows()]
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
        un = f"{un} ({_pct(r['share_unmatched'])})" if un else ""
        lines.append(f"| {r['claim']} | {r['verdict']} | {_pct(r['share'])} | {r['verdict_strict']} | "
                     f"{_pct(r['share_strict'])} | {_text(r['disjoint'])}, {_text(r['disjoint_strict'])} | "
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
                cells = [_fmt(g.get(k, np.nan), f) for k in ("event", "control", "matched")]
                lines.append(f"| {ev} | {label} | {sub} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


#: A verdict in one word, for the wide tables.
_SHORT = {"reproduced": "yes", "partly": "partly", "not reproduced": "no", "not testable": "n/t"}


def variants_markdown(scores: pd.DataFrame, rows: int | None = None) -> str:
    """The variant scores (results/variants/scores.csv), per-substrate values 9.4 / 21 / 33 kPa."""
    claims = [c for c in scores.columns if re.fullmatch(r"claim\d+", c)]
    head = ("| choice | overrides | score | sanity | " + " | ".join(c.replace("claim", "C") for c in claims)
            + " | fingers | off sheet % | psi6 | facet | area | leaders % |")
    lines = [head, "|" + "---|" * (10 + len(claims))]

    def per(r, k, f):
        return " / ".join(f.format(r.get(f"{k}_{s}", float("nan"))) for s in SUBSTRATES)

    for _, r in (scores if rows is None else scores.head(rows)).iterrows():
        knobs = r["knobs"] if isinstance(r["knobs"], str) and r["knobs"] else "(defaults)"
        lines.append(f"| {r['variant']} | {knobs} | {r['score']:g} | {int(r['sanity_passed'])}/4 | "
                     + " | ".join(_SHORT.get(r[c], "?") for c in claims) + " | "
                     + " | ".join([per(r, "n_fingers", "{:.1f}"), per(r, "off_sheet_pct", "{:.1f}"),
                                   per(r, "psi6", "{:.2f}"), per(r, "facet", "{:.3f}"),
                                   per(r, "normalised_area", "{:.2f}"),
                                   per(r, "leader_pct_border", "{:.1f}")]) + " |")
    return "\n".join(lines)


def claims_side_by_side_markdown(default: pd.DataFrame, calibrated: pd.DataFrame,
                                 moved: pd.DataFrame | None = None) -> str:
    """Two claims tables (results/reproduction/claims.csv of the default run and of the run with
    the calibrated overlay), claim by claim: the verdict as worded and strict of each, then (from
    results/calibration/moves.csv) every calibrated parameter with its Table 2 value and its move."""
    cal = calibrated.set_index("claim")
    lines = ["| claim | Table 2: as worded | strict | calibrated: as worded | strict |",
             "|---|---|---|---|---|"]
    for _, r in default.iterrows():
        c = cal.loc[r["claim"]] if r["claim"] in cal.index else None
        other = (f"{_SHORT.get(c['verdict'], c['verdict'])} | "
                 f"{_SHORT.get(c['verdict_strict'], c['verdict_strict'])}") if c is not None else "- | -"
        lines.append(f"| {r['claim']} | {_SHORT.get(r['verdict'], r['verdict'])} | "
                     f"{_SHORT.get(r['verdict_strict'], r['verdict_strict'])} | {other} |")
    if moved is not None and len(moved):
        lines += ["", moves_markdown(moved)]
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
HELDOUT_MEANS = [("leader_pct_border", "leaders (%)", ".1f"), ("normalised_area", "area", ".2f"),
                 ("radial_velocity", "radial v (um/h)", ".2f"), ("piv_velocity", "PIV (um/h)", ".2f"),
                 ("n_cells", "cells", ".0f"), ("n_fingers", "fingers", ".1f"),
                 ("off_sheet_pct", "off sheet (%)", ".1f"), ("psi6", "abs(psi6)", ".3f"),
                 ("facet", "facet", ".3f")]


def heldout_margins(tables: Mapping[str, pd.DataFrame], parts: Sequence[str],
                    tolerance: float = 1.0, alpha: float = 0.05) -> pd.DataFrame:
    """The calibration's claim margins (config `calibration.loss.claims`: names of
    claims.definitions parts; tables: experiment -> table) on a study's tables: part, estimate
    (pooled sd) and its one-sided 1 - alpha bound (the similar and flat parts: equivalence within
    +-tolerance sd, TOST), held where the bound > 0."""
    from .claims.definitions import claim_part
    from .claims.margins import margin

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
    lines = [f"| claim | Table 2: as worded (six seeds give it) | strict | calibrated: as worded | strict |",
             "|---|---|---|---|---|"]
    for _, r in rob.iterrows():
        c = cal.loc[r["claim"]] if r["claim"] in cal.index else None
        def v(x, key):
            return f"{_SHORT.get(x[key], x[key])} ({_pct(x['share' + key[len('verdict'):]])})"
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
        cells = [" / ".join(_fmt(means.loc[s, c], f) if s in means.index else "" for s in subs)
                 for c, _, f in cols]
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    r0 = rob.iloc[0]
    lines += ["", f"Seeds {r0['seeds']} ({n} per condition; commits {r0['commit']} and "
              f"{rob_cal.iloc[0]['commit']}); shares over the six-seed sets of each study; bounds "
              f"one-sided at {alpha:g}, the similar and flat parts as equivalence within "
              f"+-{tolerance:g} pooled sd; means at 16 h per substrate "
              f"({' / '.join(s.replace('kPa', ' kPa') for s in subs)})."]
    return "\n".join(lines)


def _heldout(t, config):
    block = (config or {}).get("calibration") or {}
    loss = block.get("loss") or {}
    names = ("substrates", "fmax", "fcable")
    return heldout_markdown(t[0], t[1], dict(zip(names, t[2:5])), dict(zip(names, t[5:8])),
                            loss.get("claims") or [], float(loss.get("tolerance", 1.0)),
                            float(loss.get("alpha", 0.05)))


#: Files named "calibrated:<path>" are read under the calibrated run's results (--calibrated).
#: name -> (files under results/ it needs, how the table is made from them)
SECTIONS = {
    "summary": (("substrates/summary.csv",), lambda t: summary_markdown(t[0])),
    "claims": (("reproduction/claims.csv",), lambda t: claims_markdown(t[0])),
    "claims-short": (("reproduction/claims.csv",), lambda t: claims_short_markdown(t[0])),
    "claims-detail": (("reproduction/claims.csv",), lambda t: claims_detail_markdown(t[0])),
    "matched-controls": (("figures/events.csv",), lambda t: matched_markdown(t[0])),
    "control-balance": (("events/samples.csv.gz",), lambda t: balance_markdown(t[0])),
    "variants": (("variants/scores.csv",), lambda t: variants_markdown(t[0])),
    "robustness": (("reproduction/robustness.csv",), lambda t: robustness_markdown(t[0])),
    "robustness-detail": (("reproduction/robustness.csv",), lambda t: robustness_detail_markdown(t[0])),
    "claims-calibrated": (("reproduction/claims.csv", "calibrated:reproduction/claims.csv",
                           "calibration/moves.csv"),
                          lambda t: claims_side_by_side_markdown(t[0], t[1], t[2])),
    # Table 2 against the calibrated overlay on the held-out seeds (robustness, robustness_calibrated)
    "heldout-calibrated": (("reproduction/robustness.csv", "reproduction/robustness_calibrated.csv",
                            *(f"robustness/{e}/summary.csv" for e in ("substrates", "fmax_sweep", "fcable_sweep")),
                            *(f"robustness_calibrated/{e}/summary.csv"
                              for e in ("substrates", "fmax_sweep", "fcable_sweep"))),
                           "config"),
    "calibration-moves": (("calibration/moves.csv",), lambda t: moves_markdown(t[0])),
}


def sections(results: str | Path = "results", calibrated: str | Path | None = None,
             config: str | Path = "config/config.yaml") -> dict:
    """Every table of ``SECTIONS`` whose input files exist under ``results`` (and, for the files
    named ``calibrated:...``, under ``calibrated``: the results folder of the pipeline run with the
    calibrated overlay; without it those tables are not made): name -> markdown. `config`: the
    config whose calibration margins the held-out block reads (skipped where it is missing)."""
    root = Path(results)
    out = {}
    for name, (files, make) in SECTIONS.items():
        if make == "config":
            if not Path(config).is_file():
                continue
            import yaml

            cfg = yaml.safe_load(Path(config).read_text())
            make = (lambda c: (lambda t: _heldout(t, c)))(cfg)
        if calibrated is None and any(f.startswith("calibrated:") for f in files):
            continue
        paths = [Path(calibrated) / f.split(":", 1)[1] if f.startswith("calibrated:") else root / f
                 for f in files]
        if all(p.is_file() for p in paths):
            out[name] = make([pd.read_csv(p) for p in paths]).rstrip("\n") + "\n"
    return out


def tables_markdown(results: str | Path = "results") -> str:
    """Every table of ``sections(results)`` under a heading with its block name: the file the
    rule docs_tables writes (results/reproduction/tables.md)."""
    return "".join(f"## {name}\n\n{body}\n" for name, body in sections(results).items())


def blocks(text: str) -> dict:
    """The generated blocks of a document: name -> body."""
    return {m.group("name"): m.group("body") for m in MARK.finditer(text)}


def update(text: str, tables: Mapping[str, str]) -> str:
    """``text`` with the body of every marked block named in ``tables`` replaced by its table."""
    def repl(m):
        name = m.group("name")
        if name not in tables:
            return m.group(0)
        head = m.group(0).split("\n", 1)[0]
        return f"{head}\n{tables[name]}<!-- end generated: {name} -->"
    return MARK.sub(repl, text)


def _has_six_seeds(body: str) -> bool:
    """A claims block's header has the six-seed column."""
    return SIX_SEEDS_HEAD in body.split("\n", 1)[0].split("|")


def without_six_seeds(body: str) -> str:
    """A claims block as ``claims_markdown`` makes it without a robustness table: the column of
    six-seed shares and the paragraph naming the robustness run removed."""
    if not _has_six_seeds(body):
        return body
    lines = body.rstrip("\n").split("\n")
    col = lines[0].split("|").index(SIX_SEEDS_HEAD)
    out = []
    for line in lines:
        if line.startswith(SIX_SEEDS_NOTE):
            break
        cells = line.split("|")
        out.append("|".join(cells[:col] + cells[col + 1:]) if line.startswith("|") else line)
    while out and out[-1] == "":
        out.pop()
    return "\n".join(out) + "\n"


def stale(text: str, tables: Mapping[str, str]) -> list[str]:
    """Names of the marked blocks whose body differs from ``tables`` (blocks without a table in
    ``tables`` are not judged). A claims block whose table was made without a robustness run (no
    six-seed column: the default run alone) is judged on everything but the six-seed shares,
    which only `snakemake --cores 2 robustness` can regenerate."""
    def differs(name, body):
        table = tables[name]
        if name == "claims" and not _has_six_seeds(table):
            body = without_six_seeds(body)
        return body != table
    return [name for name, body in blocks(text).items() if name in tables and differs(name, body)]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m leadercells.reporting", description=__doc__.split("\n\n")[0])
    ap.add_argument("files", nargs="+", help="documents with generated blocks (README.md, docs/*.md)")
    ap.add_argument("--results", default="results", help="the results folder (default: results)")
    ap.add_argument("--calibrated", default=None,
                    help="the results folder of the pipeline run with the calibrated overlay "
                         "(snakemake --cores 2 --configfile config/calibrated.yaml in a second "
                         "checkout): makes the side-by-side claims table")
    ap.add_argument("--check", action="store_true", help="only report stale blocks (exit 1 if any)")
    args = ap.parse_args(argv)
    tables = sections(args.results, args.calibrated)
    if not tables:
        print(f"no result tables under {args.results}/", file=sys.stderr)
        return 2
    bad = []
    for f in args.files:
        text = Path(f).read_text()
        names = stale(text, tables)
        missing = [n for n in blocks(text) if n not in tables]
        for n in missing:
            print(f"{f}: block {n!r}: no input under {args.results}/ (left as it is)", file=sys.stderr)
        if args.check:
            bad += [f"{f}: {n}" for n in names]
        elif names:
            Path(f).write_text(update(text, tables))
            print(f"{f}: rewrote {', '.join(names)}")
    for b in bad:
        print(f"stale: {b}", file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
