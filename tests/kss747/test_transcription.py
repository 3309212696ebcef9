"""The transcriptions reproduce every number Appendix B prints (docs/sources.md#transcriptions).

The printed object words, locations, flags, EQU/END values and symbol-table entries are
extracted from the OCR text itself (``asm/original/baarspul-1975.txt`` via
``sigma2.asm.appendix_b``);
the three sources are assembled; every printed item must equal what we assemble or be explained by
a row of ``asm/ERRATA.md`` (same part, line, field, OCR text and assembled text). Rows that explain
nothing fail too. The tally is printed (``pytest -s`` shows it).
"""
from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

from sigma2 import isa
from sigma2.asm import appendix_b as ab
from sigma2.asm import assemble_file
from sigma2.asm import transcription as tr
from sigma2.cli import main as sigma2_main

ROOT = Path(__file__).resolve().parents[2]
SEED = ROOT / ab.SEED
ERRATA = ROOT / tr.ERRATA

SOURCES = [ROOT / p for p in tr.PART_SOURCES.values()]


@pytest.fixture(scope="module")
def checked():
    return tr.check_all(ROOT)


@pytest.mark.parametrize("src", SOURCES + [ROOT / f for f in tr.XREF_FILES[1:]],
                         ids=lambda p: p.name)
def test_assembles_with_no_errors(src):
    assert assemble_file(src).errors == []


@pytest.mark.parametrize("src", SOURCES, ids=lambda p: p.name)
def test_cli_assembles_each_source_on_its_own(src):
    """`sigma2 asm asm/MAINMN1.asm --words -`: the source names its own definition files."""
    res = CliRunner().invoke(sigma2_main, ["asm", str(src), "--words", "-"])
    assert res.exit_code == 0, res.output
    lines = res.output.split("\n")
    words = [ln for ln in lines if ln.strip()]
    assert words and all(len(ln.split()) == 3 for ln in words)


def test_every_printed_item_is_reproduced_or_explained(checked):
    tallies, unused, problems, _ = checked
    print()
    for fld, t in tallies.items():
        print(f"  {fld:7s} {t}")
    assert problems == []
    assert unused == [], "ERRATA rows that match no difference"
    unexplained = [d for t in tallies.values() for d in t.unexplained]
    assert unexplained == []


def test_all_printed_words_were_compared(checked):
    """Every word record the OCR prints is in the tally (none skipped)."""
    tallies, _, _, _ = checked
    printed = sum(len(p.words()) for p in ab.parse(SEED).values())
    t = tallies["word"]
    assert t.matched + t.corrected + len(t.unexplained) == printed


def test_every_errata_row_is_well_formed():
    rows = tr.load_errata(ERRATA)
    assert rows, "ERRATA.md has no rows"
    known = set(tr.CHECKED_FIELDS) | {"text", "reconstructed", "table2"}
    for r in rows:
        assert r.field in known, (r.md_line, r.field)
        assert len(r.reason) > 10, f"ERRATA.md:{r.md_line}: a row needs a checkable reason"
        assert r.part in (1, 2, 3)
        if r.field in tr.CHECKED_FIELDS:
            assert r.printed != r.assembled


def test_the_check_can_fail(tmp_path):
    """Change one operand in a copy of MAINMN1 and drop one ERRATA row: both are caught."""
    shutil.copytree(ROOT / "asm", tmp_path / "asm")
    src = tmp_path / "asm" / "MAINMN1.asm"
    text = src.read_text()
    assert "MUL    KP1 " in text
    src.write_text(text.replace("MUL    KP1 ", "MUL    KP2 ", 1))
    rows = tr.load_errata(ERRATA)
    part1 = ab.parse(SEED)[1]
    cmp = tr.compare(part1, assemble_file(src), rows)
    tallies, _ = tr.explain([cmp], rows)
    bad = [d for t in tallies.values() for d in t.unexplained]
    assert [(d.line, d.field) for d in bad] == [("171", "word")]
    # an ERRATA row removed: its difference becomes unexplained
    rows2 = [r for r in rows if not (r.part == 1 and r.line == "83" and r.field == "word")]
    cmp = tr.compare(part1, assemble_file(ROOT / "asm" / "MAINMN1.asm"), rows2)
    tallies, _ = tr.explain([cmp], rows2)
    assert [(d.line, d.printed, d.assembled) for t in tallies.values() for d in t.unexplained] == [
        ("83", "703E", "7D3E")]


def test_missing_page_fills_the_hole_exactly():
    """The reconstructed lines 565-601 (docs/kss-system.md#missing-page): 22 words at 015B..0170,
    starting at the label G03 that the printed symbol table and `BAN G03` point to, ending `STA
    BYDD`; the next printed line (608, `MUL KY12`) keeps its printed location."""
    part1 = ab.parse(SEED)[1]
    printed = part1.numbered()
    asm = assemble_file(ROOT / "asm" / "MAINMN1.asm")
    page = [s for s in asm.statements if s.seq is not None and 565 <= s.seq <= 601]
    assert [s.seq for s in page] == list(range(565, 602))
    words = [w for s in page for w in s.words]
    before, after = printed[564], printed[608]
    assert len(words) == ab.hex_value(after.loc) - ab.hex_value(before.loc) - 1 == 22
    assert [w.loc for w in words] == list(range(ab.hex_value(before.loc) + 1,
                                                ab.hex_value(after.loc)))
    first = next(s for s in page if s.words)
    g03 = next(s for s in part1.symbols if s.name == "G03")
    assert first.line.label.text == "G03" and f"{first.loc:04X}" == g03.value
    last = [s for s in page if s.words][-1]
    assert (last.line.mnemonic.text, last.line.operand.text) == ("STA", "BYDD")
    assert all(isa.decode(w.word).defined for w in words)
    # BAN G03 as printed at line 480 lands on the first reconstructed word
    ban = printed[480]
    assert ab.hex_value(ban.loc) + isa.sext9(ab.hex_value(ban.word)) == first.loc


def test_listing_is_numbered_and_paged_like_appendix_b():
    """`--listing` prints every 1975 line under its printed number (with its location when it
    has a word), and starts a new page (form feed) exactly at the PAGE lines the OCR prints."""
    for num, src in tr.PART_SOURCES.items():
        res = CliRunner().invoke(sigma2_main, ["asm", str(ROOT / src), "--listing", "-"])
        assert res.exit_code == 0
        rows = res.output.split("\n")
        assert "0 ERRORS" in res.output
        asm = assemble_file(ROOT / src)
        seq_loc = {s.seq: s.loc for s in asm.statements if s.seq is not None and s.words}
        part = ab.parse(SEED)[num]
        for rec in part.records:
            if not rec.in_sequence:
                continue
            listed = [r for r in rows if re.match(rf"\f?\s*{rec.line} ", r)]
            assert listed, (num, rec.line)
            if rec.line in seq_loc:
                assert any(f" {seq_loc[rec.line]:04X} " in r for r in listed), (num, rec.line)
            if _norm(rec.text) == "PAGE":
                assert any(r.startswith("\f") for r in listed), (num, rec.line)


def test_readme_tally_is_current(checked):
    """docs/sources.md#transcriptions quotes the tally; it must be the one this test measures."""
    tallies, _, _, _ = checked
    readme = (ROOT / "docs" / "sources.md").read_text()
    for label, fld in (("object words", "word"), ("locations", "loc"), ("flags A/R/E", "flag"),
                       ("symbol-table entries", "symbol"), ("EQU / END values", "value")):
        t = tallies[fld]
        row = next(ln for ln in readme.splitlines() if ln.startswith(f"| {label} ("))
        cells = [c.strip() for c in row.strip("|").split("|")]
        total = t.matched + t.corrected + len(t.unexplained)
        assert cells[0].startswith(f"{label} ({total}"), row
        assert cells[1:4] == [str(t.matched), str(t.corrected), str(len(t.unexplained))], row


def test_missing_page_computes_appendix_a(tmp_path):
    """Run the reconstructed lines 580-601 on the machine (the reference interpreter, docs/isa.md)
    with random inputs: BYDD must be Appendix A eq. 6.7 scaled,
    BYDD = VBCD − KR28·VCSPB·VSNRB + KR12·BROLLM − KY10·BYDM − KY11·BYM with the Table 2 SI
    values KR28 = 1,25, KR12 = 0,625, KY10 = 1,750, KY11 = 1,4244 (word units, inputs small
    enough not to wrap). Bound: each MUL … SALD n / RCPY E keeps the floored high half
    (< 1 LSB); the KR28 term floors twice (< 1·1,25 + 1), the other three once: < 5,25 LSB in
    all."""
    import numpy as np

    from sigma2 import Machine
    from sigma2.isa import signed

    objs = []
    for src in ("MAINMN1", "MOTXREF", "reconstructed/EXTXREF", "reconstructed/FLTXREF"):
        obj = tmp_path / (Path(src).name + ".obj")
        res = CliRunner().invoke(sigma2_main, ["asm", str(ROOT / "asm" / f"{src}.asm"),
                                               "-o", str(obj)])
        assert res.exit_code == 0, res.output
        objs.append(str(obj))
    img = tmp_path / "img.txt"
    res = CliRunner().invoke(sigma2_main, ["link", *objs, "--place", "MAINMN1=2000",
                                           "-o", str(img)])
    assert res.exit_code == 0, res.output
    asm = assemble_file(ROOT / "asm" / "MAINMN1.asm")
    sym = {k: v for k, (v, _) in asm.symbol_table().items()}
    base = 0x2000
    start, end = base + sym["G03"], base + ab.hex_value(ab.parse(SEED)[1].numbered()[608].loc)
    rng = np.random.default_rng(1975)
    worst = 0.0
    for _ in range(100):
        m = Machine()
        m.load_image(img)
        w = {k: int(rng.integers(-2500, 2500)) for k in ("VBCD", "BROLLM", "BYDM", "BYM")}
        theta, phi = rng.uniform(-0.2, 0.2, 2)
        cos_t, sin_p = round(np.cos(theta) * 32767), round(np.sin(phi) * 32767)
        for k in ("VBCD", "BROLLM", "BYDM", "BYM"):
            m.mem[base + sym[k]] = w[k] & 0xFFFF
        m.mem[sym["VCSPB"]] = cos_t & 0xFFFF
        m.mem[sym["VSNRB"]] = sin_p & 0xFFFF
        m.set_register("B", 0x1000)
        m.p = start
        m.run(until=end, max_instructions=50, fast=False)
        assert m.p == end
        got = signed(int(m.mem[sym["BYDD"]]))
        want = (w["VBCD"] - 1.25 * (cos_t / 32768) * sin_p + 0.625 * w["BROLLM"]
                - 1.75 * w["BYDM"] - 1.4244 * w["BYM"])
        worst = max(worst, abs(got - want))
    assert worst < 5.25


def _line_set(cell: str) -> set[int]:
    out: set[int] = set()
    for item in cell.split(","):
        m = re.fullmatch(r"\s*(\d+)(?:-(\d+))?\s*", item)
        if m:
            out.update(range(int(m.group(1)), int(m.group(2) or m.group(1)) + 1))
    return out


def _norm(text: str) -> str:
    return " ".join(text.split())


def test_every_text_change_has_a_row():
    """No silent fixes in the source text either: where the OCR prints text on a numbered line
    and our line differs (blanks aside), an ERRATA `text` row must name that line; a numbered line
    the OCR prints without text (a split page) may only hold more than `*` under such a row too."""
    covered: dict[int, set[int]] = {}
    for r in tr.load_errata(ERRATA):
        if r.field in ("text", "reconstructed"):
            covered.setdefault(r.part, set()).update(_line_set(r.line))
    silent = []
    for num, part in ab.parse(SEED).items():
        asm = assemble_file(ROOT / tr.PART_SOURCES[num])
        ours = {s.seq: _norm(s.text) for s in asm.statements if s.seq is not None}
        for rec in part.records:
            if not rec.in_sequence:
                continue
            printed, mine = _norm(rec.text), ours[rec.line]
            if printed == mine or (not printed and mine == "*"):
                continue
            if rec.line not in covered.get(num, set()):
                silent.append((num, rec.line, printed, mine))
    assert silent == []


@pytest.mark.parametrize("printed, wrong, field", [
    ("135 0051 74F3 A", "135 0051 74F4 A", "word"),      # one digit of a printed word
    ("135 0051 74F3 A", "135 0052 74F3 A", "loc"),       # one digit of a printed location
    ("TIMEUP\t0057 R", "TIMEUP\t0058 R", "symbol"),      # a symbol-table value
    ("12 10A8 0000 A MFXWB", "12 10A8 0001 A MFXWB", "word"),   # Part 3
])
def test_a_wrong_printed_number_in_the_ocr_is_caught(tmp_path, printed, wrong, field):
    """The check reads the numbers from the OCR text: change one printed digit in a copy of the
    seed and exactly that item becomes unexplained (the sources and ERRATA unchanged)."""
    text = SEED.read_text(encoding="utf-8")
    assert text.count(printed) == 1
    seed = tmp_path / "seed.txt"
    seed.write_text(text.replace(printed, wrong), encoding="utf-8")
    tallies, unused, problems, _ = tr.check_all(ROOT, seed)
    bad = [d for t in tallies.values() for d in t.unexplained]
    assert problems == [] and unused == []
    assert len(bad) == 1 and bad[0].field == field


def _fragments(row) -> list[str]:
    """The backticked pieces of a row's 'OCR shows' cell, without the ellipsis (`MR0LL…` →
    MR0LL); read from the raw table line, as the loader strips the outer backticks."""
    lines = ERRATA.read_text(encoding="utf-8").splitlines()
    cell = lines[row.md_line - 1].strip().strip("|").split("|")[4]
    return [f.replace("…", "").strip() for f in re.findall(r"`([^`]*)`", cell)]


def test_every_changed_word_is_named_by_its_row():
    """A range row must not hide a second, unnamed fix: on a line whose printed text we changed,
    every printed word we replaced or dropped is named (as OCR text) by a row covering that line."""
    import difflib
    rows = [r for r in tr.load_errata(ERRATA) if r.field in ("text", "reconstructed")]
    unnamed = []
    for num, part in ab.parse(SEED).items():
        asm = assemble_file(ROOT / tr.PART_SOURCES[num])
        ours = {s.seq: _norm(s.text) for s in asm.statements if s.seq is not None}
        for rec in part.records:
            printed = _norm(rec.text)
            if not rec.in_sequence or not printed or printed == ours[rec.line]:
                continue
            frags = [f for r in rows if r.part == num and rec.line in _line_set(r.line)
                     for f in _fragments(r)]
            pw, mw = printed.split(), ours[rec.line].split()
            sm = difflib.SequenceMatcher(a=pw, b=mw, autojunk=False)
            for op, i1, i2, _, _ in sm.get_opcodes():
                for tok in pw[i1:i2] if op in ("replace", "delete") else []:
                    if not any(f and (f in tok or tok in f) for f in frags):
                        unnamed.append((num, rec.line, tok))
    assert unnamed == []
