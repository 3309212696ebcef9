"""The OCR extractor ``sigma2.asm.appendix_b``: it must read what Appendix B prints, no more.

These tests hold the parser to the seed copy in ``asm/original/`` and to small synthetic pages
with the OCR's quirks (tabs vs blanks, fences, bullets, torn columns).
"""
from __future__ import annotations

from pathlib import Path

import pytest

from sigma2.asm import appendix_b as ab

ROOT = Path(__file__).resolve().parents[2]
SEED = ROOT / ab.SEED


@pytest.fixture(scope="module")
def parts():
    return ab.parse(SEED)


@pytest.mark.parametrize("text, kind, loc, word, flag, rest", [
    ("113 003B 81AB A\tLDA\tUWD\tW-AXIS X ACCEL.", "word", "003B", "81AB", "A",
     "LDA UWD W-AXIS X ACCEL."),
    ("67 0017 81AB A TRANSFOR LDA      UWD      W-Axis X ACCEL.", "word", "0017", "81AB", "A",
     "TRANSFOR LDA UWD W-Axis X ACCEL."),
    ("262\t0092\t81B9 A\tYAWCHAN\tLDA\tMYAWDM", "word", "0092", "81B9", "A", "YAWCHAN LDA MYAWDM"),
    ("564\t0151\t883F\tA\tLDA MYOM", "word", "0151", "883F", "A", "LDA MYOM"),
    ("362\t0004 R KP14\tEQU\tKP13", "value", "0004", None, "R", "KP14 EQU KP13"),
    ("726\t10CE\tA KP3\tEQU\tKPRJ3", "value", "10CE", None, "A", "KP3 EQU KPRJ3"),
    ("324\t00B6\tKSCALE\tRES\t0", "loc", "00B6", None, None, "KSCALE RES 0"),
    ("374\t000F FFEC A 20ITERS\tDATA\t-20", "word", "000F", "FFEC", "A", "20ITERS DATA -20"),
    ("425 00FE 8DC4 A G02", "word", "00FE", "8DC4", "A", "G02"),
    ("426 00FF 3DC3 A", "word", "00FF", "3DC3", "A", ""),
    ("417", "none", None, None, None, ""),
    ("37                                     PAGE", "none", None, None, None, "PAGE"),
    ("2 0000 A END", "value", "0000", None, "A", "END"),
])
def test_record_fields(text, kind, loc, word, flag, rest):
    r = ab.parse_record(1, ab.clean(text), 1)
    assert (r.kind, r.loc, r.word, r.flag, r.text) == (kind, loc, word, flag, rest)


def test_clean_strips_ocr_wrapping():
    assert ab.clean("```") == ""
    assert ab.clean("\u2022\t\tSPECIFIC FORCE ERRORS") == "*  SPECIFIC FORCE ERRORS"
    assert (ab.clean("$UBCD = UBD - (((VPR*VPR)+(VHR*VHR))*KUBC)$")
            == "UBCD = UBD - (((VPR*VPR)+(VHR*VHR))*KUBC)")
    assert ab.clean("147\t0059 6203 A\tBNC\t\\$+3") == "147 0059 6203 A BNC $+3"


def test_not_a_record():
    assert ab.parse_record(1, "1KEY-IN", 1) is None
    assert ab.parse_record(1, "LDA BXM M/S PART", 1) is None


def test_three_parts_found(parts):
    assert sorted(parts) == [1, 2, 3]


def test_numbering_is_contiguous_except_the_lost_page(parts):
    """Parts 2 and 3 are numbered 1..N without a gap; Part 1 lacks exactly one block of lines
    (the missing page, docs/kss-system.md#missing-page: 565-601)."""
    for num, part in parts.items():
        numbers = [r.line for r in part.records if r.in_sequence]
        assert numbers == sorted(set(numbers)), f"part {num}: numbers repeat or go back"
        missing = sorted(set(range(1, max(numbers) + 1)) - set(numbers))
        if num == 1:
            assert missing == list(range(565, 602))
        else:
            assert missing == []


def test_stray_numbers_are_flagged(parts):
    """A torn comment ('1 SECOND'), a page number ('5') and the console lines after Part 3 end
    up as numbers that do not continue the sequence: flagged, never silently dropped."""
    stray = {(r.part, r.line, r.text) for p in parts.values() for r in p.records
             if not r.in_sequence}
    assert (1, 1, "SECOND") in stray
    assert (3, 2, "END") in stray
    assert all(r.kind == "none" or r.text == "END"
               for p in parts.values() for r in p.records if not r.in_sequence)


def test_locations_run_on(parts):
    """Consecutive printed words are at consecutive locations except where the OCR damaged the
    location; at least 95 % of the steps must be +1, which a mis-split column would break."""
    for num, part in parts.items():
        words = part.words()
        steps = [(ab.hex_value(b.loc) or -1) - (ab.hex_value(a.loc) or -1)
                 for a, b in zip(words, words[1:])]
        assert sum(s == 1 for s in steps) >= 0.95 * len(steps), num


def test_every_printed_word_has_a_flag(parts):
    for part in parts.values():
        for r in part.words():
            assert r.flag in ("A", "R", "X", "E"), (r.part, r.line)
            assert ab.HEX4.match(r.word)


def test_symbol_tables(parts):
    """Parts 1 and 2 print a symbol table; every entry is NAME VALUE FLAG. Part 3 prints none."""
    assert parts[3].symbols == []
    for num in (1, 2):
        syms = parts[num].symbols
        assert len(syms) > 100
        assert all(ab.HEX4.match(s.value) and s.flag in "ARXE" for s in syms)
        names = [s.name for s in syms]
        assert any(n.startswith("MAINMN") for n in names)


def test_synthetic_page(tmp_path):
    """Fences, blank-column pages, a split page and a symbol table in one small file."""
    seed = tmp_path / "seed.txt"
    seed.write_text("\n".join([
        "intro text 12 34",
        "APPENDIX B, PART 1", "", "```",
        "1      *      TITLE",
        "2 0000 8CC9 A MAIN LDA      ACTFLG04      FREEZE ?",
        "```", "",
        "3", "4 0001 98C9 A", "", "AND BIT4&8", "",
        "5\t0002\t6402 A\tBAZ\tNOFRZE",
        "0 ERRORS", "EQUALS ERROR MAIN", "",
        "A\t0007 X\tMAIN\t0000 R",
        "APPENDIX B, PART 2",
        "1 * X",
    ]), encoding="utf-8")
    parts = ab.parse(seed)
    p1 = parts[1]
    assert [(r.line, r.kind) for r in p1.records] == [(1, "none"), (2, "word"), (3, "none"),
                                                      (4, "word"), (5, "word")]
    assert [(s.name, s.value, s.flag) for s in p1.symbols] == [("A", "0007", "X"),
                                                               ("MAIN", "0000", "R")]
    assert [r.line for r in parts[2].records] == [1]
