"""Directives, symbols, expressions and their located errors (docs/assembler.md#directives,
docs/isa.md#assembler)."""
import pytest

from sigma2.asm import assemble_lines, check
from sigma2.asm.listing import listing_text
from sigma2.errors import SourceErrors


def assemble(*lines):
    return assemble_lines(list(lines), "t.asm")


def words(*lines):
    a = assemble(*lines)
    assert not a.errors, [str(e) for e in a.errors]
    return [(w.section, w.loc, w.word, w.value.flag) for w in a.words]


def messages(*lines):
    return [(e.line, e.column, e.message) for e in assemble(*lines).errors]


def test_data_values_hex_negative_and_lists():
    assert words("T DATA 0,-20,X'0880',X'7FFF'", " END") == [
        ("T", 0, 0, "A"), ("T", 1, 0xFFEC, "A"), ("T", 2, 0x0880, "A"), ("T", 3, 0x7FFF, "A")]


def test_data_of_relocatable_and_external_values_are_flagged():
    assert words(" REF EXT", "L DATA L+2,EXT+1", " END") == [("T", 0, 2, "R"), ("T", 1, 1, "E")]


def test_adrl_assembles_the_address_with_its_flag():
    assert words("X EQU X'0851'", " SREF MZ", "L ADRL X", " ADRL MZ", " ADRL L", " END") == [
        ("T", 0, 0x0851, "A"), ("T", 1, 0, "E"), ("T", 2, 0, "R")]


def test_res_reserves_and_labels_the_current_location():
    a = check(assemble("KSCALE RES 0", "K DATA 1", " RES 3", "L DATA 2", " END"))
    assert a.symbol_table()["KSCALE"] == (0, "R") and a.symbol_table()["L"] == (4, "R")


def test_org_in_csect_and_asect():
    assert words(" CSECT", " ORG X'0010'", " DATA 1", " ASECT", " ORG X'10A8'", " DATA 2",
                 " CSECT", " DATA 3", " END") == [
        ("T", 0x10, 1, "A"), ("ASECT", 0x10A8, 2, "A"), ("T", 0x11, 3, "A")]


def test_named_sections_and_absolute_labels():
    a = check(assemble("PROG CSECT", "L DATA 1", "TAB ASECT", " ORG X'10A8'", "M DATA 2", " END"))
    assert [(w.section, w.loc) for w in a.words] == [("PROG", 0), ("TAB", 0x10A8)]
    table = a.symbol_table()
    assert table["L"] == (0, "R") and table["M"] == (0x10A8, "A")


def test_equ_forward_chain_relocatable_and_absolute():
    a = check(assemble(" LDA KP3", "KP3 EQU KPRJ3", "KPRJ3 EQU X'CE'", "KR1 EQU KP1",
                       "KP1 DATA 0", " END"))
    assert [w.word for w in a.words] == [0x80CE, 0]
    assert a.symbol_table()["KR1"] == (1, "R") and a.symbol_table()["KP3"] == (0xCE, "A")


def test_base_with_symbol_value():
    assert words("$BASE8 EQU X'0800'", " BASE $BASE8", " ADD X'0820'", " END")[0][2] == 0xA120


def test_dollar_is_the_line_address_and_expressions():
    assert words(" ORG 4", "A DATA $,$+2*3,A-$,-(2+3),X'10'*2-1", " END") == [
        ("T", 4, 4, "R"), ("T", 5, 10, "R"), ("T", 6, 0, "A"), ("T", 7, 0xFFFB, "A"),
        ("T", 8, 31, "A")]


def test_def_ref_sref_and_entry():
    a = check(assemble(" DEF MAIN", " REF A1", " SREF MOTION,MZ", "MAIN DATA 0", " END MAIN"))
    assert [s.name for s in a.defs] == ["MAIN"]
    strengths = {n: s.strength for n, s in a.symbols.items() if s.flag == "E"}
    assert strengths == {"A1": "REF", "MOTION": "SREF", "MZ": "SREF"}
    assert a.entry.offset == 0 and a.entry.section == "T"


def test_lines_after_end_are_not_assembled():
    assert words(" DATA 1", " END", "garbage here") == [("T", 0, 1, "A")]


def test_symbol_characters_of_the_listing():
    a = check(assemble("BIT4&8 DATA 1", "20ITERS DATA -20", "$BASE8 EQU 8", "A@#:_ DATA 0",
                       " LDA BIT4&8", " LDA 20ITERS", " END"))
    assert {"BIT4&8", "20ITERS", "$BASE8", "A@#:_"} <= set(a.symbols)


@pytest.mark.parametrize("lines, where, text", [
    (["L DATA 1", "L DATA 2"], (2, 1), "duplicate definition of L (first defined at line 1)"),
    (["TRANSFORM DATA 1", "TRANSFOR DATA 2"], (2, 1), "duplicate definition of TRANSFOR"),
    ([" LDA NOWHERE"], (1, 6), "undefined symbol NOWHERE"),
    ([" FOO 1"], (1, 2), "unknown mnemonic FOO"),
    (["123 DATA 1"], (1, 1), "is a number"),
    (["A+B DATA 1"], (1, 1), "not a symbol"),
    ([" EQU 5"], (1, 2), "EQU needs a label"),
    (["X EQU Y", "Y EQU X"], (1, 7), "EQU cycle: X -> Y -> X"),
    ([" RES N", "N EQU 1"], (1, 6), "must be defined before this line"),
    ([" RES -1"], (1, 6), "RES needs an absolute count"),
    ([" DATA"], (1, 6), "DATA needs an operand"),
    ([" DATA 70000"], (1, 7), "does not fit"),
    ([" DATA X'12345'"], (1, 7), "bad hexadecimal"),
    (["L DATA L+L"], (1, 9), "cannot add two relocatable"),
    (["L DATA 2*L"], (1, 9), "only absolute values can be multiplied"),
    ([" REF E", "L DATA L-E"], (2, 9), "not known until load time"),
    (["L DATA -L"], (1, 8), "only an absolute value can be negated"),
    ([" DATA (1"], (1, 9), "')' expected"),
    ([" DATA 1 2"], None, None),                    # '2' is comment: no error
    ([" DATA 1)"], (1, 8), "unexpected ')'"),
    ([" DATA 1%"], (1, 8), "unexpected character"),
    ([" DEF NOSUCH"], (1, 6), "DEF NOSUCH"),
    ([" ORG X'10'", " DATA 1", " ORG X'10'", " DATA 2"], (4, 2), "already holds line 2"),
    (["S CSECT", "S ASECT"], (2, 3), "was opened as CSECT"),
    ([" ASECT", " ORG X'FFFF'", " DATA 1,2"], (3, 2), "passes X'FFFF'"),
])
def test_located_errors(lines, where, text):
    found = messages(*lines, " END")
    if where is None:
        assert found == []
        return
    assert any((l, c) == where and text in m for l, c, m in found), found


def test_missing_end_and_all_errors_reported():
    found = messages(" LDA A1", " LDA A2", " BOGUS")
    assert [(l, m.split()[0]) for l, c, m in found] == [
        (1, "undefined"), (2, "undefined"), (3, "END"), (3, "unknown")]


def test_check_raises_source_errors():
    with pytest.raises(SourceErrors) as info:
        check(assemble(" LDA A1", " END"))
    assert str(info.value) == "t.asm:1:6: undefined symbol A1"


def test_card_sequence_field_is_ignored_and_kept():
    line = "L        DATA     1         COMMENT".ljust(72) + "      42"
    a = check(assemble(line, " END"))
    assert a.statements[0].seq == 42 and a.statements[1].seq is None
    assert [w.word for w in a.words] == [1]


def test_xref_include_line(tmp_path):
    (tmp_path / "defs").mkdir()
    (tmp_path / "defs" / "X.asm").write_text(" ASECT\n ORG X'10A8'\nMFXWB DATA 0\nA EQU 7\n"
                                             "UNUSED EQU 1\n END\n")
    src = tmp_path / "P.asm"
    src.write_text("*#XREF defs/X.asm\n LDA X'A8',,1\n BASE X'1000'\n STA MFXWB\n"
                   " RCPY A,A\n END\n")
    from sigma2.asm import assemble_file
    a = check(assemble_file(str(src)))
    assert [w.word for w in a.words] == [0x81A8, 0xE1A8, 0x74F7]
    assert a.symbol_table() == {"MFXWB": (0x10A8, "X"), "A": (7, "X")}


def test_xref_errors_are_located_in_their_files(tmp_path):
    (tmp_path / "X.asm").write_text(" ASECT\nV DATA Q\nR CSECT\n END\n")
    (tmp_path / "P.asm").write_text("*#XREF X.asm\n*#XREF NONE.asm\n*#XREF P.asm\nV DATA 1\n END\n")
    from sigma2.asm import assemble_file
    a = assemble_file(str(tmp_path / "P.asm"))
    found = [(e.file.rsplit("/", 1)[-1], e.line, e.column, e.message.split(" ", 1)[-1])
             for e in a.errors]
    assert sorted(found) == [                         # each error once, in its own file
        ("P.asm", 2, 7, f"file {tmp_path / 'NONE.asm'}: cannot read source: No such file or "
                        "directory"),                            # missing X-REF file, at its line
        ("P.asm", 3, 7, "includes itself"),                        # self-inclusion refused
        ("P.asm", 4, 1, "definition of V (first defined at " + str(tmp_path / "X.asm") + ":2)"),
        ("X.asm", 2, 8, "symbol Q"),                               # error inside the X-REF file
        ("X.asm", 3, 1, "symbol R is not absolute (use ASECT)")]
    rows = listing_text(a).split("\n")
    assert rows[rows.index("   3             *#XREF P.asm") + 1] == \
        f"*** ERROR column 7: {tmp_path / 'P.asm'} includes itself"


@pytest.mark.parametrize("data, where, text", [
    (b" DATA 1\n\xe9 END\n", (2, 1), "byte X'E9' is not UTF-8"),
    (b" DATA 1\n END\x00\x00\n", (2, 5), "control character X'00'"),
    (bytes(range(256)), (1, 1), "control character X'00'"),
], ids=["latin-1", "nul", "all-bytes"])
def test_a_binary_or_non_utf8_file_is_one_located_error(tmp_path, data, where, text):
    from sigma2.asm import read_lines
    from sigma2.errors import SourceError
    path = tmp_path / "bin.asm"
    path.write_bytes(data)
    with pytest.raises(SourceError) as info:
        read_lines(str(path))
    assert (info.value.line, info.value.column) == where and text in info.value.message


def test_a_byte_order_mark_is_not_part_of_the_first_line(tmp_path):
    from sigma2.asm import read_lines
    path = tmp_path / "bom.asm"
    path.write_bytes(b"\xef\xbb\xbfL DATA 1\r\n END\r\n")
    assert read_lines(str(path)) == ["L DATA 1", " END"]
