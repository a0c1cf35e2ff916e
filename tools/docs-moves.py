#!/usr/bin/env python3
"""Rewrite references to the docs pages that issue 33 split, to the page that now holds them.

docs/reproduction.md was split into one page per question: docs/claims.md, docs/robustness.md,
docs/variants.md, docs/sensitivity.md, docs/calibration.md, docs/leaders.md and
docs/parent_model.md; docs/reproduction.md stays as the short entry that says which page answers
what. Three long pages lost a part each: docs/events.md its leader study (docs/leader_study.md),
docs/workflow.md its profiles and cluster (docs/cluster.md), docs/numerics.md the study of
2026-12-13 (docs/numerics_study.md). The markdown pages and the report captions were moved with
the split (tests/docs/test_links.py checks them); this script rewrites every other file
(docstrings, error messages, comments, schema descriptions, generated headers):

    python tools/docs-moves.py            # rewrite the tracked files, print each change
    python tools/docs-moves.py --check    # change nothing; exit 1 if a reference is left
    python tools/docs-moves.py FILE ...   # only these files (markdown too, if named)

A reference is moved by what it names:

- `docs/<page>.md#anchor` and `docs/<page>.md, "Section"` (quotes plain or escaped, the name
  possibly wrapped over lines, or the quote opening the next Python string), for a page split:
  to the page of its family whose heading (or bold run-in head, "Which claims conflict") is that
  section, found in the pages themselves (a heading that begins with the name, its number aside);
  the loose names "Calibration" and "Sensitivity" are aliases; one dangling name,
  docs/numerics.md "Time step per experiment", goes to the heading it means;
- the reporting command line `python -m leadercells.reporting ... docs/reproduction.md
  [docs/events.md]` and "README.md(,| and) docs/reproduction.md( and docs/events.md)": to
  docs/*.md;
- a bare `docs/reproduction.md`: to the page of the nearest topic word before it on its line or
  the line above (variant, sector, sanity, robustness, sensitivity, calibration, held-out,
  parent, claim, verdict, ...), else after it on its line or the next. A bare reference with no
  topic word stays (the entry page exists) and is printed as unresolved. (A bare docs/events.md,
  docs/workflow.md or docs/numerics.md stays: the page exists and still holds most of itself.)

Idempotent: a second run changes nothing.
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
OLD = "docs/reproduction.md"
#: each split page -> the pages its sections may be on now, in the order a name is looked for
FAMILIES = {
    "reproduction.md": ("claims.md", "robustness.md", "variants.md", "sensitivity.md",
                        "calibration.md", "leaders.md", "parent_model.md"),
    "events.md": ("events.md", "leader_study.md"),
    "workflow.md": ("workflow.md", "cluster.md"),
    "numerics.md": ("numerics.md", "numerics_study.md"),
}
#: loose section names of docs/reproduction.md used in comments -> its heading meant
ALIASES = {"calibration": "The calibration", "sensitivity": "The sensitivity screen"}
#: section names that name no heading of their page: (page, name) -> the heading meant
RENAMED = {("numerics.md", "time step per experiment"):
           "Each scene run no finer than its statistics need: the time-step check"}
#: topic word (lower case, a regex) -> page, for a bare reference to docs/reproduction.md
TOPICS = [
    (r"variant", "variants.md"), (r"sector", "variants.md"), (r"sanity", "variants.md"),
    (r"symmetri", "variants.md"), (r"open choice", "variants.md"),
    (r"robustness", "robustness.md"), (r"many seeds", "robustness.md"),
    (r"sensitivity", "sensitivity.md"), (r"morris", "sensitivity.md"),
    (r"calibrat", "calibration.md"), (r"held-out", "calibration.md"), (r"ledger", "calibration.md"),
    (r"parent", "parent_model.md"), (r"model this paper's model extends", "parent_model.md"),
    (r"leader prediction", "leaders.md"), (r"what makes a leader", "leaders.md"),
    (r"claim", "claims.md"), (r"verdict", "claims.md"),
]
#: files not rewritten by default: moved by hand with the split, or about the move itself
SKIP = ("docs/", "README.md", "config/README.md", "workflow/report/", "tools/docs-moves.py",
        "tests/docs/")
SPLIT = "|".join(re.escape(p.removesuffix(".md")) for p in FAMILIES)


def slug(heading: str) -> str:
    """GitHub's anchor of a markdown heading."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def page_heads(page: str) -> tuple[list[str], set[str]]:
    """A page's section names (headings without backticks, then bold run-in heads) and anchors."""
    path = DOCS / page
    if not path.is_file():
        sys.exit(f"{path} is missing: this script runs on a checkout with the split docs")
    text = re.sub(r"^```.*?^```", "", path.read_text(), flags=re.M | re.S)
    heads = [m.group(1).strip() for m in re.finditer(r"^#{1,6} (.+)$", text, re.M)]
    bold = [m.group(1) for m in re.finditer(r"\*\*([^*\n]+?)\.?\*\*", text)]
    return [h.replace("`", "") for h in heads] + bold, {slug(h) for h in heads}


HEADS = {}


def heads(page: str):
    if page not in HEADS:
        HEADS[page] = page_heads(page)
    return HEADS[page]


def find_section(old: str, name: str) -> tuple[str, str] | None:
    """(page, name to write) of the section ``name`` of the split page ``old``: on the old page
    itself if it still holds it, else on the first page of its family whose heading begins with it."""
    low = " ".join(name.split()).lower()
    if (old, low) in RENAMED:
        return old, RENAMED[(old, low)]
    if old == "reproduction.md":
        low = ALIASES.get(low, low).lower()
    pages = ((old,) if (DOCS / old).is_file() and old != "reproduction.md" else ()) + FAMILIES[old]
    for page in pages:
        for head in heads(page)[0]:
            plain = re.sub(r"^\d+\.\s+", "", head.lower())
            if head.lower() == low or plain == low:
                return page, name if low == " ".join(name.split()).lower() else head
        for head in heads(page)[0]:
            if head.lower().startswith(low) or re.sub(r"^\d+\.\s+", "", head.lower()).startswith(low):
                return page, name if low == " ".join(name.split()).lower() else head
    return None


def find_anchor(old: str, anchor: str) -> str | None:
    pages = ((old,) if (DOCS / old).is_file() and old != "reproduction.md" else ()) + FAMILIES[old]
    return next((p for p in pages if anchor in heads(p)[1]), None)


SECTION = re.compile(rf"docs/(?P<page>{SPLIT})\.md(?P<sep>(?:,[ \t]*|[ \t]+)(?:\"[ \t]*\n[ \t]*f?\")?)"
                     r"(?P<q>\\?\")(?P<name>[^\"\\]{1,120}?)(?P=q)")
ANCHOR = re.compile(rf"(?P<pre>docs/|(?<![\w/.]))(?P<page>{SPLIT})\.md#(?P<anchor>[\w-]+)")
COMMAND = re.compile(r"(?P<cmd>leadercells\.reporting(?:[ \t]+--?[\w-]+)*(?:[ \t]+README\.md)?)"
                     r"[ \t]+docs/reproduction\.md(?:[ \t]+docs/events\.md)?")
LIST = re.compile(r"README\.md(?:,| and) docs/reproduction\.md(?: and docs/events\.md)?")
BARE = re.compile(r"docs/reproduction\.md(?![#\w])")


def topic(text: str, start: int, end: int) -> str | None:
    """The page of the topic word nearest before ``text[start:end]`` on its line or the line
    above, else nearest after it on its line or the next."""
    inner = text.rfind("\n", 0, start)
    line0 = text.rfind("\n", 0, inner) + 1 if inner > 0 else 0
    inner = text.find("\n", end)
    line1 = text.find("\n", inner + 1) if inner >= 0 else -1
    before = text[line0:start].lower()
    after = text[end:line1 if line1 >= 0 else len(text)].lower()
    best = None
    for word, page in TOPICS:
        for m in re.finditer(word, before):
            if best is None or m.start() > best[0]:
                best = (m.start(), page)
    if best:
        return best[1]
    first = None
    for word, page in TOPICS:
        m = re.search(word, after)
        if m and (first is None or m.start() < first[0]):
            first = (m.start(), page)
    return first[1] if first else None


def rewrite(text: str) -> tuple[str, list[str], list[str]]:
    """``text`` with its references moved; the changes and the unresolved references."""
    changes, left = [], []

    def line_of(pos):
        return text.count("\n", 0, pos) + 1

    def section(m):
        old = f"{m.group('page')}.md"
        hit = find_section(old, m.group("name"))
        if hit is None:
            if old != "reproduction.md":
                left.append(f"{line_of(m.start())}: docs/{old}, \"{m.group('name')}\": no such section")
            return m.group(0)                      # for reproduction.md: a later rule decides
        page, name = hit
        if " ".join(name.split()) == " ".join(m.group("name").split()):
            name = m.group("name")                 # keep the wrapping
        new = f"docs/{page}{m.group('sep')}{m.group('q')}{name}{m.group('q')}"
        if new != m.group(0):
            changes.append(f"{line_of(m.start())}: {m.group(0)!r} -> {new!r}")
        return new

    text = SECTION.sub(section, text)

    def anchor(m):
        old = f"{m.group('page')}.md"
        page = find_anchor(old, m.group("anchor"))
        if page is None:
            left.append(f"{line_of(m.start())}: {m.group(0)}: no such heading")
            return m.group(0)
        new = f"{m.group('pre')}{page}#{m.group('anchor')}"
        if new != m.group(0):
            changes.append(f"{line_of(m.start())}: {m.group(0)!r} -> {new!r}")
        return new

    text = ANCHOR.sub(anchor, text)
    for rx, repl in ((COMMAND, lambda m: f"{m.group('cmd')} docs/*.md"),
                     (LIST, lambda m: "README.md and docs/*.md")):
        def sub(m, repl=repl):
            new = repl(m)
            changes.append(f"{line_of(m.start())}: {m.group(0)!r} -> {new!r}")
            return new
        text = rx.sub(sub, text)

    out, pos = [], 0
    for m in BARE.finditer(text):
        page = topic(text, m.start(), m.end())
        out.append(text[pos:m.start()])
        if page is None:
            left.append(f"{line_of(m.start())}: {OLD} (no topic word near it: left, the entry page)")
            out.append(m.group(0))
        else:
            out.append(f"docs/{page}")
            changes.append(f"{line_of(m.start())}: {OLD} -> docs/{page}")
        pos = m.end()
    out.append(text[pos:])
    return "".join(out), changes, left


def tracked() -> list[Path]:
    files = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True,
                           check=True).stdout.split()
    return [ROOT / f for f in files if not f.startswith(SKIP) and (ROOT / f).is_file()]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("files", nargs="*", type=Path, help="files to rewrite (default: the tracked "
                    "files but the markdown pages and captions moved by hand)")
    ap.add_argument("--check", action="store_true", help="change nothing; exit 1 if a reference is left")
    args = ap.parse_args(argv)
    found = 0
    pages = re.compile(rf"docs/({SPLIT})\.md")
    for path in args.files or tracked():
        try:
            text = path.read_text()
        except UnicodeDecodeError:
            continue
        if not pages.search(text):
            continue
        new, changes, left = rewrite(text)
        rel = path.resolve().relative_to(ROOT) if path.resolve().is_relative_to(ROOT) else path
        for c in changes:
            print(f"{rel}:{c}")
        for u in left:
            print(f"{rel}:{u}", file=sys.stderr)
        found += len(changes)
        if changes and not args.check:
            path.write_text(new)
    if args.check and found:
        print(f"{found} reference(s) to move (python tools/docs-moves.py)", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
