"""The card rule (docs/isa.md#cards, docs/assembler.md#lines): columns 1-72 are the statement, 73-80
the sequence field; ASCII digits only; operand text past column 72 is ignored but never silently
(docs/isa.md#cards)."""
import pytest
from click.testing import CliRunner

from sigma2.asm import assemble_file, assemble_lines
from sigma2.asm.listing import listing_text
from sigma2.cli import main

OK = ["         LDA  1", "         END"]


def card(statement: str, sequence: str) -> str:
    """A line with ``statement`` in columns 1-72 and ``sequence`` from column 73 on."""
    return f"{statement:<72}{sequence}"


@pytest.mark.parametrize("sequence", ["²", "٣٤", "¹²³", "1²", "００１２"])
def test_non_ascii_digits_in_the_sequence_field_are_no_number(sequence):
    """ASCII digits in the sequence field (docs/isa.md#cards): '²'.isdigit() is true, int('²')
    raises; only 0-9 make a number."""
    a = assemble_lines([card(OK[0], sequence), OK[1]], "ok.asm")
    assert a.errors == [] and a.warnings == []
    assert a.statements[0].seq is None and a.statements[0].words[0].word == 0x8001


def test_a_long_sequence_field_is_columns_73_to_80_only():
    """4301+ digits past column 72 hit Python's int-digit limit; the field is 8 columns."""
    a = assemble_lines([card(OK[0], "00000042" + "1" * 5000), OK[1]], "ok.asm")
    assert a.errors == [] and a.statements[0].seq == 42


def test_a_number_literal_is_bounded_with_a_located_error():
    a = assemble_lines(["\tDATA\t" + "9" * 5000, "\tEND"], "ok.asm")
    assert [(e.line, e.column) for e in a.errors] == [(1, 7)]
    assert "does not fit in a word (at most 65535)" in a.errors[0].message
    assert "(66 digits)" in a.errors[0].message           # 72 - 6 columns reach the number
    assert assemble_lines(["         DATA 000000065535", "         END"], "ok.asm").errors == []


def test_non_ascii_digits_are_not_numbers_in_operands_or_dec():
    a = assemble_lines(["         DATA ٣", "         DEC  ٣E-1", "         END"], "ok.asm")
    assert [(e.line, e.column) for e in a.errors] == [(1, 15), (2, 15)]
    assert "unexpected character '٣'" in a.errors[0].message
    assert "bad DEC constant" in a.errors[1].message


DATA_SPILL = "         DATA " + "11," * 19 + "1"           # the operand ends in column 72


def test_operand_running_past_column_72_is_a_located_warning():
    """Text past column 72 (docs/isa.md#cards): DATA 11,...,11,12 one column over assembled 0001
    with no word."""
    assert len(DATA_SPILL) == 72
    a = assemble_lines([DATA_SPILL + "2", "         END"], "spill.asm")
    assert a.errors == [] and a.statements[0].words[-1].word == 0x0001   # the card rule stays
    assert [(w.line, w.column) for w in a.warnings] == [(1, 73)]
    assert a.warnings[0].message == ("the operand runs on past column 72: '2' in columns "
                                     "73-80 is ignored")
    assert a.statements[0].seq is None                   # that 2 is no sequence number
    listing = listing_text(a)
    assert "*** WARNING column 73: the operand runs on" in listing
    assert "\n0 ERRORS\n1 WARNING\n" in listing


@pytest.mark.parametrize("lines, column, text", [
    ([card("X        CSECT", ""), card("         END", "X")], 73, "END has no operand"),
    ([card("         BASE", "X'100'"), OK[1]], 73, "BASE has no operand"),
    ([card(" " * 62 + "LDA      1", "23"), OK[1]], 73, "the operand runs on"),
])
def test_other_operand_text_in_columns_73_80_is_warned(lines, column, text):
    a = assemble_lines(lines, "w.asm")
    assert [w.column for w in a.warnings] == [column] and text in a.warnings[0].message


@pytest.mark.parametrize("lines", [
    [card(OK[0], "00000010"), card(OK[1], "20")],                # card numbers
    [card(OK[0], "KSS00010"), OK[1]],                           # a deck name with the number
    [card("* A COMMENT LINE", "ANYTHING"), *OK],
    [card("         LDA  1       A COMMENT REACHING COLUMN 72 AND BEYOND", "X"), OK[1]],
    [card("         END", "90")],                                 # END with a line number
])
def test_sequence_numbers_and_comments_get_no_warning(lines):
    a = assemble_lines(lines, "ok.asm")
    assert a.errors == [] and a.warnings == []


@pytest.mark.parametrize("source", ["asm/MAINMN1.asm", "asm/MAINMN2.asm", "asm/MOTXREF.asm"])
def test_the_1975_listings_assemble_without_errors_or_warnings(source):
    """Their columns 73-80 hold the report's line numbers (docs/sources.md)."""
    a = assemble_file(source)
    assert a.errors == [] and a.warnings == []
    assert sum(s.seq is not None for s in a.statements) > 80


def test_asm_cli_prints_the_warning_on_stderr_and_succeeds(tmp_path):
    src = tmp_path / "spill.asm"
    src.write_text(DATA_SPILL + "2\n         END\n")
    result = CliRunner().invoke(main, ["asm", str(src), "-o", str(tmp_path / "s.obj")])
    assert result.exit_code == 0
    assert result.stderr == (f"{src}:1:73: warning: the operand runs on past column 72: '2' in "
                             "columns 73-80 is ignored\n")


@pytest.mark.parametrize("mnemonic", ["ſTA", "bıx", "ＬＤＡ"])
def test_non_ascii_letters_do_not_fold_into_a_mnemonic(mnemonic):
    """'ſ'.upper() is 'S' and 'ı'.upper() is 'I' in Python: 'ſTA' assembled as STA."""
    a = assemble_lines([f"         {mnemonic}  1", OK[1]], "ok.asm")
    assert [(e.line, e.column, e.message) for e in a.errors] == [
        (1, 10, f"unknown mnemonic {mnemonic}")]
    assert assemble_lines(["         sta  1", OK[1]], "ok.asm").errors == []   # ASCII folds


def test_a_statement_after_end_is_warned_once():
    """docs/assembler.md#dialect-assumptions: lines after END are ignored; a statement there was
    dropped without a word."""
    a = assemble_lines([OK[0], OK[1], "* A COMMENT", "", "         DATA 5", "X        DATA 6"],
                       "ok.asm")
    assert a.errors == [] and len(a.words) == 1
    assert [(w.line, w.column, w.message) for w in a.warnings] == [
        (5, 10, "statements after END (line 2) are ignored, from this one on")]
    assert "ERROR line" not in listing_text(a) and "*** WARNING line 5 column 10" in listing_text(a)
