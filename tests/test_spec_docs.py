"""The specification pages stay true to the code: ``docs/isa.md`` (the machine model) and
``docs/kss-system.md`` (the programs' interface).

Checked: every link and cited anchor of the two pages resolves (``tests/test_docs.py`` checks the
same of every page); every [A] rule key the code cites has its anchor in docs/isa.md;
the generated tables of docs/kss-system.md are what ``tools/kss_system_table.py`` prints from
``kss747`` today; every test, file and symbol the pages name exists; and the interface claim
that a frame does not depend on the registers and indicators it starts with
(docs/kss-system.md#carry-over).
"""
from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import numpy as np
import pytest

from sigma2 import isa

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
PAGES = ("isa.md", "kss-system.md")
CODE = ("sigma2", "kss747", "tests", "tools")


def read(name: str) -> str:
    return (DOCS / name).read_text(encoding="utf-8")


def slug(heading: str) -> str:
    """GitHub's anchor for a heading: lower case, punctuation dropped, blanks to hyphens."""
    text = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return text.replace(" ", "-")


def anchors(text: str) -> set[str]:
    """The anchors of a Markdown page: explicit ``<a id="...">`` and heading slugs."""
    found = set(re.findall(r'<a id="([^"]+)"></a>', text))
    found |= {slug(h) for h in re.findall(r"^#{1,6} (.+)$", text, re.M)}
    return found


def targets(name: str) -> list[tuple[str, str]]:
    """(page, anchor) of every link and every cited docs/ page and anchor of a page; page
    relative to the repository, anchor "" for a link to a whole page."""
    text = read(name)
    found = []
    for target in re.findall(r"\]\(([^)\s]+)\)", text):
        if "://" in target:
            continue
        path, _, anchor = target.partition("#")
        found.append((f"docs/{path}" if path else f"docs/{name}", anchor))
    for path, anchor in re.findall(r"`(docs/[\w-]+\.md)(?:#([\w-]+))?`", text):
        found.append((path, anchor))
    return found


@pytest.mark.parametrize("name", PAGES)
def test_every_link_and_cited_anchor_resolves(name):
    """The citation maps of docs/isa.md and docs/kss-system.md name anchors that exist."""
    found = targets(name)
    assert len(found) > 20
    missing = []
    for path, anchor in found:
        page = ROOT / path
        if not page.exists():
            missing.append(f"{path} (no such page)")
            continue
        if anchor and anchor not in anchors(page.read_text(encoding="utf-8")):
            missing.append(f"{path}#{anchor}")
    assert not missing, missing


def cited_rule_keys() -> dict[str, list[str]]:
    """{key: [file:line, ...]} of every rule key the code cites: ``[A: <key>, ...]`` tags,
    ``(rule <key>)`` and "assumption <key>" mentions, and the keys of ``isa.ASSUMPTIONS``."""
    cited: dict[str, list[str]] = {key: ["sigma2.isa.ASSUMPTIONS"] for key in isa.ASSUMPTIONS}
    patterns = (r"\[A: ([a-z0-9, -]+)\]", r"\(rule ([a-z0-9-]+)\)",
                r"assumption ([a-z0-9]+(?:-[a-z0-9]+)+|timing)\b")
    for folder in CODE:
        for path in sorted((ROOT / folder).rglob("*.py")):
            for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
                for pattern in patterns:
                    for group in re.findall(pattern, line):
                        for key in group.split(","):
                            where = f"{path.relative_to(ROOT)}:{number}"
                            cited.setdefault(key.strip(), []).append(where)
    return cited


def test_every_rule_key_the_code_cites_has_an_anchor_in_the_machine_model():
    page = read("isa.md")
    found = anchors(page)
    cited = cited_rule_keys()
    assert len(cited) >= len(isa.ASSUMPTIONS) == 15
    assert not {k: w for k, w in cited.items() if k not in found}
    for key in isa.ASSUMPTIONS:                      # and the page says it is an assumption
        assert f"[A: `{key}`]" in page, key


def load_tool():
    spec = importlib.util.spec_from_file_location("kss_system_table",
                                                  ROOT / "tools" / "kss_system_table.py")
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    return tool


def test_generated_tables_are_what_the_tool_prints_from_kss747_today():
    tool = load_tool()
    generated = tool.tables()
    assert tool.page_blocks(read("kss-system.md")) == generated, (
        "docs/kss-system.md is stale: python tools/kss_system_table.py --write")
    from kss747 import variables
    rows = [r for r in generated["variables"].splitlines()[2:]]
    assert [r.split(" | ")[0].lstrip("| ") for r in rows] == list(variables.VARIABLES)


def test_the_tool_sees_a_stale_table_and_rewrites_it(tmp_path, monkeypatch, capsys):
    tool = load_tool()
    page = tmp_path / "kss-system.md"
    stale = read("kss-system.md").replace("| MFXWB | input | 10A8", "| MFXWB | input | 10A9")
    page.write_text(stale, encoding="utf-8")
    monkeypatch.setattr(tool, "PAGE", page)
    monkeypatch.setattr(tool, "ROOT", tmp_path)
    assert tool.main(["--check"]) == 1
    assert "variables DIFFER" in capsys.readouterr().out
    assert tool.main(["--write"]) == 0
    assert page.read_text(encoding="utf-8") == read("kss-system.md")
    assert tool.main(["--check"]) == 0
    page.write_text("no markers\n", encoding="utf-8")
    assert tool.main(["--check"]) == 1
    assert "Error: kss-system.md: no generated block 'link'" in capsys.readouterr().err


@pytest.mark.parametrize("name", PAGES)
def test_every_test_and_file_the_pages_name_exists(name):
    text = read(name)
    missing = []
    for path, test in re.findall(r"`(tests/[\w/]+\.py)::(\w+)`", text):
        source = ROOT / path
        if not source.exists() or not re.search(rf"^def {test}\(", source.read_text(
                encoding="utf-8"), re.M):
            missing.append(f"{path}::{test}")
    spans = re.findall(r"`((?:sigma2|kss747|tests|tools|asm|docs)/[\w./-]+?)(?::\d+)?`", text)
    for path in spans:
        if not (ROOT / path).exists():
            missing.append(path)
    assert not missing, missing


def test_a_frame_does_not_depend_on_the_registers_and_indicators_it_starts_with():
    """docs/kss-system.md#carry-over: random registers and indicators before every frame of a
    moving flight leave every word of memory as the plain protocol leaves it."""
    from kss747 import harness
    from sigma2 import Machine
    addresses, words = harness.input_words("aileron-step", 2.0)
    image = harness.build_image()
    rng = np.random.default_rng(5)

    def fly(scramble: bool) -> np.ndarray:
        m = Machine()
        m.mem[:] = image.memory
        memory = []
        for frame_words in words:
            m.mem[addresses] = frame_words
            if scramble:
                for register in "LTXBEA":
                    m.set_register(register, int(rng.integers(0, 0x10000)))
                m.ov, m.c = int(rng.integers(0, 2)), int(rng.integers(0, 2))
            m.p = harness.FRAME_START
            assert m.run(until=harness.FRAME_END, max_instructions=harness.BUDGET_PER_FRAME,
                         fast=False).value == "breakpoint"
            memory.append(m.mem.copy())
        return np.array(memory)

    plain = fly(False)
    assert (plain[-1] != plain[0]).any()                   # the flight moves
    assert np.array_equal(fly(True), plain)
