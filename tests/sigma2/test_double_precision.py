"""The 1975 double-precision integration idiom is exact 32-bit two's-complement arithmetic.

    MUL  K        E:A <- input * K
    ADD  LS       low word, C <- carry
    STA  LS
    RD   X'C0'    reset overflow (C must survive)
    LDA  MS
    RADDC E,A     high word + E + C
    STA  MS
"""
from __future__ import annotations

import numpy as np
import pytest

from sigma2 import Machine, isa

K, LS, MS = 0x0050, 0x0051, 0x0052
CODE = 0x0200


def page0(op, d):
    return (op << 12) | d


PROGRAM = [page0(isa.OP_MUL, K), page0(isa.OP_ADD, LS), page0(isa.OP_STA, LS), 0x10C0,
           page0(isa.OP_LDA, MS), isa.copy_word(isa.COPY_CODE_BY_NAME["RADDC"], isa.A, isa.E),
           page0(isa.OP_STA, MS)]


@pytest.mark.parametrize("fast", [False, True], ids=["cpu", "fast"])
def test_idiom_integrates_as_32_bit_twos_complement(fast):
    rng = np.random.default_rng(747)
    m = Machine()
    m.load_words(CODE, PROGRAM)
    steps = 10_000 if fast else 2_000
    inputs = rng.integers(-0x8000, 0x8000, steps)
    gains = rng.integers(-0x8000, 0x8000, steps)
    start = int(rng.integers(-2**31, 2**31))
    m.mem[LS], m.mem[MS] = start & 0xFFFF, (start >> 16) & 0xFFFF
    expected = start & 0xFFFFFFFF
    for x, k in zip(inputs, gains):
        m.mem[K] = int(k) & 0xFFFF
        m.regs[isa.A] = int(x) & 0xFFFF
        m.p = CODE
        reason = m.run(until=CODE + len(PROGRAM), max_instructions=50, fast=fast)
        assert reason.value == "breakpoint"
        true_sum = signed32(expected) + int(x) * int(k)
        expected = true_sum & 0xFFFFFFFF
        got = (int(m.mem[MS]) << 16) | int(m.mem[LS])
        assert got == expected
        # the low-word OV was reset; RADDC's OV is exactly the 32-bit signed overflow
        assert m.ov == (not -2**31 <= true_sum < 2**31)
        m.ov = 0


def signed32(v: int) -> int:
    return v - 2**32 if v & 0x80000000 else v
