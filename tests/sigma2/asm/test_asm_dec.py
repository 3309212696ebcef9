"""DEC constants (docs/isa.md#dec): the examples, every DEC line of Appendix B, and the errors."""
import re
from pathlib import Path

import pytest

from sigma2.asm import assemble_lines
from sigma2.asm.dec import DecError, dec_word

SEED = Path(__file__).resolve().parents[3] / "asm" / "original" / "baarspul-1975.txt"

# OCR misreadings of the printed words / operands in the seed copy, corrected (the transcription
# issue lists them in asm/ERRATA.md): 8↔B, 0↔D in the word column, B1 read as 81.
OCR_WORD_FIXES = {("KX11", "4A68"): "4A6B", ("KP1", "1000"): "1DDD", ("KP20", "0844"): "0B44"}
OCR_OPERAND_FIXES = {"-25E-281": "-25E-2B1"}


@pytest.mark.parametrize("text, word", [
    ("1E-1B1", 0x199A), ("-03E-2B3", 0xE148), ("233332E-6B2", 0x7777),   # docs/isa.md#dec examples
    ("8E-1", 0x6666), ("-125E-3B1", 0xE000), (".5", 0x4000), ("-1", 0x8000), ("0", 0),
    ("25E-2B-1", 0x1000), ("1B-1", 0x4000), ("1.5E-1", 0x1333), ("5E-1", 0x4000),
])
def test_dec_rule(text, word):
    assert dec_word(text) == word


def test_dec_rounds_to_nearest_ties_away_from_zero():
    # 3E-5 × 2^15 = 0.98304 → 1;  1.5 / 2^15 and -1.5 / 2^15 are exact ties → ±2
    assert dec_word("3E-5") == 1
    assert dec_word("45776367E-12") == 1          # 1.49999... / 2^15 → 1 (below the tie)
    tie = "457763671875E-16"                      # exactly 1.5 / 2^15
    assert dec_word(tie) == 2 and dec_word("-" + tie) == 0xFFFE


@pytest.mark.parametrize("text", ["1", "-1.0001", "2E-1B3", "1E", "X'12'", "1.2.3", "", "B1"])
def test_dec_errors(text):
    with pytest.raises(DecError):
        dec_word(text)


def listing_dec_lines():
    lines = SEED.read_text(encoding="utf-8").splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("APPENDIX B, PART 1"))
    pattern = re.compile(r"([0-9A-F]{4})\s+A\s+(\S+)\s+DEC\s+(\S+)")
    found = []
    for line in lines[start:]:
        m = pattern.search(line)
        if m:
            word, label, operand = m.groups()
            operand = OCR_OPERAND_FIXES.get(operand, operand)
            found.append((label, operand, int(OCR_WORD_FIXES.get((label, word), word), 16)))
    return found


def test_all_52_listing_dec_lines():
    found = listing_dec_lines()
    assert len(found) == 52
    for label, operand, word in found:
        assert dec_word(operand) == word, (label, operand)


def test_huge_exponents_are_errors_at_once():
    assert dec_word("1E-999") == 0 and dec_word("-1E-999") == 0
    assert dec_word("1E300B-997") == (10 ** 300 * 2 + 2 ** 982) // 2 ** 983   # 10^300 / 2^982
    for text in ("1E99999999", "1E-99999999", "1B99999999", "1E1000"):
        with pytest.raises(DecError, match="exponent beyond"):
            dec_word(text)
    with pytest.raises(DecError) as info:
        dec_word("1E99")
    assert str(info.value) == "DEC constant '1E99' does not fit in a word"


def test_dec_directive_lists_and_locates_errors():
    a = assemble_lines(["K DEC 1E-1B1,-03E-2B3", " DEC 5E-1,9", " END"], "t.asm")
    assert [w.word for w in a.words] == [0x199A, 0xE148]
    assert [(e.line, e.column) for e in a.errors] == [(2, 11)]
    assert "does not fit" in a.errors[0].message
