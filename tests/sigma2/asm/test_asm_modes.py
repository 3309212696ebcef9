"""Address-mode selection and operand forms (docs/isa.md#mode-choice), one test per rule."""
import pytest

from sigma2.asm import assemble_lines

XREF_LIKE = [
    "ACTFLG04 EQU X'0FE0'", "PROGRETN EQU X'FD'", "BASE10 EQU X'BD'", "MFZWB EQU X'10AA'",
    "FLT EQU X'0851'",
]


def assemble(*body, asect=False):
    lines = list(XREF_LIKE) + [" ASECT" if asect else " CSECT"] + list(body) + [" END"]
    a = assemble_lines(lines, "t.asm")
    return a


def words(*body, **kw):
    a = assemble(*body, **kw)
    assert not a.errors, [str(e) for e in a.errors]
    return [w.word for w in a.words]


def errors(*body, **kw):
    return [(e.line - len(XREF_LIKE) - 1, e.column, e.message)
            for e in assemble(*body, **kw).errors]


def test_page_zero_absolute_symbol_is_mode_0000():
    assert words(" LDA BASE10") == [0x80BD]


def test_page_zero_wins_over_p_relative_when_both_reach():
    # absolute code at 00B0: BASE10 = 00BD is 13 words ahead, yet page zero is chosen
    assert words(" ORG X'00B0'", " LDA BASE10", asect=True) == [0x80BD]


def test_absolute_symbol_is_never_p_relative_from_relocatable_code():
    # CSECT offset 0FD0 and ACTFLG04 = 0FE0 look 16 apart, but the load address is not known
    assert words(" ORG X'0FD0'", " LDA ACTFLG04", " ADRL ACTFLG04") == [0x8C01, 0x0FE0]


def test_explicit_indirect_in_page_zero_is_0100():
    assert words(" B *PROGRETN") == [0x44FD]


def test_relocatable_symbol_in_reach_is_p_relative_both_signs():
    assert words("L LDA L", " LDA L", " B $+255", " B $-256") == [0x8800, 0x89FF, 0x48FF, 0x4900]


def test_relocatable_p_relative_indirect_and_indexed():
    assert words(" LDA *$+5,1", " LDA $-1,1") == [0x8E05, 0x8BFF]


def test_base_window_after_base_directive():
    assert words(" BASE X'1000'", " LDA MFZWB+1,1", " STA X'10FF'") == [0x83AB, 0xE1FF]


def test_base_directive_emits_nothing_and_can_be_cancelled():
    assert errors(" BASE X'1000'", " LDA MFZWB", " BASE", " LDA MFZWB")[0][:2] == (4, 6)


def test_far_symbol_goes_through_the_programs_adrl_word_without_star():
    # Part 1 line 27: LDA ACTFLG04 at 0000 with ADRL ACTFLG04 at 00C9 → 8CC9
    assert words("MAIN LDA ACTFLG04", " ORG X'00C9'", " ADRL ACTFLG04")[0] == 0x8CC9


def test_far_symbol_indexed_through_adrl_is_1101():
    assert words(" STA FLT,1", " ADRL FLT")[0] == 0xEE01


def test_external_symbol_goes_through_adrl():
    # Part 2 line 633: STA MOTION,1 at 017C, ADRL MOTION at 0184 → EE08
    assert words(" SREF MOTION", " ORG X'017C'", " STA MOTION,1", " ORG X'0184'",
                 " ADRL MOTION") == [0xEE08, 0x0000]


def test_adrl_word_is_found_by_value_and_nearest_is_used():
    w = words(" ADRL FLT", " LDA FLT", " ORG X'0100'", " LDA FLT", " ADRL FLT")
    assert w == [0x0851, 0x8DFF, 0x8C01, 0x0851]


def test_adrl_words_are_looked_up_by_value_not_scanned():
    """Defect: each out-of-reach reference compared its target with every ADRL word of the
    module (8,000 ADRLs + 1,000 LDAs took 1.9 s); the words are indexed by value, so a
    reference reads only its own value's words (a mapping that refuses a scan suffices), and
    the nearest one that reaches is still chosen (docs/isa.md#mode-adrl)."""
    from sigma2.asm.encode import Context, encode_memory
    from sigma2.asm.expressions import Value
    from sigma2.asm.lexer import Field
    from sigma2.asm.opcodes import INSTRUCTIONS

    class NoScan(dict):
        def __iter__(self):
            raise AssertionError("the ADRL words were scanned")
        keys = values = items = __iter__

    def fail(column, message):
        raise AssertionError(message)
    target, here = Value(0x0851), Value(0x0100, "T")
    adrls = NoScan({target: [Value(0x0000, "T"), Value(0x0101, "T"), Value(0x0300, "T")],
                    Value(0x0852): [Value(0x0100, "T")]})
    ctx = Context(here, None, adrls, lambda tokens, column: target, lambda name: None, fail)
    word = encode_memory(INSTRUCTIONS["LDA"].bits, Field("FLT", 10), ctx)
    assert word == INSTRUCTIONS["LDA"].bits | 0x0C01         # indirect, P-relative +1: 0101


def test_nothing_reaches_is_a_located_error():
    (line, column, message), = errors("   LDA   ACTFLG04")
    assert (line, column) == (1, 10) and "no ADRL word" in message


def test_adrl_out_of_reach_is_a_located_error():
    (line, column, message), = errors(" LDA FLT", " ORG X'0200'", " ADRL FLT")
    assert (line, column) == (1, 6) and "ADRL word" in message and "out of reach" in message


def test_explicit_indirect_far_is_an_error_not_double_indirection():
    (line, column, message), = errors(" LDA *FLT", " ADRL FLT")
    assert (line, column) == (1, 7) and "indirect" in message


def test_explicit_b_tag_is_base_mode_with_displacement():
    assert words(" LDA X'A8',,1", " LDA *X'A8',1,1", " LDA X'FF',1,1") == [0x81A8, 0x87A8, 0x83FF]


def test_b_tag_displacement_out_of_range_is_an_error():
    assert "0..255" in errors(" LDA X'100',,1")[0][2]


def test_absolute_section_p_relative_to_its_own_labels():
    assert words(" ORG X'0300'", "L LDA L", " B L") == [0x8800, 0x49FF]


def test_relocatable_target_in_another_section_needs_an_adrl():
    e = errors(" LDA OTHER", "S CSECT", "OTHER DATA 0")
    assert e and "out of reach" in e[0][2]


@pytest.mark.parametrize("source, word", [
    (" BIX $-2", 0x67FE), (" BAZ $+2", 0x6402), (" BNO $", 0x6000), (" BAN $+255", 0x6EFF),
    (" BXNC $-256", 0x6B00), (" BEN $+1", 0x6C01), (" BNC $+3", 0x6203), (" BXNO $+1", 0x6801),
])
def test_conditional_branches(source, word):
    assert words(source) == [word]


def test_branch_out_of_reach_and_to_absolute_from_csect_are_errors():
    assert "away" in errors(" BAZ $+256")[0][2]
    assert "not in this section" in errors(" BAZ X'10'")[0][2]


@pytest.mark.parametrize("source, word", [
    (" RCPY E,A", 0x74F6), (" RADDI *T,A", 0x7D7B), (" RADDI *E,T", 0x7D3E),
    (" RCPYI P,L", 0x75A1), (" RCPY L,P", 0x7492), (" RCPY *Z,A", 0x74F8),
    (" RADD E,T", 0x7C36), (" RADDC E,A", 0x7E76), (" RCPY A,B", 0x74D7), (" RCPY 6,7", 0x74F6),
    (" RCPY X1,X2", 0x74D4),
])
def test_copy_forms(source, word):
    assert words(source) == [word]


def test_register_names_defined_as_symbols_are_used_and_listed():
    a = assemble_lines(["A EQU 7", "E EQU 6", " RCPY E,A", " END"], "t.asm")
    assert [w.word for w in a.words] == [0x74F6]
    assert {"A", "E"} <= set(a.symbol_table())


def test_copy_register_errors():
    assert "undefined symbol Q" in errors(" RCPY E,Q")[0][2]
    assert "register expected" in errors(" RCPY 8,A")[0][2]
    assert "two registers" in errors(" RCPY E")[0][2]


@pytest.mark.parametrize("source, word", [
    (" SALD 3", 0x20A3), (" SALS 1", 0x2021), (" SARS 31", 0x201F), (" SCLD 0", 0x20E0),
    (" SALD 3,1", 0x22A3), (" SALD 3,,1", 0x21A3), (" SALD 3,1,1", 0x23A3),
])
def test_shifts(source, word):
    assert words(source) == [word]


def test_shift_count_range():
    assert "0..31" in errors(" SALD 32")[0][2]


@pytest.mark.parametrize("source, word", [
    (" RD X'C0'", 0x10C0), (" WD X'41'", 0x0041), (" SIO", 0x1041), (" TIO", 0x1042),
    (" TDV", 0x1044), (" HIO", 0x1048), (" AIO", 0x1050), (" RD $+3", 0x1803),
])
def test_direct_control(source, word):
    assert words(source) == [word]


def test_index_tag_must_be_one():
    assert "tag must be 1" in errors(" LDA X'10',2")[0][2]


def test_symbols_have_eight_significant_characters():
    # Part 1 line 53: B TRANSFORM reaches the label TRANSFOR
    assert words(" B TRANSFORM", "TRANSFOR LDA $") == [0x4801, 0x8800]
