"""The listing (Appendix B layout), its symbol table (EBCDIC order) and the --words table."""
from sigma2.asm import assemble_lines
from sigma2.asm.listing import listing_text, words_text
from sigma2.asm.symbols import ebcdic_key

SOURCE = [
    "*      KSS B-747 MAIN MOTION SIMULATION. PART 1",
    "         SREF     MZ",
    "         CSECT",
    "MAINMN1  LDA      ACTFLG04      FLIGHT OR TOTAL FREEZE ?".ljust(72) + "      27",
    "         PAGE",
    "KSCALE   RES      0",
    "KP14     EQU      MAINMN1",
    "ACTFLG04 EQU      X'0FE0'",
    "         DATA     1,2",
    "         ADRL     ACTFLG04",
    "         ADRL     MZ",
    "         END",
]


def test_listing_lines_follow_appendix_b():
    """A file with card sequence numbers prints them, and a blank number for a card without."""
    text = listing_text(assemble_lines(SOURCE, "m.asm"))
    rows = text.split("\n")
    assert rows[0] == "                 *      KSS B-747 MAIN MOTION SIMULATION. PART 1"
    assert rows[3] == "  27 0000 8C03 A MAINMN1  LDA      ACTFLG04      FLIGHT OR TOTAL FREEZE ?"
    assert rows[4] == "\f                          PAGE"
    assert rows[5] == "     0001        KSCALE   RES      0"
    assert rows[6] == "          0000 R KP14     EQU      MAINMN1"
    assert rows[8:10] == ["     0001 0001 A          DATA     1,2", "     0002 0002 A"]
    assert rows[11] == "     0004 0000 E          ADRL     MZ"
    assert rows[12] == "          0000 A          END"
    assert rows[14] == "0 ERRORS"
    assert rows[16] == ("ACTFLG04 0FE0 A   KP14     0000 R   KSCALE   0001 R   MAINMN1  0000 R")
    assert rows[17] == "MZ       0004 E"


def test_listing_marks_errors_and_counts_them():
    """(Also: a file without sequence numbers is numbered by its running line count.)"""
    text = listing_text(assemble_lines([" LDA NOWHERE", " DATA 1", " BOGUS", " END"], "e.asm"))
    rows = text.split("\n")
    assert rows[0] == "   1 0000         LDA NOWHERE"
    assert rows[1] == "*** ERROR column 6: undefined symbol NOWHERE"
    assert rows[2] == "   2 0001 0001 A  DATA 1"
    assert "*** ERROR column 2: unknown mnemonic BOGUS" in rows
    assert "2 ERRORS" in rows


def test_symbol_table_is_in_ebcdic_order():
    names = ["KP1", "KP13", "KP2", "KPRJ3", "$BASE8", "BIT4&8", "A", "20ITERS", "Z"]
    assert sorted(names, key=ebcdic_key) == ["$BASE8", "A", "BIT4&8", "KPRJ3", "KP1", "KP13",
                                             "KP2", "Z", "20ITERS"]


def test_words_table():
    assert words_text(assemble_lines(SOURCE, "m.asm")).split("\n")[:3] == [
        "M 0000 8C03", "M 0001 0001", "M 0002 0002"]
