"""Disassembly in the 1975 assembler's syntax (docs/isa.md#assembler), one case per operand form."""
from __future__ import annotations

import pytest

from sigma2 import isa
from sigma2.disasm import disassemble


@pytest.mark.parametrize("word, text", [
    (0x80BD, "LDA X'00BD'"),            # page zero (Part 1 line 34)
    (0x44FD, "B *X'00FD'"),             # page-zero indirect (line 30)
    (0x8CC9, "LDA *$+201"),             # P-relative indirect: through an ADRL word (line 27)
    (0x98C9, "AND $+201"),              # P-relative direct
    (0x8800, "LDA $"),
    (0x89FF, "LDA $-1"),
    (0x8900, "LDA $-256"),
    (0x88FF, "LDA $+255"),
    (0x8AAE, "LDA $+174,1"),            # P-relative post-indexed
    (0x8EAE, "LDA *$+174,1"),
    (0x81AB, "LDA X'AB',,1"),           # X2 base (line 67)
    (0x83AB, "LDA X'AB',1,1"),          # X2 base, post-indexed (line 42)
    (0x87AB, "LDA *X'AB',1,1"),
    (0x82C0, "LDA X'00C0',1"),          # page zero post-indexed
    (0x67FB, "BIX $-5"),                # conditional branch (line 47)
    (0x6402, "BAZ $+2"),
    (0x6E02, "BAN $+2"),
    (0x74D7, "RCPY A,B"),               # COPY source, destination (line 35)
    (0x7D3E, "RADDI *E,T"),             # complemented source
    (0x7E76, "RADDC E,A"),
    (0x75A1, "RCPYI P,L"),              # the call idiom
    (0x7080, "DATA X'7080'"),           # COPY code with no name
    (0x20A3, "SALD 3"),                 # shifts (line 44)
    (0x2001, "SARS 1"),
    (0x2223, "SALS 3,1"),               # indexed counts
    (0x2123, "SALS 3,,1"),
    (0x2323, "SALS 3,1,1"),
    (0x2C00, "DATA X'2C00'"),           # op 2 with bit 4/5 set: undefined
    (0x10C0, "RD X'C0'"),               # direct control
    (0x0042, "WD X'42'"),
    (0x1041, "SIO"), (0x1042, "TIO"), (0x1044, "TDV"), (0x1048, "HIO"), (0x1050, "AIO"),
    (0x1805, "RD $+5"),                 # memory-addressed I/O keeps the memory form
])
def test_operand_forms(word, text):
    assert disassemble(word) == text


def test_every_word_has_a_text_and_unnamed_ones_are_data():
    for word in range(0x10000):
        text = disassemble(word)
        dec = isa.decode(word)
        assert text.startswith("DATA X'") == (dec.mnemonic is None or not dec.defined), text


def test_smp_words_disassemble_as_mame_names_them():
    """docs/isa.md#smp: 1081..10BF are ``SMP r,n`` (register in bits 13-15 with MAME's
    names Z P L T X B E A, count in bits 10-12); 1080 and 10C0 are not."""
    texts = {word: disassemble(word) for word in range(0x1081, 0x10C0)}
    assert len(texts) == 63
    for word, text in texts.items():
        register, count = word & 7, (word >> 3) & 7
        assert text == f"SMP {'ZPLTXBEA'[register]},{count}", hex(word)
    assert (disassemble(0x109F), disassemble(0x1081), disassemble(0x10BF)) == (
        "SMP A,3", "SMP P,0", "SMP A,7")
    assert (disassemble(0x1080), disassemble(0x10C0), disassemble(0x0081)) == (
        "RD X'80'", "RD X'C0'", "WD X'81'")
