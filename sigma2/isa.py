"""The SDS Sigma 2 instruction set as data (``docs/isa.md`` version 1).

This module is the single source of truth for encodings, mnemonics, indicator rules and timing.
The instruction semantics (``semantics.py``), the reference interpreter (``cpu.py``), the
compiled engines (``predecode.py``, ``fast.py``, the translator), the disassembler, the timing
model and the assembler all read these tables; none of them hard-codes an opcode.

Bit numbering follows the Sigma convention: bit 0 is the most significant bit of a 16-bit word.
Evidence tags as in docs/isa.md#evidence: [M] manual, [D] MAME disassembler, [L] the 1975 listing,
[A] an assumption of ours (each is listed in ``ASSUMPTIONS`` and tagged ``[A: <key>]`` at its
one place in ``alu.py``, ``semantics.py``, ``cpu.py``, ``isa.py``, ``timing.py`` or
``asm/dec.py``).
"""
from __future__ import annotations

from typing import NamedTuple

from sigma2.errors import ArgumentError, ArgumentTypeError
from sigma2.intrule import integer, show

WORD_MASK = 0xFFFF
MEMORY_WORDS = WORD_MASK + 1
"""Words of a full memory: every address is 16 bits (docs/isa.md#memory); a smaller memory is
allowed."""
SIGN_BIT = 0x8000

# ------------------------------------------------------------ registers (docs/isa.md#registers) [M]
REGISTER_NAMES = ("Z", "P", "L", "T", "X", "B", "E", "A")
"""Register block order; the 1975 assembler writes X1 as ``X`` and X2 as ``B`` [M][D]."""
Z, P, L, T, X1, X2, E, A = range(8)
REGISTER_ALIASES = {"X1": X1, "X2": X2}
"""Further names the assembler accepts (MAME's Sigma 2 spelling); digits 0-7 are accepted too."""


def register_number(name: str) -> int:
    """The register a name denotes (Z P L T X B E A, X1, X2, or a digit 0-7; upper case, as the
    assembler writes them); ValueError for anything else."""
    if name in REGISTER_NAMES:
        return REGISTER_NAMES.index(name)
    if name in REGISTER_ALIASES:
        return REGISTER_ALIASES[name]
    if name.isascii() and name.isdigit() and int(name) < 8:   # not "٣" (3) nor "²"
        return int(name)
    raise ValueError(f"no register {name!r}")

# ---------------------------------------------------------- classes (docs/isa.md#classes) [M][D][L]
KIND_DIRECT = "direct"    # RD / WD
KIND_SHIFT = "shift"      # op 2
KIND_MEMORY = "memory"    # memory-reference class with an operand read or write
KIND_JUMP = "jump"        # B: memory-reference address, no operand access
KIND_BRANCH = "branch"    # op 6 conditional branches, P-relative only
KIND_COPY = "copy"        # op 7 register to register


class OpClass(NamedTuple):
    """One of the 16 instruction classes (bits 0-3) and its cost in memory cycles
    (docs/isa.md#cycles); MUL and DIV add ``MUL_EXTRA_US`` / ``DIV_EXTRA_US`` on top."""

    op: int
    mnemonic: str
    kind: str
    cycles: int          # fetch + operand reads/writes, without the indirect cycle


MUL_EXTRA_US = 6.3
DIV_EXTRA_US = 11.7
SHIFT_US_PER_COUNT = 0.1
CYCLE_US = 0.9
"""Memory cycle time T in microseconds (an assumption: the figure usually quoted for the
Sigma 2)."""
INDIRECT_CYCLES = 1
"""One extra memory cycle for an indirect reference (docs/isa.md#indirect-cycle;
assumption timing)."""

CLASSES = (
    OpClass(0x0, "WD", KIND_DIRECT, 2),
    OpClass(0x1, "RD", KIND_DIRECT, 2),
    OpClass(0x2, "S", KIND_SHIFT, 1),
    OpClass(0x3, "MUL", KIND_MEMORY, 2),
    OpClass(0x4, "B", KIND_JUMP, 1),
    OpClass(0x5, "DIV", KIND_MEMORY, 2),
    OpClass(0x6, "BC", KIND_BRANCH, 1),
    OpClass(0x7, "COPY", KIND_COPY, 1),
    OpClass(0x8, "LDA", KIND_MEMORY, 2),
    OpClass(0x9, "AND", KIND_MEMORY, 2),
    OpClass(0xA, "ADD", KIND_MEMORY, 2),
    OpClass(0xB, "SUB", KIND_MEMORY, 2),
    OpClass(0xC, "LDX", KIND_MEMORY, 2),
    OpClass(0xD, "CP", KIND_MEMORY, 2),
    OpClass(0xE, "STA", KIND_MEMORY, 2),
    OpClass(0xF, "IM", KIND_MEMORY, 3),
)
OP_WD, OP_RD, OP_S, OP_MUL, OP_B, OP_DIV, OP_BC, OP_COPY = range(8)
OP_LDA, OP_AND, OP_ADD, OP_SUB, OP_LDX, OP_CP, OP_STA, OP_IM = range(8, 16)
CLASS_BY_MNEMONIC = {c.mnemonic: c for c in CLASSES}

# ---------------------------------------------------- address modes (docs/isa.md#effective-address)
# Bits 4-7 of a memory-reference word: R (self-relative), I (indirect), X (post-index by X1),
# S (X2 base when R = 0; the sign of the 9-bit displacement when R = 1).
MODE_R = 0x0800
MODE_I = 0x0400
MODE_X = 0x0200
MODE_S = 0x0100
MODE_MASK = 0x0F00
DISP_MASK = 0x00FF
REL_MASK = 0x01FF    # bits 7-15: the 9-bit two's-complement P-relative displacement
REL_MIN, REL_MAX = -256, 255
PAGE_ZERO_SIZE = 256


def sext9(bits: int) -> int:
    """Sign-extend the 9-bit field of bits 7-15 (−256..+255)."""
    bits &= REL_MASK
    return (bits ^ 0x100) - 0x100


def signed(word: int) -> int:
    """A 16-bit word as a two's-complement integer (the one conversion helper of the project)."""
    word &= WORD_MASK
    return (word ^ SIGN_BIT) - SIGN_BIT


# ---------------------------------------------------------------- conditional branches (4.1)
# A condition is the conjunction of the predicates in its mask, after an optional X1 increment.
PRED_NO_OV = 1     # OV = 0
PRED_NO_C = 2      # C = 0
PRED_A_ZERO = 4    # A = 0
PRED_X_NEG = 8     # X1 < 0 after the increment (assumption bix-negative: Sigma 5-9 BIR analogue)
PRED_E_NEG = 16    # E < 0
PRED_A_NEG = 32    # A < 0


class BranchCond(NamedTuple):
    """``0110 ccc s dddddddd``: ccc, its mnemonic, whether X1 is incremented, predicate mask."""

    code: int
    mnemonic: str
    increments_x1: bool
    predicates: int


BRANCHES = (
    BranchCond(0, "BNO", False, PRED_NO_OV),
    BranchCond(1, "BNC", False, PRED_NO_C),
    BranchCond(2, "BAZ", False, PRED_A_ZERO),
    BranchCond(3, "BIX", True, PRED_X_NEG),
    BranchCond(4, "BXNO", True, PRED_X_NEG | PRED_NO_OV),
    BranchCond(5, "BXNC", True, PRED_X_NEG | PRED_NO_C),
    BranchCond(6, "BEN", False, PRED_E_NEG),
    BranchCond(7, "BAN", False, PRED_A_NEG),
)
BRANCH_BY_MNEMONIC = {b.mnemonic: b for b in BRANCHES}

# ---------------------------------------------------------------- COPY (4.2) [M][D]
# ``0111 ff m c k ddd n sss``; the 5-bit function code is bits 4-8 = f f m c k.
COPY_AND, COPY_OR, COPY_EOR, COPY_ADD = range(4)
COPY_PLUS_C, COPY_PLUS_ONE, COPY_CLEAR, COPY_COMPLEMENT = 0x0200, 0x0100, 0x0080, 0x0008
"""Bits 6 (m), 7 (c), 8 (k) and 12 (n) of a COPY word."""
COPY_NAMES = (
    # index = f<<3 | m<<2 | c<<1 | k   (MAME's s_copy_names order) [D]
    "RAND", None, "RANDI", None, "RANDC", None, None, None,
    "ROR", "RCPY", "RORI", "RCPYI", "RORC", "RCPYC", None, None,
    "REOR", None, "REORI", None, "REORC", None, None, None,
    "RADD", "RCLA", "RADDI", "RCLAI", "RADDC", "RCLAC", None, None,
)
"""The 32 COPY function codes; ``None`` marks a code with no name (executed by the formula,
disassembled as ``DATA``)."""
COPY_CODE_BY_NAME = {name: code for code, name in enumerate(COPY_NAMES) if name}


class CopyFields(NamedTuple):
    function: int   # COPY_AND .. COPY_ADD
    plus_c: int     # m: add C
    plus_one: int   # c: add 1
    clear: int      # k: destination operand taken as 0
    dst: int
    complement: int  # n: complement the source (``*`` in the source)
    src: int


def copy_fields(word: int) -> CopyFields:
    """Split a COPY word into its fields (docs/isa.md#copy-formula)."""
    return CopyFields((word >> 10) & 3, (word >> 9) & 1, (word >> 8) & 1, (word >> 7) & 1,
                      (word >> 4) & 7, (word >> 3) & 1, word & 7)


def copy_word(code: int, dst: int, src: int, complement: int = 0) -> int:
    """Encode a COPY from its 5-bit function code and register numbers (0..7); ``complement``
    0 or 1."""
    code, dst, src = integer(code, "COPY code", 0, 31), _reg(dst, "dst"), _reg(src, "src")
    complement = integer(complement, "complement", 0, 1)
    return 0x7000 | (code << 7) | (dst << 4) | (complement << 3) | src


# ---------------------------------------------------------------- shifts (4.3) [M][D]
class ShiftType(NamedTuple):
    """``0010 00 x b ttt nnnnn``: type ttt and what it does."""

    code: int
    mnemonic: str
    double: bool     # E:A (E on the left) rather than A
    left: bool
    circular: bool   # rotate; otherwise arithmetic


SHIFTS = (
    ShiftType(0, "SARS", False, False, False),
    ShiftType(1, "SALS", False, True, False),
    ShiftType(2, "SCRS", False, False, True),
    ShiftType(3, "SCLS", False, True, True),
    ShiftType(4, "SARD", True, False, False),
    ShiftType(5, "SALD", True, True, False),
    ShiftType(6, "SCRD", True, False, True),
    ShiftType(7, "SCLD", True, True, True),
)
SHIFT_BY_MNEMONIC = {s.mnemonic: s for s in SHIFTS}
SHIFT_X = 0x0200       # bit 6: add X1 to the count
SHIFT_B = 0x0100       # bit 7: add X2 to the count
SHIFT_ILLEGAL = 0x0C00  # bits 4-5 set: not a shift (assumption shift-op2-illegal)
SHIFT_COUNT_MASK = 0x1F

# ---------------------------------------------------------------- direct control (6)
DIRECT_RESET_OV = 0xC0
"""``RD X'C0'``: clear OV, nothing else [L: 28 occurrences, "RESET OVERFLOW"]."""
DIRECT_NAMES = {0x1041: "SIO", 0x1042: "TIO", 0x1044: "TDV", 0x1048: "HIO", 0x1050: "AIO"}
"""Direct-control words with a name but no emulation in version 1 [D]."""
SMP_BASE = 0x1080
"""``SMP r,n`` = 1080 | n << 3 | r, 1081..10BF: the multiple-precision mode prefix, register r
in bits 13-15, count n in bits 10-12 [D] (1080 itself, r = Z and n = 0, is not SMP). Named,
disassembled and assembled, not modelled in version 1: executing one is a machine fault."""
SMP_NOT_MODELLED = "SMP (multiple-precision mode) is not modelled (docs/isa.md#smp)"


def is_smp(word: int) -> bool:
    """Whether a word is ``SMP r,n`` (1081..10BF)."""
    return SMP_BASE < word <= SMP_BASE | 0x3F


def smp_fields(word: int) -> tuple[int, int]:
    """(register, count) of an SMP word."""
    return word & 7, (word >> 3) & 7


def smp_word(register: int, count: int) -> int:
    """Encode ``SMP register,count`` (register 0..7, count 0..7, not both 0)."""
    register, count = _reg(register, "SMP register"), integer(count, "SMP count", 0, 7)
    if register == count == 0:
        raise ArgumentError(f"no SMP word for register {register}, count {count}")
    return SMP_BASE | (count << 3) | register

# ------------------------------------------------------- assumptions, listed (docs/isa.md#evidence)
ASSUMPTIONS = {
    "single-indirection": "I = 1 takes exactly one level of indirection (3).",
    "sticky-ov": "OV is set by overflow and cleared only by RD X'C0' (and replaced by CP) (4).",
    "recomputed-c": "C is set or cleared by each instruction that produces it (4).",
    "cp-indicators": "CP: C = (A = EW), OV = (A < EW signed), OV replaced (4).",
    "div-rounding": "DIV truncates toward zero, remainder has the dividend's sign (4).",
    "div-failure": "DIV by 0 or quotient overflow: OV set, E and A unchanged (4).",
    "mul-low-half": "MUL low half is plain two's complement (4).",
    "bix-negative": "BIX/BXNO/BXNC branch while the incremented X1 is negative (4.1).",
    "bno-keeps-ov": "BNO leaves OV unchanged (4.1).",
    "copy-indicators": "Only COPY ADD changes C and OV: C = carry out of the whole sum "
                       "d + s + m·C + c, OV = that sum out of −32768..32767 (4.2).",
    "shift-count-index": "Indexed shift count is (n + X1*x + X2*b) mod 32 (4.3).",
    "shift-left-ov": "Arithmetic left shift sets OV if a bit through the sign differs (4.3).",
    "shift-op2-illegal": "Op 2 with bit 4 or 5 set is an illegal instruction (4.3).",
    "timing": "The cycle model (8).",
    "dec-ties": "DEC rounds an exact tie away from zero (9); no listing constant is a tie.",
}


ADDRESSED_KINDS = (KIND_MEMORY, KIND_JUMP, KIND_DIRECT)
"""Kinds whose bits 4-15 are the R I X S D address field of section 3."""


# ---------------------------------------------------------------- decode
class Decoded(NamedTuple):
    """The fields of one word (docs/isa.md#classes); unused fields are 0."""

    word: int
    op: int
    mnemonic: str       # class mnemonic, or the branch/shift/COPY mnemonic, or None if undefined
    kind: str
    r: int
    i: int
    x: int
    s: int
    d: int              # bits 8-15
    disp: int           # sext9 of bits 7-15 (P-relative displacement) for R = 1 and op 6
    defined: bool       # False for words docs/isa.md#classes does not define (faults when executed)


def decode(word: int) -> Decoded:
    """Decode a 16-bit word into its fields and mnemonic, using the tables above."""
    word &= WORD_MASK
    op = word >> 12
    cls = CLASSES[op]
    r, i, x, s = (word >> 11) & 1, (word >> 10) & 1, (word >> 9) & 1, (word >> 8) & 1
    d = word & DISP_MASK
    disp = sext9(word) if (cls.kind == KIND_BRANCH or (cls.kind in ADDRESSED_KINDS and r)) else 0
    name = cls.mnemonic
    defined = True
    if cls.kind == KIND_BRANCH:
        name = BRANCHES[(word >> 9) & 7].mnemonic
    elif cls.kind == KIND_COPY:
        name = COPY_NAMES[(word >> 7) & 0x1F]
    elif cls.kind == KIND_SHIFT:
        if word & SHIFT_ILLEGAL:          # [A: shift-op2-illegal]
            name, defined = None, False
        else:
            name = SHIFTS[(word >> 5) & 7].mnemonic
    return Decoded(word, op, name, cls.kind, r, i, x, s, d, disp, defined)


def relative_target(dec: Decoded, address: int) -> int | None:
    """The address a P-relative word at ``address`` refers to (a branch target, or the R = 1
    operand base before indirection and indexing); None for other words."""
    if dec.kind == KIND_BRANCH or (dec.kind in ADDRESSED_KINDS and dec.r):
        return (address + dec.disp) & WORD_MASK
    return None


# ---------------------------------------------------------------- encode (for hand-built code)
# The encoders check their arguments (``sigma2.intrule``: ArgumentTypeError / ArgumentError).
def _reg(value, what: str) -> int:
    return integer(value, what, 0, 7)


def _named(table: dict, mnemonic, what: str):
    """The entry of ``table`` for ``mnemonic`` (a str)."""
    if not isinstance(mnemonic, str):
        raise ArgumentTypeError(f"a {what} mnemonic must be a str, not {show(mnemonic)}")
    if mnemonic not in table:
        raise ArgumentError(f"no {what} mnemonic {mnemonic!r} (one of {', '.join(table)})")
    return table[mnemonic]


def memory_word(op: int, field: int, *, relative: bool = False, indirect: bool = False,
                indexed: bool = False, based: bool = False) -> int:
    """Encode a memory-reference word: ``field`` is D (0..255) or, if ``relative``, the
    P-relative displacement (−256..+255); ``op`` the 4-bit operation code."""
    op = integer(op, "op", 0, 15)
    for name, value in (("relative", relative), ("indirect", indirect), ("indexed", indexed),
                        ("based", based)):
        if not isinstance(value, bool):
            raise ArgumentTypeError(f"{name} must be True or False, not {show(value)}")
    if relative:
        field = integer(field, "P-relative displacement", REL_MIN, REL_MAX)
        word = MODE_R | (field & REL_MASK)
    else:
        field = integer(field, "displacement", 0, DISP_MASK)
        word = field | (MODE_S if based else 0)
    return ((op << 12) | word | (MODE_I if indirect else 0) | (MODE_X if indexed else 0))


def branch_word(mnemonic: str, disp: int) -> int:
    """Encode a conditional branch to P_instr + ``disp`` (−256..+255)."""
    branch = _named(BRANCH_BY_MNEMONIC, mnemonic, "branch")
    disp = integer(disp, "branch displacement", REL_MIN, REL_MAX)
    return (OP_BC << 12) | (branch.code << 9) | (disp & REL_MASK)


def shift_word(mnemonic: str, count: int, x: bool = False, b: bool = False) -> int:
    """Encode a shift of ``count`` (0..31) positions, optionally indexed by X1 / X2."""
    shift = _named(SHIFT_BY_MNEMONIC, mnemonic, "shift")
    count = integer(count, "shift count", 0, SHIFT_COUNT_MASK)
    return ((OP_S << 12) | (SHIFT_X if x else 0) | (SHIFT_B if b else 0)
            | (shift.code << 5) | count)


def direct_word(mnemonic: str, code: int) -> int:
    """Encode a direct-control ``RD`` / ``WD`` of function code ``code`` (0..255)."""
    kind = _named({m: CLASS_BY_MNEMONIC[m] for m in ("RD", "WD")}, mnemonic, "direct-control")
    return (kind.op << 12) | integer(code, "direct-control code", 0, DISP_MASK)


RESET_OV_WORD = direct_word("RD", DIRECT_RESET_OV)
"""``RD X'C0'`` = 10C0."""
