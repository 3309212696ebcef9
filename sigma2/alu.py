"""The arithmetic of the instructions, written once: plain functions over ints
(docs/isa.md#effective-address).

``semantics.execute`` (what each instruction does) computes with these, and so every engine
does: ``cpu.py`` calls them as they are, ``fast.py`` compiles them inline into its loop (numba)
and the block translator links them into its code (``kernels.py``). Every function takes and
returns ints (words 0..FFFF unless said otherwise) and touches no machine: indicator results
come back as return values (``carry`` 0/1, ``overflow`` 0/1), which ``semantics.execute``
applies.
"""
from __future__ import annotations

from sigma2 import isa


# ------------------------------------------------------- addressing (docs/isa.md#effective-address)
def direct_base(word: int, p: int, x2: int) -> int:
    """The address field of a memory-reference word at ``p`` before indirection: P-relative
    (R = 1), page zero (R = 0, S = 0) or X2-based (S = 1); mod 2^16."""
    if word & isa.MODE_R:
        return (p + isa.sext9(word)) & isa.WORD_MASK
    base = word & isa.DISP_MASK
    if word & isa.MODE_S:
        base = (base + x2) & isa.WORD_MASK
    return base


def post_index(address: int, word: int, x1: int) -> int:
    """The address after post-indexing by X1 (X = 1), mod 2^16."""
    if word & isa.MODE_X:
        return (address + x1) & isa.WORD_MASK
    return address


# ------------------------------------------------------------------ add, compare, MUL, DIV (4)
def add16(a: int, b: int, carry_in: int) -> tuple[int, int, int]:
    """``sum17(a, b, carry_in)`` (carry_in 0..2): (sum mod 2^16, carry out, signed overflow).

    Overflow means the true signed sum is outside −32768..32767."""
    total = a + b + carry_in
    true_sum = isa.signed(a) + isa.signed(b) + carry_in
    overflow = int(true_sum < -0x8000) | int(true_sum > 0x7FFF)
    return total & isa.WORD_MASK, int(total > isa.WORD_MASK), overflow


def compare(a: int, ew: int) -> tuple[int, int]:
    """CP: (C, OV) = (A = EW, A < EW signed); OV is replaced, A unchanged [A: cp-indicators]."""
    return 1 if a == ew else 0, 1 if isa.signed(a) < isa.signed(ew) else 0


def multiply(a: int, ew: int) -> tuple[int, int]:
    """MUL: (E, A) = A × EW, signed 16×16 → 32 two's complement [A: mul-low-half]."""
    product = isa.signed(a) * isa.signed(ew)
    return (product >> 16) & isa.WORD_MASK, product & isa.WORD_MASK


def divide(e: int, a: int, ew: int) -> tuple[int, int, int]:
    """DIV of E:A by EW, signed: (E, A, failed) with A the quotient toward zero and E the
    remainder with the dividend's sign [A: div-rounding]; divisor 0 or a quotient outside
    −32768..32767 fails: E and A come back unchanged and the caller sets OV [A: div-failure]."""
    dividend = (e << 16) | a
    if dividend & 0x80000000:
        dividend -= 1 << 32
    divisor = isa.signed(ew)
    if divisor == 0:
        return e, a, 1
    quotient = abs(dividend) // abs(divisor)
    if (dividend < 0) != (divisor < 0):
        quotient = -quotient
    if quotient < -0x8000 or quotient > 0x7FFF:
        return e, a, 1
    return (dividend - quotient * divisor) & isa.WORD_MASK, quotient & isa.WORD_MASK, 0


# ------------------------------------------------------------------ conditional branch (4.1)
def branch_taken(predicates: int, ov: int, c: int, a: int, x1: int, e: int) -> bool:
    """All predicates of the mask hold (X1 already incremented where the branch does that);
    "X1 negative" tests the incremented X1 [A: bix-negative]."""
    if predicates & isa.PRED_NO_OV and ov != 0:
        return False
    if predicates & isa.PRED_NO_C and c != 0:
        return False
    if predicates & isa.PRED_A_ZERO and a != 0:
        return False
    if predicates & isa.PRED_X_NEG and not x1 & isa.SIGN_BIT:
        return False
    if predicates & isa.PRED_E_NEG and not e & isa.SIGN_BIT:
        return False
    return not (predicates & isa.PRED_A_NEG and not a & isa.SIGN_BIT)


# ------------------------------------------------------------------ COPY (4.2)
def copy_combine(function: int, s: int, d: int, carry_in: int) -> tuple[int, int, int, int]:
    """``r = f(s, d) + carry_in``: (r, sets indicators, carry, overflow). Only the ADD function
    produces C and OV: the carry out of the whole sum, and that sum outside −32768..32767
    [A: copy-indicators]; AND, OR and EOR leave the indicators alone (sets indicators = 0)."""
    if function == isa.COPY_ADD:
        r, carry, overflow = add16(d, s, carry_in)
        return r, 1, carry, overflow
    if function == isa.COPY_AND:
        r = s & d
    elif function == isa.COPY_OR:
        r = s | d
    else:
        r = s ^ d
    return (r + carry_in) & isa.WORD_MASK, 0, 0, 0


# ------------------------------------------------------------------ shifts (4.3)
def shift_count(word: int, x1: int, x2: int) -> int:
    """``(n + X1·x + X2·b) mod 32`` [A: shift-count-index]."""
    count = word & isa.SHIFT_COUNT_MASK
    if word & isa.SHIFT_X:
        count += x1
    if word & isa.SHIFT_B:
        count += x2
    return count % 32


def shift(e: int, a: int, count: int, double: bool, left: bool, circular: bool
          ) -> tuple[int, int, int]:
    """Shift A, or E:A (E on the left) if ``double``, by ``count``: (E, A, overflow).

    Circular shifts rotate; arithmetic right shifts copy the sign; arithmetic left shifts move
    bit by bit, 0 in from the right, and overflow if any bit that reaches the sign position
    differs from the original sign [A: shift-left-ov]."""
    width = 32 if double else 16
    mask = (1 << width) - 1
    value = ((e << 16) | a) if double else a
    overflow = 0
    if circular:
        turn = count % width if left else (width - count % width) % width
        value = ((value << turn) | (value >> (width - turn))) & mask
    elif left:
        sign_bit = 1 << (width - 1)
        sign = value & sign_bit
        for _ in range(count):
            value = (value << 1) & mask
            if (value & sign_bit) != sign:
                overflow = 1
    else:
        if value >> (width - 1):
            value -= 1 << width
        value = (value >> count) & mask
    if double:
        e = value >> 16
    return e, value & isa.WORD_MASK, overflow
