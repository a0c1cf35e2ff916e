#!/usr/bin/env python3
"""Rewrite references to docs/reproduction.md to the page that now holds what they point at.

docs/reproduction.md was split into one page per question (issue 33): docs/claims.md,
docs/robustness.md, docs/variants.md, docs/sensitivity.md, docs/calibration.md, docs/leaders.md
and docs/parent_model.md; docs/reproduction.md stays as the short entry that says which page
answers what. The markdown pages and the report captions were moved by hand with the split (and
tests/docs/test_links.py checks them); this script rewrites every other file (docstrings, error
messages, comments, schema descriptions, generated headers):

    python tools/docs-moves.py            # rewrite the tracked files, print each change
    python tools/docs-moves.py --check    # change nothing; exit 1 if a reference is left
    python tools/docs-moves.py FILE ...   # only these files (markdown too, if named)

A reference is moved by what it names:

- (and one dangling name of another page: docs/numerics.md, "Time step per experiment", to the
  heading it means, "Each scene run no finer than its statistics need: the time-step check")
- `docs/reproduction.md#anchor` and `docs/reproduction.md, "Section"` (quotes plain or escaped,
  the name possibly wrapped over lines, or the quote opening the next Python string): to the page
  whose heading (or bold run-in head, "Which claims conflict") is that section, found in the
  pages themselves; the loose names "Calibration" and "Sensitivity" are aliases;
- the reporting command line `python -m leadercells.reporting ... docs/reproduction.md
  [docs/events.md]` and "README.md(,| and) docs/reproduction.md( and docs/events.md)": to "README.md and docs/*.md";
- a bare `docs/reproduction.md`: to the page of the nearest topic word before it on its line or
  the line above (variant, sector, sanity, robustness, sensitivity, calibration, held-out,
  parent, claim, verdict, ...), else after it on its line or the next. A bare reference with no
  topic word stays (the entry page exists) and is printed as unresolved.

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
#: the pages the old one was split into, in the order a section name is looked for
PAGES = ("claims.md", "robustness.md", "variants.md", "sensitivity.md", "calibration.md",
         "leaders.md", "parent_model.md")
#: loose section names used in comments for a heading of the old page
ALIASES = {"calibration": "The calibration", "sensitivity": "The sensitivity screen",
           "the sensitivity": "The sensitivity screen", "robustness": "Verdicts on many seeds",
           "what the default pipeline gives": "What the default pipeline gives (at 16 h; mean +- sd over runs)"}
#: a section name is kept as written where the heading begins with it ("What the default pipeline
#: gives"), else replaced by the heading ("Calibration" -> "The calibration")
#: section names of other pages that name no heading there: (page, name) -> the heading meant
RENAMED = {("numerics.md", "time step per experiment"):
           "Each scene run no finer than its statistics need: the time-step check"}
#: topic word (lower case, a regex) -> page, for a bare reference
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


def slug(heading: str) -> str:
    """GitHub's anchor of a markdown heading."""
    text = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return text.replace(" ", "-")


def targets() -> tuple[dict, dict]:
    """Section name (lower case) -> (page, heading as written), and anchor -> page, from the
    pages: their headings and their bold run-in heads (``**Name.**``)."""
    names, anchors = {}, {}
    for page in PAGES:
        path = DOCS / page
        if not path.is_file():
            sys.exit(f"{path} is missing: this script runs on a checkout with the split docs")
        text = path.read_text()
        for m in re.finditer(r"^#{2,6} (.+)$", text, re.M):
            head = m.group(1).strip()
            plain = head.replace("`", "")
            names.setdefault(plain.lower(), (page, plain))
            anchors.setdefault(slug(head), page)
        for m in re.finditer(r"\*\*([^*\n]+?)\.?\*\*", text):
            names.setdefault(m.group(1).lower(), (page, m.group(1)))
    for alias, head in ALIASES.items():
        if head.lower() in names:
            names.setdefault(alias, names[head.lower()])
    return names, anchors


SECTION = re.compile(r"docs/(?P<page>reproduction|numerics)\.md(?P<sep>,?[ \t]*(?:\"[ \t]*\n[ \t]*f?\")?)"
                     r"(?P<q>\\?\")(?P<name>[^\"\\]{1,120}?)(?P=q)")
ANCHOR = re.compile(r"(?P<pre>docs/|(?<![\w/.]))reproduction\.md#(?P<anchor>[\w-]+)")
COMMAND = re.compile(r"(?P<cmd>leadercells\.reporting(?:[ \t]+--?[\w-]+)*(?:[ \t]+README\.md)?)"
                     r"[ \t]+docs/reproduction\.md(?:[ \t]+docs/events\.md)?")
LIST = re.compile(r"README\.md(?P<sep>,| and) docs/reproduction\.md(?: and docs/events\.md)?")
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


def rewrite(text: str, names: dict, anchors: dict) -> tuple[str, list[str], list[str]]:
    """``text`` with its references moved; the changes and the unresolved references."""
    changes, left = [], []

    def line_of(pos):
        return text.count("\n", 0, pos) + 1

    def section(m):
        name = " ".join(m.group("name").split())
        if m.group("page") != "reproduction":
            head = RENAMED.get((f"{m.group('page')}.md", name.lower()))
            hit = None if head is None else (f"{m.group('page')}.md", head)
        else:
            hit = names.get(name.lower())
        if hit is None:
            return m.group(0)                      # not a section name: a later rule decides
        page, head = hit
        keep = name if head.lower().startswith(name.lower()) else head
        if "\n" in m.group("name") and keep == name:
            keep = m.group("name")                 # keep the wrapping
        new = f"docs/{page}{m.group('sep')}{m.group('q')}{keep}{m.group('q')}"
        changes.append(f"{line_of(m.start())}: {m.group(0)!r} -> {new!r}")
        return new

    text = SECTION.sub(section, text)

    def anchor(m):
        page = anchors.get(m.group("anchor"))
        if page is None:
            left.append(f"{line_of(m.start())}: unknown anchor #{m.group('anchor')}")
            return m.group(0)
        new = f"{m.group('pre')}{page}#{m.group('anchor')}"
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
    names, anchors = targets()
    found = 0
    for path in args.files or tracked():
        try:
            text = path.read_text()
        except UnicodeDecodeError:
            continue
        if "reproduction.md" not in text and not any(name in text.lower() for _, name in RENAMED):
            continue
        new, changes, left = rewrite(text, names, anchors)
        rel = path.resolve().relative_to(ROOT) if path.resolve().is_relative_to(ROOT) else path
        for c in changes:
            print(f"{rel}:{c}")
        for u in left:
            print(f"{rel}:{u}", file=sys.stderr)
        found += len(changes)
        if changes and not args.check:
            path.write_text(new)
    if args.check and found:
        print(f"{found} reference(s) to {OLD} to move (python tools/docs-moves.py)", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
