"""Every link of the documentation resolves, and no page of docs/ is longer than it should be.

In every tracked markdown file (README.md, config/README.md, docs/*.md): each relative link
``[text](path#anchor)`` and image names an existing file and, for a markdown target, one of its
heading anchors (GitHub's: lower case, punctuation dropped, spaces to hyphens, ``-1`` for a repeat);
each reference written as text, ``docs/<page>.md``, ``docs/<page>.md#anchor`` or
``docs/<page>.md, "Section"`` (the project's way of pointing into a page), names an existing page
and one of its headings (a heading that begins with the quoted name, its number aside: "12.
Randomness"; or a bold run-in head such as ``**Which claims conflict.**``). The report captions (workflow/report/*.rst) are held to the same
textual references.

The code, config and workflow files are held to the same textual references by
``test_every_reference_in_code_resolves``, and none may point at docs/reproduction.md (the entry
page for readers; code points at the page of its topic).
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

ROOT = next(p for p in Path(__file__).resolve().parents if (p / "pyproject.toml").is_file())
#: the longest a page of docs/ may be (issue 33: one question per page)
MAX_LINES = 400
#: pages longer than MAX_LINES that issue 33's docs branch could not split (docs/model.md was
#: being edited on another branch), each held at its length of then: it may shrink, never grow
LONG_PAGES: dict[str, int] = {}

LINK = re.compile(r"!?\[(?:[^\]\n]|\n(?!\n))*\]\((?P<target>[^)\s]+)\)")
TEXT_REF = re.compile(r"(?<![\w/.])docs/(?P<page>[\w-]+\.md)(?:#(?P<anchor>[\w-]+)"
                      r"|(?:,[ \t]*|[ \t]+)\\?\"(?P<name>[^\"\\]{1,120}?)\\?\")?")


def tracked(*patterns: str) -> list[Path]:
    try:
        out = subprocess.run(["git", "ls-files", *patterns], cwd=ROOT, capture_output=True,
                             text=True, check=True).stdout.split()
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("not a git checkout")
    return [ROOT / f for f in out if (ROOT / f).is_file()]


def slug(heading: str) -> str:
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def outside_fences(text: str) -> str:
    """``text`` with its fenced code blocks blanked (their lines kept, empty)."""
    out, fenced = [], False
    for line in text.split("\n"):
        if line.lstrip().startswith("```"):
            fenced = not fenced
            out.append("")
            continue
        out.append("" if fenced else line)
    return "\n".join(out)


def headings(path: Path) -> list[str]:
    return [m.group(1).strip() for m in
            re.finditer(r"^#{1,6} (.+?)#*$", outside_fences(path.read_text()), re.M)]


def anchors(path: Path) -> set[str]:
    seen, out = {}, set()
    for head in headings(path):
        base = slug(head)
        n = seen.get(base, 0)
        out.add(base if n == 0 else f"{base}-{n}")
        seen[base] = n + 1
    return out


def sections(path: Path) -> list[str]:
    """The names a ``docs/<page>.md, "Section"`` reference may give: the headings (backticks
    dropped) and the bold run-in heads."""
    text = outside_fences(path.read_text())
    bold = [m.group(1) for m in re.finditer(r"\*\*([^*\n]+?)\.?\*\*", text)]
    return [h.replace("`", "") for h in headings(path)] + bold


def names_a_section(path: Path, name: str) -> bool:
    name = " ".join(name.split()).lower()
    return any(re.sub(r"^\d+\.\s+", "", s.lower()).startswith(name) or s.lower().startswith(name)
               for s in sections(path))


def link_problems(path: Path) -> list[str]:
    """The relative links of one markdown file that do not resolve."""
    text = outside_fences(path.read_text())
    bad = []
    for m in LINK.finditer(text):
        target = m.group("target")
        if re.match(r"[a-z]+:", target):
            continue                                        # http:, https:, mailto:
        file, _, anchor = target.partition("#")
        dest = (path.parent / file).resolve() if file else path
        where = f"{path.relative_to(ROOT)}:{text.count(chr(10), 0, m.start()) + 1}"
        if not dest.exists():
            bad.append(f"{where}: {target}: no such file")
        elif anchor and dest.suffix == ".md" and anchor not in anchors(dest):
            bad.append(f"{where}: {target}: no heading #{anchor} in {dest.relative_to(ROOT)}")
    return bad


def reference_problems(path: Path) -> list[str]:
    """The textual references ``docs/<page>.md[#anchor | , "Section"]`` of one file that do not
    resolve."""
    try:
        text = path.read_text()
    except UnicodeDecodeError:
        return []
    bad = []
    for m in TEXT_REF.finditer(text):
        page = ROOT / "docs" / m.group("page")
        where = f"{path.relative_to(ROOT)}:{text.count(chr(10), 0, m.start()) + 1}"
        if not page.is_file():
            bad.append(f"{where}: docs/{m.group('page')}: no such page")
        elif m.group("anchor") and m.group("anchor") not in anchors(page):
            bad.append(f"{where}: docs/{m.group('page')}#{m.group('anchor')}: no such heading")
        elif m.group("name") and not names_a_section(page, m.group("name")):
            bad.append(f"{where}: docs/{m.group('page')}, \"{m.group('name')}\": no such section")
    return bad


def markdown_files() -> list[Path]:
    return tracked("*.md")


def test_every_link_of_the_markdown_resolves():
    bad = [b for path in markdown_files() for b in link_problems(path)]
    assert not bad, "\n".join(bad)


def test_every_docs_reference_of_the_markdown_and_the_report_resolves():
    bad = [b for path in markdown_files() + tracked("workflow/report/*.rst")
           for b in reference_problems(path)]
    assert not bad, "\n".join(bad)


def test_no_page_of_docs_is_longer_than_its_limit():
    long = []
    for path in sorted((ROOT / "docs").glob("*.md")):
        n = len(path.read_text().splitlines())
        if n > LONG_PAGES.get(path.name, MAX_LINES):
            long.append(f"docs/{path.name}: {n} lines (limit {LONG_PAGES.get(path.name, MAX_LINES)})")
    assert not long, long


def test_the_map_names_every_page():
    """docs/README.md lists every page of docs/ (the question each answers)."""
    text = (ROOT / "docs" / "README.md").read_text()
    listed = {m.group("target").partition("#")[0] for m in LINK.finditer(text)}
    missing = [p.name for p in (ROOT / "docs").glob("*.md") if p.name != "README.md"
               and p.name not in listed]
    assert not missing, missing


def test_every_reference_in_code_resolves():
    """src/, tests/, workflow/, benchmarks/, tools/ and config/*.yaml: each docs/<page>.md
    reference resolves, and none points at docs/reproduction.md (the entry is for readers; code
    points at the page of its topic)."""
    files = [p for p in tracked("src", "tests", "workflow", "benchmarks", "tools", "config",
                                "Snakefile", "pyproject.toml")
             if p.suffix not in (".md", ".rst") and p.name != "test_links.py"]
    bad = [b for path in files for b in reference_problems(path)]
    bad += [f"{p.relative_to(ROOT)}: points at docs/reproduction.md" for p in files
            if "docs/reproduction.md" in p.read_text(errors="replace")]
    assert not bad, "\n".join(bad)
