"""Machines running page-zero programs frame by frame (test_frames, test_caches, test_translate)."""
from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from sigma2 import Machine, MachineFault, isa
from sigma2.errors import Sigma2Error
from sigma2.frames import FrameBudgetExceeded, run_frames
from sigma2.machine import DEFAULT_TRANSLATE_AFTER

HANDLED = 0x42       # WD X'42' has a handler in the differential test
CODE = 0x0400


DATA = 0x50          # page zero cells 50..5F: inputs, state, recordings


def page0(op: int, d: int, **modes) -> int:
    return isa.memory_word(op, d, **modes)


def words_strategy():
    """Instruction words a small frame program is made of: page-zero memory references to the
    data cells, shifts, COPYs, short branches, RD X'C0', a handled WD, and any word at all."""
    memory = st.builds(page0, st.sampled_from([isa.OP_LDA, isa.OP_ADD, isa.OP_SUB, isa.OP_STA,
                                               isa.OP_MUL, isa.OP_DIV, isa.OP_CP, isa.OP_IM,
                                               isa.OP_AND, isa.OP_LDX]),
                       st.integers(DATA, DATA + 15))
    shift = st.builds(isa.shift_word, st.sampled_from([s.mnemonic for s in isa.SHIFTS]),
                      st.integers(0, 31))
    copy = st.builds(isa.copy_word, st.sampled_from(sorted(isa.COPY_CODE_BY_NAME.values())),
                     st.integers(0, 7), st.integers(0, 7), st.integers(0, 1))
    branch = st.builds(isa.branch_word, st.sampled_from([b.mnemonic for b in isa.BRANCHES]),
                       st.integers(-3, 4))
    fixed = st.sampled_from([isa.RESET_OV_WORD, isa.direct_word("WD", HANDLED)])
    return st.one_of(memory, memory, memory, shift, copy, branch, fixed, st.integers(0, 0xFFFF))


def machine_with(program: list[int], log: list,
                 translate_after: int = DEFAULT_TRANSLATE_AFTER) -> Machine:
    m = Machine(translate_after=translate_after)
    m.load_words(CODE, program)
    m.mem[DATA:DATA + 16] = np.arange(1, 17) * 0x0F3

    def handler(mach):
        log.append((mach.p, int(mach.regs[isa.A])))
        mach.regs[isa.A] = (int(mach.regs[isa.A]) + 0x10) & isa.WORD_MASK
    m.on_direct("WD", HANDLED, handler)
    return m


def fly(m: Machine, how: str, end: int, inputs, words, records, ranges, budget):
    """Run the frames by ``how`` ("fast", "reference" or "one by one" with Machine.run); return
    (error text or None, recorded words, per-range counts or None)."""
    try:
        if how != "one by one":
            run = run_frames(m, CODE, end, inputs, words, records, ranges, budget,
                             fast=how == "fast")
            return None, run.recorded, run.counts
        recorded = np.zeros((len(words), len(records)), dtype=np.uint16)
        for frame, row in enumerate(words):
            m.mem[inputs] = row
            m.p = CODE
            try:
                reason = m.run(until=end, max_instructions=budget)
            except MachineFault as fault:
                raise fault.in_frame(frame) from None
            if reason.value == "budget":
                raise FrameBudgetExceeded(frame, budget, m.p)
            recorded[frame] = m.mem[records]
        return None, recorded, None
    except Sigma2Error as error:
        return str(error), None, None
