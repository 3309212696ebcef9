"""The docs stay true to the code and to themselves.

Every [A] rule is tagged at one place and listed in docs/machine.md; every file the how-to-change
checklist names exists; the README is short and docs/index.md links every page; every relative
link of the README and of docs/ resolves (the file exists, and a Markdown target has the anchor,
a GitHub heading slug or an explicit ``<a id>``); every ``docs/`` path and section that a
docstring or comment cites exists; and nothing cites a document outside the repository or an
issue number (docs/how-to-change.md#house-rules), but the history notes of docs/.
"""
from __future__ import annotations

import re
from pathlib import Path

import pytest

from sigma2 import isa

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
HOMES = ("cpu.py", "semantics.py", "alu.py", "isa.py", "timing.py", "asm/dec.py")
CODE = ("sigma2", "kss747", "tests", "tools", "asm", ".ci")
OUTSIDE = re.compile(r"\b(?:ISA|KSS-SYSTEM|DEVELOPERS)\.(?:md|MD)\b|(?i:\bissues?[\s-]+\d)")
# The sections of docs/ that are history notes: they name the old citations to map them.
HISTORY = {"docs/isa.md": ("departures", "citation-map"),
           "docs/kss-system.md": ("corrections", "citation-map")}
# The 1975 listings' own document-issue line (the report's, not ours) is not a citation.
LISTING_ISSUE = re.compile(r"^\*\s+ISSUE \d\s")


def markdown_files() -> list[Path]:
    return [ROOT / "README.md", *sorted(DOCS.glob("*.md"))]


def code_files() -> list[Path]:
    files = []
    for folder in CODE:
        for path in sorted((ROOT / folder).rglob("*")):
            if path.is_file() and "original" not in path.relative_to(ROOT).parts and \
                    path.suffix in (".py", ".asm", ".md", ".toml", ".json", ".xml", "") and \
                    "__pycache__" not in path.parts:
                files.append(path)
    return files + [ROOT / "pyproject.toml"]


def prose(text: str) -> str:
    """A Markdown text without its fenced code blocks (their lines kept, blank)."""
    out, fenced = [], False
    for line in text.split("\n"):
        if line.startswith("```"):
            fenced = not fenced
            out.append("")
            continue
        out.append("" if fenced else line)
    return "\n".join(out)


def slug(heading: str) -> str:
    """GitHub's anchor for a heading: markup and punctuation dropped, lower case, blanks to
    hyphens."""
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", heading.strip())
    text = re.sub(r"<[^>]+>", "", text).lower()
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def anchors(text: str) -> set[str]:
    """The anchors of a Markdown page: explicit ``<a id="...">`` and heading slugs (a repeated
    slug gets -1, -2 ... as on GitHub)."""
    body = prose(text)
    found = set(re.findall(r'<a id="([^"]+)"></a>', body))
    seen: dict[str, int] = {}
    for heading in re.findall(r"^#{1,6} (.+)$", body, re.M):
        base = slug(heading)
        n = seen.get(base, 0)
        found.add(base if n == 0 else f"{base}-{n}")
        seen[base] = n + 1
    return found


def links(path: Path) -> list[tuple[int, str]]:
    """(line, target) of every relative link and image of a Markdown file, outside code."""
    found = []
    for number, line in enumerate(prose(path.read_text(encoding="utf-8")).split("\n"), 1):
        for target in re.findall(r"\]\(([^)\s]+)\)", line):
            if not re.match(r"[a-z]+:", target):
                found.append((number, target))
    return found


def resolve(source: Path, target: str) -> str | None:
    """None if a link from ``source`` to ``target`` resolves, else what is missing."""
    path, _, anchor = target.partition("#")
    page = (source.parent / path).resolve() if path else source
    if not page.exists():
        return f"{target}: no such file"
    if anchor:
        if page.suffix != ".md":
            return f"{target}: an anchor into a file that is not Markdown"
        if anchor not in anchors(page.read_text(encoding="utf-8")):
            return f"{target}: no anchor #{anchor} in {page.relative_to(ROOT)}"
    return None


def test_every_assumption_is_tagged_at_exactly_one_place():
    tags = {}
    for name in HOMES:
        text = (ROOT / "sigma2" / name).read_text()
        for group in re.findall(r"\[A: ([a-z0-9, -]+)\]", text):
            for key in group.split(","):
                tags.setdefault(key.strip(), []).append(name)
    for key in isa.ASSUMPTIONS:
        assert len(tags.get(key, [])) == 1, (key, tags.get(key))
    assert set(tags) == set(isa.ASSUMPTIONS)


def test_the_machine_page_lists_every_assumption():
    page = (DOCS / "machine.md").read_text(encoding="utf-8")
    for key, rule in isa.ASSUMPTIONS.items():
        assert f"| `{key}` | {rule} |" in page


def test_how_to_change_names_files_that_exist():
    """The checklist of docs/how-to-change.md: every file it tells a maintainer to edit or run
    is there, so the checklist cannot silently go stale when a module moves."""
    text = (DOCS / "how-to-change.md").read_text(encoding="utf-8")
    paths = {p for p in re.findall(r"`([\w./*-]+\.(?:py|asm))`", text) if "/" in p}
    assert len(paths) >= 15
    for path in paths:
        assert list(ROOT.glob(path)), path


def test_the_readme_is_short_and_the_index_links_every_page():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert len(readme.splitlines()) <= 200
    assert "(docs/index.md)" in readme
    index = DOCS / "index.md"
    linked = {(DOCS / t.partition("#")[0]).resolve() for _, t in links(index)}
    pages = {p.resolve() for p in DOCS.glob("*.md")} - {index.resolve()}
    assert not pages - linked, sorted(p.name for p in pages - linked)


@pytest.mark.parametrize("path", markdown_files(), ids=lambda p: p.name)
def test_every_relative_link_resolves(path):
    found = links(path)
    missing = [f"{path.relative_to(ROOT)}:{n}: {why}" for n, target in found
               if (why := resolve(path, target))]
    assert not missing, missing


def cited_docs(text: str) -> list[tuple[int, str]]:
    """(line, ``docs/...`` path with its anchor) of every docs/ citation in a text."""
    return [(number, m) for number, line in enumerate(text.split("\n"), 1)
            for m in re.findall(r"(?<![\w/.])docs/[\w./-]*[\w](?:#[\w-]+)?", line)]


def test_every_docs_section_the_code_cites_exists():
    """A docstring or comment that cites a page and section of docs/ (``docs/isa.md#dec``) or
    any file there names a file that exists and an anchor the page has; so do the pages
    themselves, in their prose."""
    texts = {path: path.read_text(encoding="utf-8") for path in code_files()}
    texts.update({path: prose(path.read_text(encoding="utf-8")) for path in markdown_files()})
    count, missing = 0, []
    for path, text in texts.items():
        for number, cited in cited_docs(text):
            count += 1
            if (why := resolve(ROOT / "README.md", cited)):
                missing.append(f"{path.relative_to(ROOT)}:{number}: {why}")
    assert count > 150
    assert not missing, missing


def history_lines(path: Path, text: str) -> set[int]:
    """The line numbers of the history sections of a docs page (HISTORY)."""
    names = HISTORY.get(str(path.relative_to(ROOT)), ())
    lines, inside = set(), False
    for number, line in enumerate(text.split("\n"), 1):
        anchor = re.match(r'<a id="([^"]+)"></a>$', line)
        if anchor:
            inside = anchor.group(1) in names
        if inside:
            lines.add(number)
    return lines


def test_nothing_cites_an_outside_document_or_an_issue_number():
    """The outside pages (OUTSIDE: the machine model, the interface notes and the developers'
    page as they were before docs/) are not in the repository, and a tracker's number means
    nothing to a reader of a clone: a citation names the page and section of docs/ (or states
    the rule). Only the history notes of docs/ name the old citations."""
    found = []
    for path in code_files() + markdown_files():
        text = path.read_text(encoding="utf-8")
        allowed = history_lines(path, text)
        lines = text.split("\n")
        for match in OUTSIDE.finditer(text):
            number = text.count("\n", 0, match.start()) + 1
            line = lines[number - 1]
            if number in allowed or (path.suffix == ".asm" and LISTING_ISSUE.match(line)):
                continue
            found.append(f"{path.relative_to(ROOT)}:{number}: {line.strip()[:80]}")
    assert not found, found


def test_a_readme_section_the_code_cites_is_in_the_readme():
    """The README keeps only the set-up and the main job; code that cites a section of it by
    name (README "Name") names one it has, not one that moved to docs/."""
    headings = {h.strip() for h in re.findall(r"^#{1,6} (.+)$",
                                              prose((ROOT / "README.md").read_text()), re.M)}
    stale = [f"{path.relative_to(ROOT)}: {name}" for path in code_files()
             for name in re.findall(r'README,? "([^"]+)"', path.read_text(encoding="utf-8"))
             if path.name != "test_docs.py" and name not in headings]
    assert not stale, stale


def test_no_source_line_is_over_100_characters():
    """The house style (docs/how-to-change.md#house-rules) keeps every line of Python at most
    100 characters."""
    long = [f"{path.relative_to(ROOT)}:{number}"
            for folder in ("sigma2", "kss747", "tests", "tools")
            for path in sorted((ROOT / folder).rglob("*.py"))
            for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1)
            if len(line) > 100]
    assert not long, long
