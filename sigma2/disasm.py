"""Word → source text in the 1975 assembler's syntax (docs/isa.md#assembler), from ``isa.py``'s
names.

Operand forms (Xerox Extended Symbol ``a,x,b``):

- P-relative (R = 1): ``$+n`` / ``$-n`` / ``$`` with n decimal, relative to the instruction;
- page zero (R = 0, S = 0): ``X'00C9'``;
- X2 base (R = 0, S = 1): ``X'A8',,1`` (displacement, empty x tag, b tag);
- ``*`` in front for indirect, a ``,1`` x tag for post-indexing by X1 (``*X'A8',1,1``);
- COPY: ``RADDI *T,A`` (source, destination; ``*`` complements the source);
- shifts ``SALD 3`` with count tags ``,1`` / ``,,1``; branches ``BIX $-5``;
- direct control ``RD X'C0'``, ``SMP A,3`` (register, count) for 1081..10BF; words with no
  source form ``DATA X'....'``.

The text needs no address: P-relative operands are written relative to ``$``.
"""
from __future__ import annotations

from sigma2 import checks, isa


def relative(disp: int) -> str:
    return "$" if disp == 0 else f"${disp:+d}"


def memory_operand(dec: isa.Decoded) -> str:
    star = "*" if dec.i else ""
    index = "1" if dec.x else ""
    if dec.r:
        return f"{star}{relative(dec.disp)}" + (",1" if dec.x else "")
    if dec.s:
        return f"{star}X'{dec.d:02X}',{index},1"
    return f"{star}X'{dec.d:04X}'" + (",1" if dec.x else "")


def data(word: int) -> str:
    return f"DATA X'{word:04X}'"


def disassemble(word: int) -> str:
    """One word (an int 0..FFFF) as assembler text, e.g. ``LDA *X'00C9'``, ``BIX $-5``,
    ``RADDI *T,A``."""
    dec = isa.decode(checks.word(word, "word"))
    word = dec.word
    if not dec.defined or dec.mnemonic is None:
        return data(word)
    if dec.kind == isa.KIND_BRANCH:
        return f"{dec.mnemonic} {relative(dec.disp)}"
    if dec.kind == isa.KIND_COPY:
        f = isa.copy_fields(word)
        star = "*" if f.complement else ""
        return f"{dec.mnemonic} {star}{isa.REGISTER_NAMES[f.src]},{isa.REGISTER_NAMES[f.dst]}"
    if dec.kind == isa.KIND_SHIFT:
        tags = ""
        if word & (isa.SHIFT_X | isa.SHIFT_B):
            tags = "," + ("1" if word & isa.SHIFT_X else "") + (",1" if word & isa.SHIFT_B else "")
        return f"{dec.mnemonic} {word & isa.SHIFT_COUNT_MASK}{tags}"
    if dec.kind == isa.KIND_DIRECT and not word & isa.MODE_MASK:
        if word in isa.DIRECT_NAMES:
            return isa.DIRECT_NAMES[word]
        if isa.is_smp(word):
            register, count = isa.smp_fields(word)
            return f"SMP {isa.REGISTER_NAMES[register]},{count}"
        return f"{dec.mnemonic} X'{dec.d:02X}'"
    return f"{dec.mnemonic} {memory_operand(dec)}"
