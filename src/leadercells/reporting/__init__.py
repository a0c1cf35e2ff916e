"""The result tables a reader sees in README.md and docs/*.md,
generated from a run's results, never typed.

Each generated table sits in its document between two marker lines::

    <!-- begin generated: NAME (python -m leadercells.reporting) -->
    ...
    <!-- end generated: NAME -->

``sections(results)`` builds every table that the files under ``results`` allow (``SECTIONS``);
``update(text, tables)`` rewrites the marked blocks of a document; ``stale(text, tables)`` names
the blocks that differ. From the shell::

    python -m leadercells.reporting README.md docs/*.md          # rewrite them
    python -m leadercells.reporting --check README.md docs/*.md  # exit 1 if stale

The tables themselves (markdown from result tables): ``tables``. The workflow's rule
``docs_tables`` writes the same tables to results/reproduction/tables.md, and
tests/reporting/test_reporting.py checks the documents against the results of the checkout.
"""

from __future__ import annotations

import argparse
import re
import sys
from collections.abc import Mapping
from pathlib import Path

import pandas as pd

from .calibration import (
    cost_markdown,
    curse_markdown,
    final_short_markdown,
    heldout_final_markdown,
    ledger_markdown,
    race_markdown,
    search_markdown,
    winner_markdown,
)
from .tables import (
    SIX_SEEDS_HEAD,
    SIX_SEEDS_NOTE,
    SUBSTRATES,
    balance_markdown,
    claims_detail_markdown,
    claims_heldout_short_markdown,
    claims_markdown,
    claims_short_markdown,
    heldout_margins,
    heldout_markdown,
    matched_markdown,
    moves_markdown,
    robustness_detail_markdown,
    robustness_markdown,
    summary_markdown,
    variants_markdown,
)

#: the tables (``tables``) and the documents' blocks (this module), as their readers name them
__all__ = ["MARK", "SECTIONS", "SUBSTRATES", "balance_markdown", "blocks", "claims_detail_markdown",
           "claims_heldout_short_markdown", "claims_markdown",
           "claims_short_markdown",
           "heldout_margins", "heldout_markdown", "main", "matched_markdown", "moves_markdown",
           "robustness_detail_markdown", "robustness_markdown", "sections", "stale",
           "summary_markdown", "tables_markdown", "update", "variants_markdown",
           "without_six_seeds"]

MARK = re.compile(r"^<!-- begin generated: (?P<name>[\w-]+)[^\n]*-->\n(?P<body>.*?)"
                  r"^<!-- end generated: (?P=name) -->$", re.M | re.S)


def _curse(curse):
    from ..studies.calibration.curse import curse_summary

    summary = curse_summary(curse)
    return curse_markdown(summary, int(curse["n_search"].iloc[0]),
                          sorted(int(n) for n in curse["n_new"].unique()))


def _parts(t, config):
    """A robustness overlay's look (any seeds): each claim's verdicts and each claim part of
    claims 1-6 with its one-sided bound, read with the calibration's tolerance and alpha."""
    from ..claims.definitions import PARTS

    loss = ((config or {}).get("calibration") or {}).get("loss") or {}
    names = ("substrates", "fmax", "fcable")
    return heldout_final_markdown(t[0], dict(zip(names, t[1:4])), list(PARTS),
                                  float(loss.get("tolerance", 1.0)), float(loss.get("alpha", 0.05)))


def _final(t, config):
    """The shipped set's final held-out look (``_parts``); None for a look at 1000-1023, which
    is heldout-calibrated's."""
    return None if str(t[0]["seeds"].iloc[0]) == "1000-1023" else _parts(t, config)


def _heldout(t, config):
    """Every claim part of claims 1-6 (not only those the calibration weighs: the held-out seeds
    judge all of them), read with the calibration's tolerance and alpha."""
    from ..claims.definitions import PARTS

    block = (config or {}).get("calibration") or {}
    loss = block.get("loss") or {}
    names = ("substrates", "fmax", "fcable")
    if str(t[0]["seeds"].iloc[0]) != str(t[1]["seeds"].iloc[0]):    # two looks, not one range
        return None
    return heldout_markdown(t[0], t[1], dict(zip(names, t[2:5])), dict(zip(names, t[5:8])),
                            list(PARTS), float(loss.get("tolerance", 1.0)),
                            float(loss.get("alpha", 0.05)))


def _fingers(t, config):
    """The finger look on the held-out seeds, its fingers check by the config's sanity limits."""
    from .fingers import fingers_markdown

    return fingers_markdown(t[0], t[1], ((config or {}).get("variants") or {}).get("score"))


#: Files named "ledger:<path>" are read from the working directory (the repository's held-out ledger).
#: name -> (files under results/ it needs, how the table is made from them)
SECTIONS = {
    "summary": (("substrates/summary.csv",), lambda t: summary_markdown(t[0])),
    "claims": (("reproduction/claims.csv",), lambda t: claims_markdown(t[0])),
    "claims-short": (("reproduction/claims.csv",), lambda t: claims_short_markdown(t[0])),
    "claims-heldout-short": (("reproduction/robustness.csv", "reproduction/robustness_calibrated.csv"),
                             lambda t: claims_heldout_short_markdown(t[0], t[1])),
    "claims-detail": (("reproduction/claims.csv",), lambda t: claims_detail_markdown(t[0])),
    "matched-controls": (("figures/events.csv",), lambda t: matched_markdown(t[0])),
    "control-balance": (("events/samples.csv.gz",), lambda t: balance_markdown(t[0])),
    "variants": (("variants/scores.csv",), lambda t: variants_markdown(t[0])),
    "robustness": (("reproduction/robustness.csv",), lambda t: robustness_markdown(t[0])),
    "robustness-detail": (("reproduction/robustness.csv",), lambda t: robustness_detail_markdown(t[0])),
    # Table 2 against the calibrated overlay on the held-out seeds (robustness, robustness_calibrated)
    "heldout-calibrated": (("reproduction/robustness.csv", "reproduction/robustness_calibrated.csv",
                            *(f"robustness/{e}/summary.csv" for e in ("substrates", "fmax_sweep", "fcable_sweep")),
                            *(f"robustness_calibrated/{e}/summary.csv"
                              for e in ("substrates", "fmax_sweep", "fcable_sweep"))),
                           "config"),
    "calibration-moves": (("calibration/moves.csv",), lambda t: moves_markdown(t[0])),
    "calibration-search": (("calibration/trials.csv",), lambda t: search_markdown(t[0])),
    "calibration-race": (("calibration/race.csv",), lambda t: race_markdown(t[0])),
    "calibration-winner": (("calibration/trials.csv", "calibration/race.csv",
                            "calibration/race_means.csv"), lambda t: winner_markdown(*t)),
    "calibration-curse": (("calibration/curse.csv",), lambda t: _curse(t[0])),
    "calibration-cost": (("calibration/trials.csv", *(f"benchmarks/calibration/{j}.tsv"
                                                      for j in ("worker0", "race", "frames"))),
                         lambda t: cost_markdown(t[0], dict(zip(("search (worker 0)", "race",
                                                                  "frames"), t[1:])))),
    # the shipped set's final look (robustness.final; its seeds: config/final_look.yaml)
    "heldout-final": (("reproduction/robustness_calibrated.csv",
                       *(f"robustness_calibrated/{e}/summary.csv"
                         for e in ("substrates", "fmax_sweep", "fcable_sweep"))), "config"),
    "claims-final-short": (("reproduction/robustness_calibrated.csv", "ledger:docs/heldout_ledger.csv"),
                           lambda t: None if str(t[0]["seeds"].iloc[0]) == "1000-1023"
                           else final_short_markdown(t[0], t[1])),
    # the correlated-noise extension over the calibrated set on the held-out seeds (issue 32)
    "heldout-extension": (("reproduction/robustness_finger_extension.csv",
                           *(f"robustness_finger_extension/{e}/summary.csv"
                             for e in ("substrates", "fmax_sweep", "fcable_sweep"))), "config"),
    # the finger measure of every set on the held-out seeds (target fingers_heldout)
    "fingers-heldout": (("fingers_heldout/fingers.csv", "fingers_heldout/protrusions.csv"), "config"),
    # the held-out ledger (the repository's, not results/)
    "heldout-ledger": (("ledger:docs/heldout_ledger.csv",), lambda t: ledger_markdown(t[0])),
}


def sections(results: str | Path = "results", config: str | Path = "config/config.yaml") -> dict:
    """Every table of ``SECTIONS`` whose input files exist under ``results`` (the files named
    ``ledger:...`` under the working directory): name -> markdown. `config`: the
    config whose calibration margins the held-out block reads (skipped where it is missing)."""
    root = Path(results)
    out = {}
    for name, (files, make) in SECTIONS.items():
        if make == "config":
            if not Path(config).is_file():
                continue
            import yaml

            cfg = yaml.safe_load(Path(config).read_text())
            how = {"heldout-final": _final, "heldout-extension": _parts,
                   "fingers-heldout": _fingers}.get(name, _heldout)
            make = (lambda c, h: (lambda t: h(t, c)))(cfg, how)
        paths = [Path(f.split(":", 1)[1]) if f.startswith("ledger:") else root / f for f in files]
        if all(p.is_file() for p in paths):
            table = make([pd.read_csv(p, dtype=str, keep_default_na=False) if str(f).startswith("ledger:")
                          else pd.read_csv(p, sep="\t" if str(p).endswith(".tsv") else ",")
                          for f, p in zip(files, paths)])
            if table is not None:
                out[name] = table.rstrip("\n") + "\n"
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
    ap.add_argument("--check", action="store_true", help="only report stale blocks (exit 1 if any)")
    args = ap.parse_args(argv)
    tables = sections(args.results)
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

